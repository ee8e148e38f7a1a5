// VtkView: the Qt6 <-> VTK bridge, following the working sequence of docs/architecture.md step by
// step.
//
// Why each step is there (the traps it avoids):
// - VTK asks for its context through WindowMakeCurrentEvent; we answer with
//   QOpenGLContext::makeCurrent(surface), never QOpenGLWidget::makeCurrent(), which in Qt6 also
//   rebinds Qt's framebuffer: VTK's cached binding would go stale and its buffers attach to the
//   wrong framebuffer (a black view). WindowIsCurrentEvent is true only for our context *and*
//   surface.
// - The widget size times the device pixel ratio is pushed to VTK before each render: a widget that
//   was never shown (tests) would otherwise render at VTK's default 300x300.
// - VTK's GL state cache is reset before each render, because Qt changed GL state behind it.
// - The blit into Qt's framebuffer happens outside VTK's Render(), with the scissor test off, and
//   alpha is forced to 1 afterwards (VTK's background alpha is 0; the compositor would show it).
// - The context's aboutToBeDestroyed releases VTK's GL resources while the context still exists;
//   the destructor disconnects it first and does the release itself, because members die before
//   the QOpenGLWidget's context does.
// <vtk_glew.h> stays out of this file (QOpenGLExtraFunctions gives the few GL calls we make).
#include "VtkView.hpp"

#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QWheelEvent>

#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkNew.h>
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>

#include <chrono>
#include <cmath>

namespace mca::ui {

struct VtkView::Impl {
    vtkNew<vtkGenericOpenGLRenderWindow> window;
    vtkNew<vtkGenericRenderWindowInteractor> interactor;
    vtkNew<vtkRenderer> renderer;
    QOpenGLContext* context = nullptr;
    QSurface* surface = nullptr;

    void makeCurrent(vtkObject*, unsigned long, void*) {
        if (context && surface) context->makeCurrent(surface);
    }
    void isCurrent(vtkObject*, unsigned long, void* callData) {
        auto* current = static_cast<bool*>(callData);
        QOpenGLContext* now = QOpenGLContext::currentContext();
        *current = context && now == context && now->surface() == surface;
    }
};

VtkView::VtkView(QWidget* parent) : QOpenGLWidget(parent), d_(std::make_unique<Impl>()) {
    auto& w = *d_->window;
    w.SetReadyForRendering(false);
    w.SetFrameBlitModeToNoBlit();
    w.SetMultiSamples(0);
    w.SetSupportsOpenGL(1);
    w.SetIsDirect(1);
    w.AddObserver(vtkCommand::WindowMakeCurrentEvent, d_.get(), &Impl::makeCurrent);
    w.AddObserver(vtkCommand::WindowIsCurrentEvent, d_.get(), &Impl::isCurrent);
    d_->interactor->SetRenderWindow(&w);
    d_->interactor->EnableRenderOff(); // the widget decides when to render
    w.AddRenderer(d_->renderer);
    vtkCamera* cam = d_->renderer->GetActiveCamera();
    cam->ParallelProjectionOn();
    cam->SetPosition(0, 0, 1);
    cam->SetFocalPoint(0, 0, 0);
    cam->SetViewUp(0, 1, 0);
    setMouseTracking(true);
    setMinimumSize(200, 150);
}

VtkView::~VtkView() {
    QObject::disconnect(contextConnection_);
    finalizeVtk();
}

void VtkView::finalizeVtk() {
    if (!ready_) return;
    QOpenGLWidget::makeCurrent();
    d_->window->Finalize(); // releases VTK's GL resources while the context is alive
    d_->window->SetReadyForRendering(false);
    QOpenGLWidget::doneCurrent();
    d_->context = nullptr;
    d_->surface = nullptr;
    ready_ = false;
}

vtkGenericOpenGLRenderWindow* VtkView::renderWindow() const { return d_->window; }
vtkRenderer* VtkView::renderer() const { return d_->renderer; }

void VtkView::initializeGL() {
    QObject::disconnect(contextConnection_);
    d_->context = context();
    d_->surface = d_->context->surface();
    contextConnection_ = connect(d_->context, &QOpenGLContext::aboutToBeDestroyed, this,
                                 &VtkView::finalizeVtk, Qt::DirectConnection);
    auto& w = *d_->window;
    if (vtkOpenGLState* state = w.GetState()) {
        state->Reset();
        state->vtkglDepthFunc(GL_LEQUAL);
    }
    w.SetReadyForRendering(true);
    w.SetOwnContext(false);
    w.OpenGLInitContext();
    if (const auto* name = context()->functions()->glGetString(GL_RENDERER))
        glRenderer_ = QString::fromLatin1(reinterpret_cast<const char*>(name));
    ready_ = true;
    syncSize();
}

void VtkView::syncSize() {
    const qreal dpr = devicePixelRatioF();
    const int w = std::max(1, static_cast<int>(std::lround(width() * dpr)));
    const int h = std::max(1, static_cast<int>(std::lround(height() * dpr)));
    d_->interactor->UpdateSize(w, h); // sets the render window's size too
    d_->window->SetSize(w, h);
}

void VtkView::resizeGL(int, int) { syncSize(); }

void VtkView::paintGL() {
    if (!ready_) return;
    const auto t0 = std::chrono::steady_clock::now();
    syncSize();
    const int* size = d_->window->GetSize();
    emit aboutToRender(size[0], size[1]);

    vtkOpenGLState* state = d_->window->GetState();
    state->Reset();
    state->Push();
    state->vtkglDepthFunc(GL_LEQUAL);
    d_->window->Render();

    // The blit, outside VTK's rendering, into Qt's framebuffer for this widget.
    QOpenGLWidget::makeCurrent();
    QOpenGLExtraFunctions* f = context()->extraFunctions();
    f->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, defaultFramebufferObject());
    f->glDisable(GL_SCISSOR_TEST);
    d_->window->BlitDisplayFramebuffer();
    // VTK's background alpha is 0: make the widget opaque.
    f->glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
    f->glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    f->glClear(GL_COLOR_BUFFER_BIT);
    f->glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    state->Pop();

    lastFrameSeconds_ =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++frames_;
    emit framePainted(lastFrameSeconds_);
}

// ---------------------------------------------------------------------------------------------
// 2D camera.

double VtkView::worldPerPixel() const {
    const double ps = d_->renderer->GetActiveCamera()->GetParallelScale(); // half the view height
    return 2.0 * ps / std::max(1, height());
}

QPointF VtkView::toWorld(QPointF p) const {
    double focal[3];
    d_->renderer->GetActiveCamera()->GetFocalPoint(focal);
    const double s = worldPerPixel();
    return {focal[0] + (p.x() - 0.5 * width()) * s, focal[1] + (0.5 * height() - p.y()) * s};
}

QPointF VtkView::toWidget(QPointF world) const {
    double focal[3];
    d_->renderer->GetActiveCamera()->GetFocalPoint(focal);
    const double s = worldPerPixel();
    return {0.5 * width() + (world.x() - focal[0]) / s, 0.5 * height() - (world.y() - focal[1]) / s};
}

void VtkView::mousePressEvent(QMouseEvent* e) {
    if (e->button() == Qt::LeftButton && handler_ && !dragging_ &&
        handler_->pressAt(toWorld(e->position()), worldPerPixel())) {
        handleDragging_ = true;
        e->accept();
        return;
    }
    if ((e->button() == Qt::LeftButton || e->button() == Qt::MiddleButton) && !handleDragging_) {
        dragging_ = true;
        lastDrag_ = e->position();
        e->accept();
        return;
    }
    QOpenGLWidget::mousePressEvent(e);
}

void VtkView::mouseMoveEvent(QMouseEvent* e) {
    const QPointF p = e->position();
    if (handleDragging_ && handler_) {
        handler_->dragTo(toWorld(p));
        update();
    } else if (dragging_) {
        vtkCamera* cam = d_->renderer->GetActiveCamera();
        const double s = worldPerPixel();
        const double dx = -(p.x() - lastDrag_.x()) * s, dy = (p.y() - lastDrag_.y()) * s;
        double f[3], pos[3];
        cam->GetFocalPoint(f);
        cam->GetPosition(pos);
        cam->SetFocalPoint(f[0] + dx, f[1] + dy, f[2]);
        cam->SetPosition(pos[0] + dx, pos[1] + dy, pos[2]);
        lastDrag_ = p;
        emit cameraMoved();
        update();
    } else if (handler_) {
        setCursor(handler_->cursorAt(toWorld(p), worldPerPixel()));
    }
    const QPointF w = toWorld(p);
    emit pointerMoved(w.x(), w.y());
}

void VtkView::mouseReleaseEvent(QMouseEvent* e) {
    if (handleDragging_ && e->button() == Qt::LeftButton) {
        handleDragging_ = false;
        if (handler_) handler_->releaseAt(toWorld(e->position()));
        update();
        e->accept();
        return;
    }
    if (dragging_ && (e->button() == Qt::LeftButton || e->button() == Qt::MiddleButton)) {
        dragging_ = false;
        e->accept();
        return;
    }
    QOpenGLWidget::mouseReleaseEvent(e);
}

// Zoom about the pointer: the world point under it stays under it.
void VtkView::wheelEvent(QWheelEvent* e) {
    const double notches = e->angleDelta().y() / 120.0;
    if (notches == 0.0) return;
    const double factor = std::pow(0.85, notches);
    const QPointF before = toWorld(e->position());
    vtkCamera* cam = d_->renderer->GetActiveCamera();
    cam->SetParallelScale(cam->GetParallelScale() * factor);
    const QPointF after = toWorld(e->position());
    double f[3], pos[3];
    cam->GetFocalPoint(f);
    cam->GetPosition(pos);
    const double dx = before.x() - after.x(), dy = before.y() - after.y();
    cam->SetFocalPoint(f[0] + dx, f[1] + dy, f[2]);
    cam->SetPosition(pos[0] + dx, pos[1] + dy, pos[2]);
    emit cameraMoved();
    update();
    e->accept();
}

void VtkView::leaveEvent(QEvent* e) {
    emit pointerLeft();
    QOpenGLWidget::leaveEvent(e);
}

} // namespace mca::ui

// VtkView: VTK rendering inside a Qt6 QOpenGLWidget, our own bridge (docs/architecture.md "Notes on
// the Qt6 bridge"; VTK's Qt adapter on Debian exists only for Qt5).
//
// A vtkGenericOpenGLRenderWindow renders with the widget's OpenGL context into its own
// framebuffer; paintGL then blits that framebuffer into the widget's default framebuffer. The
// widget decides when to render: one paintGL (after update()) renders once; VTK's interactor never
// renders by itself. The view is 2D: a parallel-projection camera looking down -z, panned with
// the left or middle button and zoomed with the wheel about the pointer (the camera is moved
// directly; VTK's interactor styles map buttons for image window/level, not for this). A drag
// handler (setDragHandler) may take left-button drags that start on one of its handles; the middle
// button always pans.
//
// The header names VTK types only by forward declaration, so users of the widget need no VTK.
// Never show() this widget under QT_QPA_PLATFORM=offscreen (Qt 6.4 crashes); under Xvfb with the
// xcb platform it works shown or hidden.
#pragma once

#include <QOpenGLWidget>
#include <QPointF>

#include <memory>

class vtkGenericOpenGLRenderWindow;
class vtkRenderer;

namespace mca::ui {

// Something in the view the user can drag with the left button (a handle of the scene being set
// up). The view asks it first on every left press; what it declines pans the view. World points in
// m; `perPixel` is the view's world metres per logical pixel (for pick tolerances).
class ViewDragHandler {
public:
    virtual ~ViewDragHandler() = default;
    // True takes the drag: the moves and the release go to dragTo/releaseAt, the camera stays.
    virtual bool pressAt(QPointF world, double perPixel) = 0;
    virtual void dragTo(QPointF world) = 0;
    virtual void releaseAt(QPointF world) = 0;
    // The cursor to show over `world` while no button is down.
    virtual Qt::CursorShape cursorAt(QPointF world, double perPixel) const = 0;
};

class VtkView : public QOpenGLWidget {
    Q_OBJECT

public:
    explicit VtkView(QWidget* parent = nullptr);
    ~VtkView() override;

    vtkGenericOpenGLRenderWindow* renderWindow() const;
    vtkRenderer* renderer() const;

    // World coordinates (m) of a point of the widget (logical pixels), from the camera.
    QPointF toWorld(QPointF widgetPos) const;
    // The widget point (logical pixels) where world point `world` (m) is drawn.
    QPointF toWidget(QPointF world) const;
    // World metres per logical pixel.
    double worldPerPixel() const;
    // The handler asked before a left-button pan (null: left drags pan); not owned.
    void setDragHandler(ViewDragHandler* handler) {
        handler_ = handler;
        handleDragging_ = false;
    }

    // Wall time of the last paintGL (render and blit), s, and the number of frames painted.
    double lastFrameSeconds() const { return lastFrameSeconds_; }
    long framesPainted() const { return frames_; }
    // True once initializeGL has run and VTK has a context.
    bool isReady() const { return ready_; }
    // The OpenGL renderer's name ("llvmpipe (LLVM 15.0.6, 256 bits)"), once initialised.
    QString glRenderer() const { return glRenderer_; }

signals:
    // The pointer is over world point (x, y), m; or it has left the view.
    void pointerMoved(double x, double y);
    void pointerLeft();
    // The user moved the camera (pan or zoom).
    void cameraMoved();
    // Emitted at the start of every paintGL, before VTK renders: the last moment to update actors
    // that depend on the camera or the size (a scale bar).
    void aboutToRender(int widthPx, int heightPx);
    void framePainted(double seconds);

protected:
    void initializeGL() override;
    void resizeGL(int w, int h) override;
    void paintGL() override;
    void mousePressEvent(QMouseEvent* e) override;
    void mouseMoveEvent(QMouseEvent* e) override;
    void mouseReleaseEvent(QMouseEvent* e) override;
    void wheelEvent(QWheelEvent* e) override;
    void leaveEvent(QEvent* e) override;

private:
    struct Impl;
    void syncSize();
    void finalizeVtk();

    std::unique_ptr<Impl> d_;
    QMetaObject::Connection contextConnection_;
    bool ready_ = false;
    ViewDragHandler* handler_ = nullptr;
    bool dragging_ = false;       // panning
    bool handleDragging_ = false; // the handler has the drag
    QPointF lastDrag_;
    QString glRenderer_;
    double lastFrameSeconds_ = 0.0;
    long frames_ = 0;
};

} // namespace mca::ui

// MeasureTool: a VTK line for the segment, the drag that sets it, and the hand-over to the
// scene handles while it is off.
#include "MeasureTool.hpp"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

#include <cmath>

namespace mca::ui {

namespace {
constexpr double kZ = 0.6;      // in front of the discs and the scene outlines
constexpr double kMarkPx = 6.0; // half-length of the end marks
} // namespace

struct MeasureTool::Impl {
    vtkRenderer* renderer = nullptr;
    vtkNew<vtkPolyData> lines;
    vtkNew<vtkPolyDataMapper> mapper;
    vtkNew<vtkActor> actor;
};

MeasureTool::MeasureTool(vtkRenderer* renderer, ViewDragHandler* fallback, QObject* parent)
    : QObject(parent), d_(std::make_unique<Impl>()), fallback_(fallback) {
    Impl& d = *d_;
    d.renderer = renderer;
    d.lines->SetPoints(vtkNew<vtkPoints>());
    d.mapper->SetInputData(d.lines);
    d.mapper->ScalarVisibilityOff();
    d.actor->SetMapper(d.mapper);
    d.actor->GetProperty()->LightingOff();
    d.actor->GetProperty()->SetAmbient(1.0);
    d.actor->GetProperty()->SetDiffuse(0.0);
    d.actor->GetProperty()->SetColor(0.2, 1.0, 1.0); // cyan: unlike any colour of the scales
    d.actor->GetProperty()->SetLineWidth(2.0);
    d.actor->SetVisibility(false);
    d.actor->SetPickable(false);
    renderer->AddActor(d.actor);
}

MeasureTool::~MeasureTool() {
    d_->renderer->RemoveActor(d_->actor);
}

void MeasureTool::setActive(bool on) {
    active_ = on;
    dragging_ = false;
    d_->actor->SetVisibility(on && has_);
}

double MeasureTool::length() const {
    return has_ ? std::hypot(b_.x() - a_.x(), b_.y() - a_.y()) : 0.0;
}

void MeasureTool::setSegment(QPointF a, QPointF b) {
    a_ = a;
    b_ = b;
    has_ = true;
    d_->actor->SetVisibility(active_);
    emit segmentChanged();
}

void MeasureTool::clear() {
    has_ = false;
    d_->actor->SetVisibility(false);
    emit segmentChanged();
}

void MeasureTool::updateOverlay(double perPixel) {
    Impl& d = *d_;
    if (!has_ || !active_) return;
    vtkPoints* pts = d.lines->GetPoints();
    pts->Reset();
    vtkNew<vtkCellArray> cells;
    const double len = std::hypot(b_.x() - a_.x(), b_.y() - a_.y());
    // The unit normal of the segment, for the end marks.
    const double nx = len > 0 ? -(b_.y() - a_.y()) / len : 0.0,
                 ny = len > 0 ? (b_.x() - a_.x()) / len : 1.0;
    const double m = kMarkPx * perPixel;
    auto line = [&](QPointF p, QPointF q) {
        const vtkIdType first = pts->InsertNextPoint(p.x(), p.y(), kZ);
        pts->InsertNextPoint(q.x(), q.y(), kZ);
        const vtkIdType ids[2] = {first, first + 1};
        cells->InsertNextCell(2, ids);
    };
    line(a_, b_);
    for (QPointF e : {a_, b_}) line(e + QPointF(nx * m, ny * m), e - QPointF(nx * m, ny * m));
    d.lines->SetLines(cells);
    pts->Modified();
    d.lines->Modified();
}

bool MeasureTool::pressAt(QPointF world, double perPixel) {
    fallbackDrag_ = false;
    if (!active_) {
        fallbackDrag_ = fallback_ && fallback_->pressAt(world, perPixel);
        return fallbackDrag_;
    }
    dragging_ = true;
    a_ = b_ = world;
    has_ = true;
    d_->actor->SetVisibility(true);
    emit segmentMoved();
    return true;
}

void MeasureTool::dragTo(QPointF world) {
    if (fallbackDrag_) return fallback_->dragTo(world);
    if (!dragging_) return;
    b_ = world;
    emit segmentMoved();
}

void MeasureTool::releaseAt(QPointF world) {
    if (fallbackDrag_) {
        fallbackDrag_ = false;
        return fallback_->releaseAt(world);
    }
    if (!dragging_) return;
    dragging_ = false;
    b_ = world;
    emit segmentChanged();
}

Qt::CursorShape MeasureTool::cursorAt(QPointF world, double perPixel) const {
    if (active_) return Qt::CrossCursor;
    return fallback_ ? fallback_->cursorAt(world, perPixel) : Qt::ArrowCursor;
}

} // namespace mca::ui

// SceneHandles: the outline geometry, the hit test, the drag and the VTK overlay (see the header).
//
// The overlay is two actors in world coordinates at z = 0.5, in front of the discs (z = 0) and
// inside the view's clipping range (-1..1): the bodies' outlines as lines, and the handles as small
// filled squares of a fixed size in pixels (re-laid before each render from the zoom).
#include "SceneHandles.hpp"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <cmath>

namespace mca::ui {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kPickPx = 6.0;   // pick tolerance around an edge, logical pixels
constexpr double kHandlePx = 4.0; // half the side of a handle square, logical pixels
constexpr double kRound = 1e-5;   // m: dragged values are rounded to 0.01 mm
constexpr double kZ = 0.5;        // in front of the discs, inside the clipping range

struct PlateBox {
    double xmin, xmax, ymin, ymax;
};

QList<PlateBox> plateBoxes(const PenetrationDesc& pen) {
    QList<PlateBox> boxes;
    double top = 0.0;
    for (std::size_t p = 0; p < pen.plates.size(); ++p) {
        const PlateDesc& plate = pen.plates[p];
        if (p > 0) top -= plate.gap;
        boxes.push_back({-0.5 * plate.width, 0.5 * plate.width, top - plate.thickness, top});
        top -= plate.thickness;
    }
    return boxes;
}

// The builder's rod: a w x L rectangle from the nose, rotated by the obliquity, lifted so that its
// lowest point is max(standoff, 0.1 d) above the first plate.
QPolygonF rodPolygon(const SceneDesc& scene) {
    const RodDesc& rod = scene.penetration.rod;
    const double a = rod.obliquity * kPi / 180.0, ca = std::cos(a), sa = std::sin(a);
    QPolygonF poly;
    for (const QPointF& q : {QPointF(-0.5 * rod.width, 0.0), QPointF(0.5 * rod.width, 0.0),
                             QPointF(0.5 * rod.width, rod.length), QPointF(-0.5 * rod.width, rod.length)})
        poly << QPointF(q.x() * ca - q.y() * sa, q.x() * sa + q.y() * ca);
    double lowest = poly[0].y();
    for (const QPointF& q : poly) lowest = std::min(lowest, q.y());
    const double lift = std::max(rod.standoff, 0.1 * scene.solver.automatonSize) - lowest;
    poly.translate(0.0, lift);
    return poly;
}

QPolygonF boxPolygon(const PlateBox& b) {
    return QPolygonF({QPointF(b.xmin, b.ymin), QPointF(b.xmax, b.ymin), QPointF(b.xmax, b.ymax),
                      QPointF(b.xmin, b.ymax)});
}

double rounded(double v) { return std::round(v / kRound) * kRound; }

} // namespace

struct SceneHandles::Impl {
    vtkRenderer* renderer = nullptr;
    vtkNew<vtkPolyData> lines;
    vtkNew<vtkPolyDataMapper> linesMapper;
    vtkNew<vtkActor> linesActor;
    vtkNew<vtkPolyData> squares;
    vtkNew<vtkPolyDataMapper> squaresMapper;
    vtkNew<vtkActor> squaresActor;
};

SceneHandles::SceneHandles(vtkRenderer* renderer, QObject* parent)
    : QObject(parent), d_(std::make_unique<Impl>()) {
    Impl& d = *d_;
    d.renderer = renderer;
    for (auto [poly, mapper, actor] :
         {std::tuple{d.lines.Get(), d.linesMapper.Get(), d.linesActor.Get()},
          std::tuple{d.squares.Get(), d.squaresMapper.Get(), d.squaresActor.Get()}}) {
        poly->SetPoints(vtkNew<vtkPoints>());
        mapper->SetInputData(poly);
        mapper->ScalarVisibilityOff();
        actor->SetMapper(mapper);
        actor->GetProperty()->LightingOff();
        actor->GetProperty()->SetAmbient(1.0);
        actor->GetProperty()->SetDiffuse(0.0);
        actor->SetVisibility(false);
        actor->SetPickable(false);
        renderer->AddActor(actor);
    }
    d.linesActor->GetProperty()->SetColor(0.95, 0.95, 0.95);
    d.linesActor->GetProperty()->SetLineWidth(1.5);
    d.squaresActor->GetProperty()->SetColor(1.0, 0.85, 0.1);
}

SceneHandles::~SceneHandles() {
    d_->renderer->RemoveActor(d_->linesActor);
    d_->renderer->RemoveActor(d_->squaresActor);
}

void SceneHandles::setScene(const SceneDesc* scene) {
    drag_ = Hit{};
    dragged_.reset();
    if (scene) scene_ = *scene;
    else scene_.reset();
    const bool show = active();
    d_->linesActor->SetVisibility(show);
    d_->squaresActor->SetVisibility(show);
}

QList<QPolygonF> SceneHandles::outlines() const {
    QList<QPolygonF> out;
    if (!active()) return out;
    const SceneDesc& s = dragged_ ? *dragged_ : *scene_;
    for (const PlateBox& b : plateBoxes(s.penetration)) out << boxPolygon(b);
    out << rodPolygon(s);
    return out;
}

QPolygonF SceneHandles::rodOutline() const {
    if (!active()) return {};
    return rodPolygon(dragged_ ? *dragged_ : *scene_);
}

QPointF SceneHandles::rodCentre() const {
    const QPolygonF rod = rodOutline();
    if (rod.size() < 4) return {};
    return 0.5 * (rod[0] + rod[2]);
}

SceneHandles::Hit SceneHandles::hitTest(QPointF w, double perPixel) const {
    Hit hit;
    if (!active()) return hit;
    const double tol = kPickPx * perPixel;
    // Plate edges first (a handle sits on the edge; the rod may be close above the first plate).
    const QList<PlateBox> boxes = plateBoxes(scene_->penetration);
    double best = tol;
    for (int p = 0; p < boxes.size(); ++p) {
        const PlateBox& b = boxes[p];
        const bool inY = w.y() >= b.ymin - tol && w.y() <= b.ymax + tol;
        const bool inX = w.x() >= b.xmin - tol && w.x() <= b.xmax + tol;
        for (double side : {-1.0, 1.0}) {
            const double dist = std::abs(w.x() - (side > 0 ? b.xmax : b.xmin));
            if (inY && dist <= best) {
                best = dist;
                hit = {Kind::PlateWidth, p, side};
            }
        }
        const double dist = std::abs(w.y() - b.ymin);
        if (inX && dist <= best) {
            best = dist;
            hit = {Kind::PlateThickness, p, 1.0};
        }
    }
    if (hit.kind != Kind::None) return hit;
    if (rodPolygon(*scene_).containsPoint(w, Qt::OddEvenFill)) hit.kind = Kind::Rod;
    return hit;
}

Qt::CursorShape SceneHandles::cursorAt(QPointF world, double perPixel) const {
    switch (hitTest(world, perPixel).kind) {
    case Kind::Rod: return Qt::SizeVerCursor;
    case Kind::PlateWidth: return Qt::SizeHorCursor;
    case Kind::PlateThickness: return Qt::SizeVerCursor;
    case Kind::None: break;
    }
    return Qt::ArrowCursor;
}

bool SceneHandles::pressAt(QPointF world, double perPixel) {
    const Hit hit = hitTest(world, perPixel);
    if (hit.kind == Kind::None) return false;
    drag_ = hit;
    dragStart_ = world;
    const PenetrationDesc& pen = scene_->penetration;
    switch (hit.kind) {
    case Kind::Rod: startValue_ = pen.rod.standoff; break;
    case Kind::PlateWidth: startValue_ = pen.plates[static_cast<std::size_t>(hit.plate)].width; break;
    case Kind::PlateThickness:
        startValue_ = pen.plates[static_cast<std::size_t>(hit.plate)].thickness;
        break;
    case Kind::None: break;
    }
    dragged_ = scene_;
    return true;
}

double SceneHandles::dragValue(QPointF w) const {
    const double minSize = 2.0 * scene_->solver.automatonSize; // the scene's own lower bound
    switch (drag_.kind) {
    case Kind::Rod: return std::max(0.0, rounded(startValue_ + (w.y() - dragStart_.y())));
    case Kind::PlateWidth: // both edges move: the plate stays centred
        return std::max(minSize, rounded(startValue_ + 2.0 * drag_.side * (w.x() - dragStart_.x())));
    case Kind::PlateThickness: // the bottom edge moves, the top face stays
        return std::max(minSize, rounded(startValue_ - (w.y() - dragStart_.y())));
    case Kind::None: break;
    }
    return startValue_;
}

void SceneHandles::applyDrag(SceneDesc& s, double v) const {
    PenetrationDesc& pen = s.penetration;
    switch (drag_.kind) {
    case Kind::Rod: pen.rod.standoff = v; break;
    case Kind::PlateWidth: pen.plates[static_cast<std::size_t>(drag_.plate)].width = v; break;
    case Kind::PlateThickness: pen.plates[static_cast<std::size_t>(drag_.plate)].thickness = v; break;
    case Kind::None: break;
    }
}

void SceneHandles::dragTo(QPointF world) {
    if (!isDragging() || !scene_) return;
    dragged_ = scene_;
    applyDrag(*dragged_, dragValue(world));
    emit dragMoved();
}

void SceneHandles::releaseAt(QPointF world) {
    if (!isDragging() || !scene_) return;
    const double v = dragValue(world);
    const Hit hit = drag_;
    // The outline stays where it was dropped until the new scene arrives through setScene.
    dragged_ = scene_;
    applyDrag(*dragged_, v);
    drag_ = Hit{};
    if (v == startValue_) {
        dragged_.reset();
        return;
    }
    QString path, what;
    const QString plate = QString("penetration.plates.%1.").arg(hit.plate);
    switch (hit.kind) {
    case Kind::Rod: path = "penetration.rod.standoff"; what = tr("Move the rod"); break;
    case Kind::PlateWidth:
        path = plate + "width";
        what = tr("Stretch plate %1").arg(hit.plate + 1);
        break;
    case Kind::PlateThickness:
        path = plate + "thickness";
        what = tr("Thicken plate %1").arg(hit.plate + 1);
        break;
    case Kind::None: return;
    }
    emit editRequested(path, v, what);
}

void SceneHandles::updateOverlay(double perPixel) {
    Impl& d = *d_;
    if (!active()) return;
    const QList<QPolygonF> polys = outlines();
    vtkPoints* pts = d.lines->GetPoints();
    pts->Reset();
    vtkNew<vtkCellArray> lines;
    for (const QPolygonF& poly : polys) {
        const vtkIdType first = pts->GetNumberOfPoints();
        for (const QPointF& q : poly) pts->InsertNextPoint(q.x(), q.y(), kZ);
        lines->InsertNextCell(poly.size() + 1);
        for (vtkIdType k = 0; k < poly.size(); ++k) lines->InsertCellPoint(first + k);
        lines->InsertCellPoint(first);
    }
    d.lines->SetLines(lines);
    pts->Modified();
    d.lines->Modified();

    // Handles: the middle of each plate's side and bottom edges, the rod's centre.
    QList<QPointF> at;
    const SceneDesc& s = dragged_ ? *dragged_ : *scene_;
    for (const PlateBox& b : plateBoxes(s.penetration)) {
        const double ym = 0.5 * (b.ymin + b.ymax);
        at << QPointF(b.xmin, ym) << QPointF(b.xmax, ym) << QPointF(0.5 * (b.xmin + b.xmax), b.ymin);
    }
    at << rodCentre();
    const double h = kHandlePx * perPixel;
    vtkPoints* sq = d.squares->GetPoints();
    sq->Reset();
    vtkNew<vtkCellArray> cells;
    for (const QPointF& c : at) {
        const vtkIdType first = sq->GetNumberOfPoints();
        sq->InsertNextPoint(c.x() - h, c.y() - h, kZ);
        sq->InsertNextPoint(c.x() + h, c.y() - h, kZ);
        sq->InsertNextPoint(c.x() + h, c.y() + h, kZ);
        sq->InsertNextPoint(c.x() - h, c.y() + h, kZ);
        const vtkIdType ids[4] = {first, first + 1, first + 2, first + 3};
        cells->InsertNextCell(4, ids);
    }
    d.squares->SetPolys(cells);
    sq->Modified();
    d.squares->Modified();
}

} // namespace mca::ui

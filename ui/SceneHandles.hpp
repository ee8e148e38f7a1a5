// SceneHandles: the drag handles of the scene being set up, drawn over the live view's preview.
//
// In scene-setup mode (no run shown) the view shows the scene's lattice as it will be built, and
// this overlay outlines its bodies from the SceneDesc: each plate, with handles on its side edges
// (drag to stretch its width, which stays centred on the rod's axis) and on its bottom edge (drag
// to change its thickness: its top face stays), and the rod (drag it anywhere on the rod to move it
// up or down: its stand-off). While a drag goes on only the outline follows the pointer; on the
// release the one field it changed is handed on (editRequested) to become one undoable scene edit,
// rounded to 0.01 mm and kept at least two automata across (a stand-off at least 0). Scenes without
// plates and rod (chain, compression) have no handles.
//
// The geometry is the builder's: plates stacked downwards from y = 0, each `gap` below the one
// above, centred on x = 0; the rod's nose `standoff` above y = 0 (at least 0.1 d), its axis at the
// obliquity from the normal.
#pragma once

#include "VtkView.hpp"

#include "mca/SceneDesc.hpp"

#include <QObject>
#include <QPointF>
#include <QPolygonF>
#include <QString>

#include <memory>
#include <optional>

class vtkRenderer;

namespace mca::ui {

class SceneHandles : public QObject, public ViewDragHandler {
    Q_OBJECT

public:
    enum class Kind { None, Rod, PlateWidth, PlateThickness };
    struct Hit {
        Kind kind = Kind::None;
        int plate = -1;   // for the plate handles
        double side = 1;  // PlateWidth: +1 the right edge, -1 the left one
    };

    // Adds the overlay's actor to `renderer` (kept alive longer than this object by the caller).
    explicit SceneHandles(vtkRenderer* renderer, QObject* parent = nullptr);
    ~SceneHandles() override;

    // The scene being set up, or none (a run is shown): no outlines, no handles. Ends any drag.
    void setScene(const SceneDesc* scene);
    bool active() const { return scene_.has_value() && scene_->type == SceneType::Penetration; }

    // The outlines now (the dragged geometry during a drag), world m: the plates in order, then
    // the rod (empty without an active scene).
    QList<QPolygonF> outlines() const;
    // The rod's outline and centre, world m (for tests and the cursor).
    QPolygonF rodOutline() const;
    QPointF rodCentre() const;

    Hit hitTest(QPointF world, double perPixel) const;
    bool isDragging() const { return drag_.kind != Kind::None; }

    // Re-lays the overlay for the current geometry and zoom; call before each render.
    void updateOverlay(double perPixel);

    // ViewDragHandler.
    bool pressAt(QPointF world, double perPixel) override;
    void dragTo(QPointF world) override;
    void releaseAt(QPointF world) override;
    Qt::CursorShape cursorAt(QPointF world, double perPixel) const override;

signals:
    // A finished drag: set `path` to `value` (SI) as one undoable edit named `what`.
    void editRequested(const QString& path, double value, const QString& what);
    void dragMoved();

private:
    // The value of the drag's field for a pointer at `world`, after rounding and clamping.
    double dragValue(QPointF world) const;
    void applyDrag(SceneDesc& scene, double value) const;

    struct Impl;
    std::unique_ptr<Impl> d_;
    std::optional<SceneDesc> scene_;   // as set
    std::optional<SceneDesc> dragged_; // with the drag's value, while dragging
    Hit drag_;
    QPointF dragStart_;
    double startValue_ = 0.0;
};

} // namespace mca::ui

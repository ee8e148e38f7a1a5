// MeasureTool: the ruler of the live view. While it is on, a left drag in the view draws a
// segment from where it was pressed to where it is released (a line over the automata, with
// marks at its ends); its ends and length are the ruler's reading and the line along which the
// MeasurePanel samples the shown field (the line profile). While it is off, left drags go to the
// scene's drag handles (`fallback`), as before.
#pragma once

#include "VtkView.hpp"

#include <QObject>
#include <QPointF>

#include <memory>

class vtkRenderer;

namespace mca::ui {

class MeasureTool : public QObject, public ViewDragHandler {
    Q_OBJECT

public:
    MeasureTool(vtkRenderer* renderer, ViewDragHandler* fallback, QObject* parent = nullptr);
    ~MeasureTool() override;

    void setActive(bool on);
    bool active() const { return active_; }
    bool hasSegment() const { return has_; }
    QPointF a() const { return a_; }
    QPointF b() const { return b_; }
    double length() const; // m
    void setSegment(QPointF a, QPointF b);
    void clear();
    // Rebuilds the line (before each render: the end marks are a few pixels long).
    void updateOverlay(double perPixel);

    bool pressAt(QPointF world, double perPixel) override;
    void dragTo(QPointF world) override;
    void releaseAt(QPointF world) override;
    Qt::CursorShape cursorAt(QPointF world, double perPixel) const override;

signals:
    void segmentChanged(); // a drag ended, or setSegment / clear
    void segmentMoved();   // during a drag

private:
    struct Impl;
    std::unique_ptr<Impl> d_;
    ViewDragHandler* fallback_;
    bool active_ = false, has_ = false, dragging_ = false, fallbackDrag_ = false;
    QPointF a_, b_;
};

} // namespace mca::ui

// MeasurePanel: the ruler and the line profile of the live view. "Ruler and profile" switches
// the view's MeasureTool on: a left drag draws a segment; the panel gives its ends, its length
// and its angle, and plots the field the view colours by along it (samples every so often from A
// to B, each the value of the automaton whose disc holds the point, none between automata),
// exportable as CSV. The profile follows the snapshots shown (at most a few times a second
// during a run) and the field chosen.
//
// Object names: the switch "measureMode", the reading "measureText", the chart view
// "profileChart", the export button "exportProfile".
#pragma once

#include "mca/Snapshot.hpp"

#include <QElapsedTimer>
#include <QPointF>
#include <QWidget>

#include <vector>

class QChart;
class QLabel;
class QLineSeries;
class QPushButton;
class QValueAxis;

namespace mca::ui {

class MeasureTool;
class ViewPanel;

struct ProfilePoint {
    double distance; // from A, m
    double x, y;     // m
    double value;    // SI; NaN where no automaton holds the point
};

// The field `f` of `s` sampled at `samples` points from a to b (both ends included).
std::vector<ProfilePoint> lineProfile(const Snapshot& s, Field f, QPointF a, QPointF b,
                                      int samples);

class MeasurePanel : public QWidget {
    Q_OBJECT

public:
    static constexpr int kSamples = 200;

    MeasurePanel(ViewPanel* view, QWidget* parent = nullptr);

    // Recomputes the profile now (`throttled`: unless it was done less than 0.3 s ago).
    void refresh(bool throttled = false);
    const std::vector<ProfilePoint>& profile() const { return profile_; }
    QString text() const;
    // distance (mm), the field (its display unit), x and y (mm); atomic; no question asked.
    bool exportCsv(const QString& path, QString* error = nullptr) const;

    QSize sizeHint() const override { return {420, 220}; }

private:
    ViewPanel* view_;
    MeasureTool* tool_;
    QPushButton* mode_ = nullptr;
    QLabel* text_ = nullptr;
    QChart* chart_ = nullptr;
    QLineSeries* series_ = nullptr;
    QValueAxis* x_ = nullptr;
    QValueAxis* y_ = nullptr;
    QPushButton* export_ = nullptr;
    std::vector<ProfilePoint> profile_;
    Field field_ = Field::Pressure;
    double scale_ = 1.0; // display unit per SI of the profile shown
    QString unit_;
    QElapsedTimer since_;
};

} // namespace mca::ui

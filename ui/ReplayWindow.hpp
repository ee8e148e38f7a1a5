// ReplayWindow: a finished (or running, or killed) run replayed from its results.h5: the view of
// any frame, a timeline to scrub, play/pause, playback speed, a step back and forward; the
// history plot with a cursor at the frame's time. "Compare with..." opens a second run: its view
// beside the first at its frame nearest to the same simulated time, its history overlaid on the
// same plot.
//
// File > Open results... of the main window opens one (MainWindow wires only that). A file that
// cannot be read is refused with a dialog naming it and what is wrong (open() returns false and
// the reason when no dialog is wanted: the tests).
//
// Object names: "replayTimeline" (QSlider, one step per frame), "replayPlay", "replayStepBack",
// "replayStepForward", "replaySpeed", "replayTime", "replayColumn", "replayPlot" (QChartView),
// "replayCompare", "replayView", "replayCompareView" (ViewPanels).
#pragma once

#include "ResultsReplay.hpp"

#include <QTimer>
#include <QWidget>

#include <memory>

class QChart;
class QChartView;
class QComboBox;
class QLabel;
class QLineSeries;
class QPushButton;
class QSlider;
class QToolButton;
class QValueAxis;

namespace mca::ui {

class ViewPanel;

class ReplayWindow : public QWidget {
    Q_OBJECT

public:
    explicit ReplayWindow(QWidget* parent = nullptr);
    ~ReplayWindow() override;

    // Opens the run (its directory or its results.h5). quiet: no dialog on failure.
    bool open(const QString& path, QString* error = nullptr, bool quiet = false);
    bool openComparison(const QString& path, QString* error = nullptr, bool quiet = false);

    std::size_t frame() const { return frame_; }
    void showFrame(std::size_t k);
    bool playing() const { return timer_.isActive(); }
    void setPlaying(bool on);
    double speed() const;
    // The plot's cursor: the simulated time (s) it stands at; the runs plotted.
    double cursorTime() const { return cursorTime_; }
    int plottedRuns() const;
    ViewPanel* view() const { return view_; }
    ViewPanel* compareView() const { return compareView_; }
    const ResultsReplay& replay() const { return primary_; }

private:
    void tick();
    void replot();
    void moveCursor();

    ResultsReplay primary_, other_;
    Snapshot snapshot_, otherSnapshot_; // what the views show (they keep pointers)
    std::size_t frame_ = 0;
    double pending_ = 0.0; // fractional frames of playback not yet shown
    double cursorTime_ = 0.0;
    QTimer timer_;

    ViewPanel* view_ = nullptr;
    ViewPanel* compareView_ = nullptr;
    QSlider* timeline_ = nullptr;
    QPushButton* play_ = nullptr;
    QToolButton* back_ = nullptr;
    QToolButton* forward_ = nullptr;
    QComboBox* speed_ = nullptr;
    QComboBox* column_ = nullptr;
    QLabel* time_ = nullptr;
    QPushButton* compare_ = nullptr;
    QChart* chart_ = nullptr;
    QChartView* plot_ = nullptr;
    QValueAxis* xAxis_ = nullptr;
    QValueAxis* yAxis_ = nullptr;
    QLineSeries* cursor_ = nullptr;
    double yMin_ = 0.0, yMax_ = 1.0;
};

// File > Open results...: asks for a run directory and opens it in a new ReplayWindow (deleted
// when closed); null when cancelled or refused (with a dialog saying why).
ReplayWindow* openReplay(QWidget* parent);

} // namespace mca::ui

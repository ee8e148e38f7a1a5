// RunPanel: the run controls (buttons for the window's run actions) and the run's progress: a bar
// of simulated time against the end time, the state, steps per second, automaton-steps per second
// and the estimated time left (from the simulated time advanced per wall second so far).
//
// A run that ended badly (unstable, failed) leaves its message in a red label beside the progress
// until the next run or Reset (setMessage).
//
// Object names: "progress" (the bar), "runState", "rate", "eta", "runMessage"; the buttons take
// their actions' object names with a "button:" prefix.
#pragma once

#include "mca/Snapshot.hpp"

#include <QWidget>

class QAction;
class QLabel;
class QProgressBar;

namespace mca::ui {

class RunPanel : public QWidget {
    Q_OBJECT

public:
    explicit RunPanel(const QList<QAction*>& actions, QWidget* parent = nullptr);

    void showProgress(const Snapshot& s);
    void clearProgress();
    QString stateText() const;
    // The run's message ("" hides it); `problem` shows it in red.
    void setMessage(const QString& text, bool problem);
    QString message() const;

private:
    QProgressBar* bar_ = nullptr;
    QLabel* state_ = nullptr;
    QLabel* rate_ = nullptr;
    QLabel* eta_ = nullptr;
    QLabel* message_ = nullptr;
};

// What a run that ended normally should still say ("" when nothing): the shock adiabat's capped
// branch (from the runner's `message`, explained), a deformation past 100 % in `history` (the
// driven end went through the specimen).
QString runEndWarning(const QString& message, const SeriesHistory& history);

// "1 h 02 min", "3 min 05 s", "12 s", "?" for an unknown duration, s.
QString formatDuration(double seconds);

} // namespace mca::ui

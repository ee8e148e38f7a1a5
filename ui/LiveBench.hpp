// LiveBench: `mca-studio --bench-live`, the live view's cost measured
// (docs/architecture.md "Benchmarks": speed is measured here, never asserted by wall time in a
// test).
//
// Three phases of the same scene, each for a fixed wall time: the solver in its runner with a
// reader that only takes snapshots at 30 Hz (no view), then the main window running it with the
// live view and plots, the solver at the window's default priority and at a lower one (nice 5).
// It reports solver throughput (automaton-steps per second) in each, the automaton-steps per CPU
// second of the solver's threads and the cores they had (from /proc: what the view costs the
// solver itself, apart from the cores that other programs take), the CPU of the rest of the
// program, the snapshots published per second, the frame time of the live view (paintGL: VTK's
// render and the blit), the frames drawn, and the GUI event loop's latency while the solver runs
// (how late a 10 ms timer fires: the delay a click or a key waits for).
#pragma once

#include <QElapsedTimer>
#include <QObject>
#include <QTextStream>
#include <QTimer>

#include <vector>

namespace mca::ui {

// Measures how late the event loop serves a repeating timer, ms.
class EventLoopProbe : public QObject {
    Q_OBJECT

public:
    explicit EventLoopProbe(int intervalMs = 10, QObject* parent = nullptr);
    void start();
    void stop();
    std::size_t samples() const { return lateMs_.size(); }
    double meanMs() const;
    double maxMs() const;
    double percentileMs(double p) const; // p in [0, 100]

private:
    QTimer timer_;
    QElapsedTimer clock_;
    qint64 lastNs_ = 0;
    int intervalMs_;
    std::vector<double> lateMs_;
};

// Runs the bench on the scene file (or, when empty, a 50000-automaton chain) for `seconds` per
// phase and prints the table to `out`. Needs a QApplication and a display. Returns an exit code.
int runLiveBench(const QString& scenePath, double seconds, QTextStream& out);

} // namespace mca::ui

// RunController: the GUI's side of a SolverRunner (docs/architecture.md "Present").
//
// It owns the runner of the current run and a QTimer at about 30 Hz that takes the newest
// snapshot: the GUI thread never waits for the solver and never reads its state, it only reads
// snapshots, and it receives at most one snapshotTaken() per tick however fast the solver
// publishes (no queued signal per solver step flooding the event queue). The time-series rows of
// each snapshot taken are appended to the run's SeriesHistory, which therefore holds every row
// exactly once.
//
// The snapshot returned by snapshot() belongs to the runner's triple buffer: it stays valid until
// the next tick or until the run is discarded; copy what must outlive that.
#pragma once

#include "mca/SceneDesc.hpp"
#include "mca/Snapshot.hpp"
#include "mca/SolverRunner.hpp"

#include <QObject>
#include <QTimer>

#include <memory>

namespace mca::ui {

class RunController : public QObject {
    Q_OBJECT

public:
    explicit RunController(QObject* parent = nullptr);
    ~RunController() override;

    // Starts a run of `scene`, replacing (and stopping) any current one.
    void start(const SceneDesc& scene, const RunnerOptions& options = {});
    // Stops the current run if it is still going and forgets it and its results.
    void discard();

    bool hasRun() const { return runner_ != nullptr; }
    // Running or paused: the solver thread still has work.
    bool isActive() const { return runner_ && !isFinal(state_) ; }
    RunState state() const { return state_; }
    // The newest snapshot taken, or null before the first (or with no run).
    const Snapshot* snapshot() const;
    const SeriesHistory& history() const { return history_; }
    const SceneDesc& scene() const { return scene_; }
    // Snapshots taken by this controller in this run (the solver may have published more).
    long snapshotsTaken() const { return taken_; }

    void pause();
    void resume();
    void step();
    void stop();
    void setFieldMask(FieldMask mask);
    // The solver's wall-time publishing interval for the current run, s (SolverRunner's cadence).
    // The window matches it to what the view can draw: a snapshot no frame shows is work wasted
    // on the solver thread.
    void setPublishInterval(double seconds);
    double publishInterval() const { return publishInterval_; }
    void setPollInterval(int milliseconds);
    int pollInterval() const { return timer_.interval(); }

signals:
    void snapshotTaken();
    void stateChanged(mca::RunState state);
    // The run reached a final state (finished, stopped, unstable, failed), with its message.
    void runEnded(mca::RunState state, const QString& message);

private slots:
    void poll();

private:
    std::unique_ptr<SolverRunner> runner_;
    SceneDesc scene_;
    SeriesHistory history_;
    RunState state_ = RunState::Starting;
    long taken_ = 0;
    double publishInterval_ = 1.0 / 30.0;
    QTimer timer_;
};

} // namespace mca::ui

// SolverRunner: runs one scene on its own thread and publishes Snapshots
// (docs/architecture.md "Publish").
//
// The runner builds the Simulation and steps it on a std::jthread; that thread alone touches the
// solver state. Other threads talk to it in two ways only:
// - commands (pause, resume, single step, stop, publish cadence, field mask, pause-at-time), queued
//   under a mutex and applied by the solver thread between two steps;
// - snapshots, through a triple buffer: the solver fills its back slot, then swaps it with the
//   middle slot in one atomic exchange (a "fresh" bit marks an untaken middle); the reader swaps
//   the middle with its front slot when the bit is set. Neither side ever waits for the other, the
//   reader always gets the newest complete snapshot, and a slot is never read while written.
//
// A snapshot is published every `publishEverySteps` steps (0: off) or when `publishInterval` of
// wall time has passed since the last one (about 1/30 s by default, the GUI's frame rate), and at
// every change of state (paused, a single step done, finished, stopped, unstable, failed).
//
// Nothing the solver does can throw through the runner: numerical instability ends the run with
// RunState::Unstable and the Simulation's message; a scene that cannot be built or is too long
// ends it with RunState::Failed and the reason. The destructor stops the thread and joins it,
// whatever the thread is doing (running, paused, finished).
//
// Exactly one thread may be the reader (takeNewest/snapshot); commands may come from any thread.
#pragma once

#include "mca/SceneDesc.hpp"
#include "mca/Simulation.hpp"
#include "mca/Snapshot.hpp"

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <stop_token>
#include <thread>
#include <vector>

namespace mca {

class Simulation;

struct RunnerOptions {
    int publishEverySteps = 0;           // publish every k steps; 0 = by wall time only
    double publishInterval = 1.0 / 30.0; // s of wall time between snapshots; <= 0 = off
    FieldMask fields = FieldMask::all(); // fields copied into each snapshot
    // Simulated time between rows of the time series, s. Negative (the default): the scene's
    // output.history_interval, but at most kDefaultSeriesRows rows over the run; 0: every step.
    double seriesInterval = -1.0;
    bool startPaused = false; // build, publish t = 0, then wait for resume/step
    double pauseAtTime = std::numeric_limits<double>::infinity(); // s; pause once time >= this
    // Nice value of the solver thread (Linux, 0..19; 0 leaves it alone). A GUI on few cores
    // raises it so that its own thread (and the X server and llvmpipe) get the CPU when they need
    // it; the solver still has every cycle they leave.
    int niceness = 0;
    // OpenMP threads of the solver's loops (0: OpenMP's default, every core). A window leaves
    // one core to itself and the renderer (MainWindow::solverThreads()).
    int threads = 0;
};

class SolverRunner {
public:
    static constexpr double kDefaultSeriesRows = 20000.0;

    // Starts the solver thread at once. The scene is copied; building it happens on that thread
    // (a failure there shows as RunState::Failed).
    explicit SolverRunner(SceneDesc scene, RunnerOptions options = {});
    ~SolverRunner();
    SolverRunner(const SolverRunner&) = delete;
    SolverRunner& operator=(const SolverRunner&) = delete;

    // Commands, from any thread; applied between steps, in the order given. Commands after the
    // run has ended are ignored.
    void pause();
    void resume();
    void stepOnce(); // one step, then paused (pauses first if running)
    void stop();     // ends the run (RunState::Stopped) before its end time
    void setPublishCadence(int everySteps, double intervalSeconds);
    void setFieldMask(FieldMask mask); // publishes at once when paused, so the view can update
    void pauseAt(double time);         // pause as soon as the simulated time reaches `time`, s

    // Reader side (one thread). takeNewest() swaps in the newest published snapshot and returns
    // true if there was one newer than the last taken; snapshot() is the one taken last (a default
    // Snapshot in RunState::Starting before the first). It stays valid and unchanged until the
    // next takeNewest().
    bool takeNewest();
    const Snapshot& snapshot() const { return slots_[front_]; }

    // Convenience for readers that have nothing else to do (tests, the offscreen exporter): takes
    // snapshots until `done` returns true for one, sleeping briefly between polls, or until the
    // timeout. Returns whether `done` became true. The GUI never calls this.
    template <typename Pred> bool waitFor(Pred done, std::chrono::milliseconds timeout) {
        const auto until = std::chrono::steady_clock::now() + timeout;
        for (;;) {
            takeNewest();
            if (done(snapshot())) return true;
            if (std::chrono::steady_clock::now() >= until) return false;
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
    }

    // True once the solver thread has published its final snapshot and returned.
    bool ended() const { return ended_.load(std::memory_order_acquire); }
    // Number of snapshots published so far (for measurements).
    std::int64_t published() const { return published_.load(std::memory_order_relaxed); }

private:
    struct Command {
        enum class Kind { Pause, Resume, Step, Stop, Cadence, Mask, PauseAt };
        explicit Command(Kind k, int s = 0, double v = 0.0, FieldMask m = {})
            : kind(k), steps(s), value(v), mask(m) {}
        Kind kind;
        int steps;    // Step: how many; Cadence: every k steps
        double value; // Cadence: wall interval, s; PauseAt: simulated time, s
        FieldMask mask;
    };

    void post(Command c);
    void threadMain(std::stop_token stop);
    // Applies queued commands; returns false when the run must end (Stop).
    bool applyCommands(Simulation& sim);
    void sampleSeries(const Simulation& sim);
    void publish(const Simulation* sim);
    void setState(RunState s);

    // Fixed at construction.
    SceneDesc scene_;
    RunnerOptions options_;

    // Command queue (any thread -> solver thread).
    std::mutex commandMutex_;
    std::condition_variable_any commandCv_;
    std::vector<Command> commands_;
    std::atomic<bool> commandsPending_{false};

    // Solver-thread state.
    RunState state_ = RunState::Starting;
    std::string message_;
    int pendingSteps_ = 0;  // single steps still to do before pausing
    bool announce_ = false; // a state change not yet published
    double seriesInterval_ = 0.0;
    double nextSeriesTime_ = 0.0;
    std::int64_t lastSeriesStep_ = -1;
    std::unique_ptr<SeriesSampler> sampler_;
    std::vector<std::string> seriesColumns_;
    std::vector<double> pendingSeries_; // rows not yet known to be delivered, row-major
    BodyEnergies bodies_;               // a series row's energies per body (scratch)
    std::int64_t pendingFirstRow_ = 0;  // run-wide number of pendingSeries_'s first row
    std::int64_t deliveredEnd_ = 0;     // rows below this were in the last published snapshot
    std::int64_t serial_ = 0;
    double wallSeconds_ = 0.0; // running time before the current running stretch
    std::chrono::steady_clock::time_point runningSince_;
    std::chrono::steady_clock::time_point lastPublish_;
    int stepsSincePublish_ = 0;

    // Triple buffer. Writer owns slots_[back_], reader owns slots_[front_], middle_ holds the
    // third index, with kFresh set while it holds a snapshot the reader has not taken.
    static constexpr std::uint8_t kFresh = 4;
    std::array<Snapshot, 3> slots_;
    std::uint8_t back_ = 0;
    std::atomic<std::uint8_t> middle_{1};
    std::uint8_t front_ = 2;

    std::atomic<std::int64_t> published_{0};
    std::atomic<bool> ended_{false};
    std::jthread thread_; // last: started after every member above exists, stopped first
};

} // namespace mca

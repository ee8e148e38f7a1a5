// SolverRunner: the solver thread's loop, its command handling and the triple buffer's writer.
//
// The loop, between two steps: apply queued commands; if paused (and no single step is owed),
// publish a pending state change and sleep until a command or a stop request arrives; otherwise
// step, check for instability, sample the time series when due, honour pause-at-time and the end
// time, and publish when the cadence says so. Wall time is counted only while running, so the
// throughput figures do not include pauses.
#include "mca/SolverRunner.hpp"

#include <omp.h>

#include "mca/Measures.hpp"
#include "mca/Run.hpp"
#include "mca/SceneBuilder.hpp"
#include "mca/SceneKind.hpp"
#include "mca/Simulation.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <optional>
#include <sys/resource.h>
#include <unistd.h>

namespace mca {

namespace {
using Clock = std::chrono::steady_clock;
}

SolverRunner::SolverRunner(SceneDesc scene, RunnerOptions options)
    : scene_(std::move(scene)), options_(options) {
    thread_ = std::jthread([this](std::stop_token stop) { threadMain(stop); });
}

SolverRunner::~SolverRunner() {
    // request_stop wakes a paused solver (its wait takes the stop token); the step loop checks the
    // token between steps, so the join waits for one step at most.
    thread_.request_stop();
    if (thread_.joinable()) thread_.join();
}

// ---------------------------------------------------------------------------------------------
// Commands.

void SolverRunner::post(Command c) {
    {
        std::lock_guard lock(commandMutex_);
        commands_.push_back(c);
        commandsPending_.store(true, std::memory_order_release);
    }
    commandCv_.notify_one();
}

void SolverRunner::pause() {
    post(Command(Command::Kind::Pause));
}
void SolverRunner::resume() {
    post(Command(Command::Kind::Resume));
}
void SolverRunner::stepOnce() {
    post(Command(Command::Kind::Step, 1));
}
void SolverRunner::stop() {
    post(Command(Command::Kind::Stop));
}
void SolverRunner::setPublishCadence(int everySteps, double intervalSeconds) {
    post(Command(Command::Kind::Cadence, everySteps, intervalSeconds));
}
void SolverRunner::setFieldMask(FieldMask mask) {
    post(Command(Command::Kind::Mask, 0, 0.0, mask));
}
void SolverRunner::pauseAt(double time) {
    post(Command(Command::Kind::PauseAt, 0, time));
}

bool SolverRunner::applyCommands(Simulation& sim) {
    std::vector<Command> todo;
    {
        std::lock_guard lock(commandMutex_);
        todo.swap(commands_);
        commandsPending_.store(false, std::memory_order_relaxed);
    }
    for (const Command& c : todo) {
        switch (c.kind) {
        case Command::Kind::Pause:
            if (state_ == RunState::Running) setState(RunState::Paused);
            break;
        case Command::Kind::Resume:
            pendingSteps_ = 0;
            setState(RunState::Running);
            break;
        case Command::Kind::Step:
            setState(RunState::Paused);
            pendingSteps_ += c.steps;
            break;
        case Command::Kind::Stop:
            return false;
        case Command::Kind::Cadence:
            options_.publishEverySteps = std::max(0, c.steps);
            options_.publishInterval = c.value;
            break;
        case Command::Kind::Mask:
            options_.fields = c.mask;
            announce_ = true; // a paused view gets the newly selected fields at once
            break;
        case Command::Kind::PauseAt:
            options_.pauseAtTime = c.value;
            if (state_ == RunState::Running && sim.time() >= c.value) setState(RunState::Paused);
            break;
        }
    }
    return true;
}

// ---------------------------------------------------------------------------------------------
// Solver thread.

void SolverRunner::setState(RunState s) {
    if (s == state_) return;
    const auto now = Clock::now();
    if (state_ == RunState::Running)
        wallSeconds_ += std::chrono::duration<double>(now - runningSince_).count();
    if (s == RunState::Running) runningSince_ = now;
    state_ = s;
    announce_ = true;
}

void SolverRunner::sampleSeries(const Simulation& sim) {
    if (sim.steps() == lastSeriesStep_) return;
    lastSeriesStep_ = sim.steps();
    const EnergyBalance e = sim.energy(&bodies_);
    sampler_->sample(sim, e, bodies_, pendingSeries_);
    nextSeriesTime_ = sim.time() + seriesInterval_;
}

void SolverRunner::publish(const Simulation* sim) {
    Snapshot& s = slots_[back_];
    if (sim) {
        fillSnapshot(*sim, s, options_.fields);
    } else {
        s.x.clear();
        s.y.clear();
        s.radius.clear();
        for (auto& f : s.fields) f.clear();
        s.available.fill(false);
    }
    s.serial = ++serial_;
    s.endTime = scene_.solver.endTime;
    double wall = wallSeconds_;
    if (state_ == RunState::Running)
        wall += std::chrono::duration<double>(Clock::now() - runningSince_).count();
    s.wallSeconds = wall;
    s.automatonStepsPerSecond =
        wall > 0.0 ? static_cast<double>(s.automata()) * static_cast<double>(s.step) / wall : 0.0;
    s.state = state_;
    s.message = message_;

    if (s.series.columns != seriesColumns_) s.series.columns = seriesColumns_;
    s.series.firstRow = pendingFirstRow_;
    s.series.values.assign(pendingSeries_.begin(), pendingSeries_.end());
    const std::size_t width = std::max<std::size_t>(seriesColumns_.size(), 1);
    const std::int64_t publishedEnd =
        pendingFirstRow_ + static_cast<std::int64_t>(pendingSeries_.size() / width);

    // The flip. The release half publishes the slot's contents to the reader; the acquire half
    // makes the reader's last reads of the slot we get back happen before we write into it.
    const std::uint8_t old =
        middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = old & 3u;
    if (!(old & kFresh)) {
        // The reader took the previous snapshot, so the rows it carried are delivered.
        const std::int64_t drop =
            std::min(deliveredEnd_ - pendingFirstRow_,
                     static_cast<std::int64_t>(pendingSeries_.size() / width));
        if (drop > 0) {
            pendingSeries_.erase(
                pendingSeries_.begin(),
                pendingSeries_.begin() +
                    static_cast<std::ptrdiff_t>(static_cast<std::size_t>(drop) * width));
            pendingFirstRow_ += drop;
        }
    }
    deliveredEnd_ = publishedEnd; // delivered once the reader takes this snapshot
    lastPublish_ = Clock::now();
    stepsSincePublish_ = 0;
    announce_ = false;
    published_.fetch_add(1, std::memory_order_relaxed);
}

void SolverRunner::threadMain(std::stop_token stop) {
    if (options_.niceness > 0) // per thread on Linux: PRIO_PROCESS with the thread's id
        setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), std::min(options_.niceness, 19));
    if (options_.threads > 0) omp_set_num_threads(options_.threads); // this thread's regions
    std::unique_ptr<Simulation> sim;
    // Ends the run: the final snapshot, then the flag readers may poll. `message` replaces the
    // current one (a warning, or none) when given.
    auto finish = [&](RunState s, std::optional<std::string> message) {
        setState(s);
        if (message) message_ = std::move(*message);
        const bool whole =
            sim && sampler_ &&
            !(sim->stopped() && sim->instability()->kind == Instability::Kind::NonFinite);
        if (whole) { // the batch run's results of the same state (summary.json)
            nlohmann::json results = nlohmann::json::object();
            summarizeResults(results, sampler_->recorder(), *sim, sim->energy());
            slots_[back_].summary = results.dump();
        }
        publish(sim.get());
        ended_.store(true, std::memory_order_release);
    };
    try {
        sim = buildSimulation(scene_);
        sampler_ = std::make_unique<SeriesSampler>(scene_, *sim);
    } catch (const std::exception& e) {
        sim.reset();
        finish(RunState::Failed, std::string("cannot build the scene: ") + e.what());
        return;
    }
    // The same guard as the batch run (Run.cpp): refuse a scene that would take too many steps.
    const double endTime = scene_.solver.endTime;
    if (auto problem = stepBudgetProblem(scene_, *sim)) {
        finish(RunState::Failed, std::move(*problem));
        return;
    }

    seriesColumns_ = sampler_->columns();
    seriesInterval_ = options_.seriesInterval >= 0.0
                          ? options_.seriesInterval
                          : std::max(scene_.output.historyInterval, endTime / kDefaultSeriesRows);
    try {
        setState(options_.startPaused ? RunState::Paused : RunState::Running);
        sampleSeries(*sim);
        publish(sim.get());
        bool warned = false;
        for (;;) {
            if (commandsPending_.load(std::memory_order_acquire) && !applyCommands(*sim)) {
                char buf[96];
                std::snprintf(buf, sizeof buf, "stopped at t = %.6g s (step %lld)", sim->time(),
                              static_cast<long long>(sim->steps()));
                finish(RunState::Stopped, buf);
                break;
            }
            if (stop.stop_requested()) {
                finish(RunState::Stopped, "stopped: the runner was closed");
                break;
            }
            if (state_ == RunState::Paused && pendingSteps_ == 0) {
                if (announce_) publish(sim.get());
                std::unique_lock lock(commandMutex_);
                commandCv_.wait(lock, stop, [&] { return !commands_.empty(); });
                continue;
            }

            sim->step();
            ++stepsSincePublish_;
            if (!sim->stopped()) sampler_->recorder().everyStep(*sim); // as the batch run does
            if (sim->stopped()) {
                sampleSeries(*sim);
                finish(RunState::Unstable, sim->instability()->message());
                break;
            }
            if (sim->time() >= nextSeriesTime_) sampleSeries(*sim);
            if (!warned && !sim->cappedWarning().empty()) {
                warned = true;
                message_ = sim->cappedWarning();
                announce_ = true;
            }
            bool now = false;
            if (pendingSteps_ > 0 && --pendingSteps_ == 0) now = true; // a single step is shown
            if (state_ == RunState::Running && sim->time() >= options_.pauseAtTime) {
                options_.pauseAtTime = std::numeric_limits<double>::infinity();
                setState(RunState::Paused);
            }
            // The batch run's end criteria (Run.cpp).
            if (reachedEndTime(*sim, endTime) || !sampler_->recorder().decided().empty()) {
                sampleSeries(*sim);
                finish(RunState::Finished, std::nullopt);
                break;
            }
            if (!now && !announce_) {
                const bool bySteps = options_.publishEverySteps > 0 &&
                                     stepsSincePublish_ >= options_.publishEverySteps;
                const bool byTime =
                    options_.publishInterval > 0.0 &&
                    std::chrono::duration<double>(Clock::now() - lastPublish_).count() >=
                        options_.publishInterval;
                now = bySteps || byTime;
            }
            if (now || announce_) publish(sim.get());
        }
    } catch (const std::exception& e) {
        // Nothing in the loop is expected to throw (bad_alloc could); end cleanly, never crash.
        finish(RunState::Failed, std::string("the run failed: ") + e.what());
    }
}

// ---------------------------------------------------------------------------------------------
// Reader side.

bool SolverRunner::takeNewest() {
    if (!(middle_.load(std::memory_order_relaxed) & kFresh)) return false;
    front_ = middle_.exchange(front_, std::memory_order_acq_rel) & 3u;
    return true;
}

} // namespace mca

// RunController: runner lifetime, the 30 Hz poll, and the accumulated time series.
#include "RunController.hpp"

namespace mca::ui {

RunController::RunController(QObject* parent) : QObject(parent) {
    timer_.setInterval(33); // about 30 Hz: the view never needs more
    connect(&timer_, &QTimer::timeout, this, &RunController::poll);
}

RunController::~RunController() { discard(); }

void RunController::start(const SceneDesc& scene, const RunnerOptions& options) {
    discard();
    scene_ = scene;
    state_ = RunState::Starting;
    publishInterval_ = options.publishInterval;
    runner_ = std::make_unique<SolverRunner>(scene, options);
    timer_.start();
    emit stateChanged(state_);
}

void RunController::discard() {
    timer_.stop();
    runner_.reset(); // stops the solver thread and joins it (at most one step away)
    history_.clear();
    taken_ = 0;
    state_ = RunState::Starting;
}

const Snapshot* RunController::snapshot() const {
    if (!runner_ || taken_ == 0) return nullptr;
    return &runner_->snapshot();
}

void RunController::poll() {
    if (!runner_ || !runner_->takeNewest()) return;
    const Snapshot& s = runner_->snapshot();
    ++taken_;
    history_.append(s.series);
    const RunState before = state_;
    state_ = s.state;
    emit snapshotTaken();
    if (state_ != before) emit stateChanged(state_);
    if (isFinal(state_)) {
        timer_.stop(); // nothing more will come
        emit runEnded(state_, QString::fromStdString(s.message));
    }
}

void RunController::pause() {
    if (runner_) runner_->pause();
}
void RunController::resume() {
    if (runner_) runner_->resume();
}
void RunController::step() {
    if (runner_) runner_->stepOnce();
}
void RunController::stop() {
    if (runner_) runner_->stop();
}
void RunController::setFieldMask(FieldMask mask) {
    if (runner_) runner_->setFieldMask(mask);
}
void RunController::setPublishInterval(double seconds) {
    publishInterval_ = seconds;
    if (runner_) runner_->setPublishCadence(0, seconds);
}
void RunController::setPollInterval(int ms) { timer_.setInterval(std::max(1, ms)); }

} // namespace mca::ui

// Steps 1-2 of the 2D step (docs/formulation.md 5): V, omega += a dt/2; R, theta += V dt. With
// contacts, the largest displacement since the contact list was built comes along (the contact
// search rebuilds its list when it passes half the skin).
#include "step/Views.hpp"
#include "step/Work.hpp"

namespace mca {

namespace {

struct DriftParams {
    double h, dt, period;
    bool track; // the contact list exists: measure the move since its build
    const double* __restrict xAtBuild;
    const double* __restrict yAtBuild;
};

// One block of the pass (the view by value: step/Views.hpp); returns the largest squared move.
[[gnu::noinline]] double driftBlock(step::AutomatonView a, const DriftParams& c, std::size_t begin,
                                    std::size_t end) {
    const double h = c.h, dt = c.dt, period = c.period;
    double move2 = 0.0;
    for (std::size_t k = begin; k < end; ++k) {
        a.vx[k] += h * a.fx[k] * a.invMassX[k];
        a.vy[k] += h * a.fy[k] * a.invMassY[k];
        a.omega[k] += h * a.torque[k] * a.invInertia[k];
        a.x[k] += dt * a.vx[k];
        a.y[k] += dt * a.vy[k];
        a.theta[k] += dt * a.omega[k];
        // Keep centres inside the period so that positions stay small; pairs use minimum images.
        if (period > 0.0) a.x[k] = step::intoPeriod(a.x[k], period);
        if (c.track) {
            const double dx = a.x[k] - c.xAtBuild[k], dy = a.y[k] - c.yAtBuild[k];
            move2 = std::max(move2, dx * dx + dy * dy);
        }
    }
    return move2;
}

} // namespace

void Simulation::stageHalfKickDrift2D() {
    step::ContactSearchState& cs = work_->contacts;
    const DriftParams c{0.5 * dt_,         dt_, config.periodicWidth, cs.built, cs.xAtBuild.data(),
                        cs.yAtBuild.data()};
    const std::size_t nb = step::forBlocks(
        work_->drift, automata.size(), [&](step::DriftSums& s, std::size_t begin, std::size_t end) {
            if (work_->quiet.skipsAutomata(begin)) return;
            s.maxMove2 = driftBlock(step::AutomatonView(automata), c, begin, end);
        });
    cs.maxMove2 = 0.0;
    for (std::size_t b = 0; b < nb; ++b)
        cs.maxMove2 = std::max(cs.maxMove2, work_->drift[b].maxMove2);
}

} // namespace mca

// Steps 1-2 of the 2D step (docs/formulation.md 5): V, omega += a dt/2; R, theta += V dt. With
// contacts, the largest displacement since the contact list was built comes along (the contact
// search rebuilds its list when it passes half the skin).
#include "step/Views.hpp"
#include "step/Work.hpp"

namespace mca {

void Simulation::stageHalfKickDrift2D() {
    const double h = 0.5 * dt_, dt = dt_, period = config.periodicWidth;
    step::ContactSearchState& cs = work_->contacts;
    const bool track = cs.built;
    const double* __restrict xAtBuild = cs.xAtBuild.data();
    const double* __restrict yAtBuild = cs.yAtBuild.data();
    const std::size_t nb = step::forBlocks(
        work_->drift, automata.size(), [&](step::DriftSums& s, std::size_t begin, std::size_t end) {
            if (work_->quiet.skipsAutomata(begin)) return;
            const step::AutomatonView a(automata);
            double move2 = 0.0;
            for (std::size_t k = begin; k < end; ++k) {
                a.vx[k] += h * a.fx[k] * a.invMassX[k];
                a.vy[k] += h * a.fy[k] * a.invMassY[k];
                a.omega[k] += h * a.torque[k] * a.invInertia[k];
                a.x[k] += dt * a.vx[k];
                a.y[k] += dt * a.vy[k];
                a.theta[k] += dt * a.omega[k];
                // Keep centres inside the period so that positions stay small; pairs use minimum
                // images.
                if (period > 0.0) a.x[k] = step::intoPeriod(a.x[k], period);
                if (track) {
                    const double dx = a.x[k] - xAtBuild[k], dy = a.y[k] - yAtBuild[k];
                    move2 = std::max(move2, dx * dx + dy * dy);
                }
            }
            s.maxMove2 = move2;
        });
    cs.maxMove2 = 0.0;
    for (std::size_t b = 0; b < nb; ++b)
        cs.maxMove2 = std::max(cs.maxMove2, work_->drift[b].maxMove2);
}

} // namespace mca

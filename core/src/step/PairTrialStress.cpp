// Step 6 of the 2D step (docs/formulation.md 2.3): the elastic trial of the side forces,
// Delta s = 2G (Delta eps - Delta eps_v/3) (2G Delta eps without the many-body term) and
// Delta tau = 2G Delta gamma; the part of the work done on a linked side that (s^2 + tau^2)/4G over
// S q0 leaves out (pathI, pathJ: see energy()); and the hourglass side forces h K' (eps - n.E.n).
#include "step/Views.hpp"
#include "step/Work.hpp"

namespace mca {

namespace {

// h K' (eps - n.E.n) of the side of automaton id with central strain e, along the pair axis with
// g = (nx^2, ny^2, 2 nx ny) (0 without a fit).
inline double hourglassSide(const step::AutomatonView& a, double h, std::int32_t id, double gx,
                            double gy, double gxy, double e) {
    if (std::isnan(a.exx[id])) return 0.0;
    const double fitted = gx * a.exx[id] + gy * a.eyy[id] + gxy * a.exy[id];
    return h * a.tangentK[id] * (e - fitted);
}

// One block of the pass (the views by value: step/Views.hpp).
[[gnu::noinline]] void trialBlock(step::PairView p, step::AutomatonView a,
                                  const double* __restrict shear, double vol, double h,
                                  std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
        const bool linked = p.state[k] == PairState::Linked;
        if (!p.active[k] || !linked) p.pathI[k] = p.pathJ[k] = 0.0;
        if (!p.active[k]) {
            p.hgI[k] = p.hgJ[k] = 0.0;
            continue;
        }
        const std::int32_t i = p.i[k], j = p.j[k];
        const double Gi = shear[i];
        const double Gj = shear[j];
        const double dsI = 2.0 * Gi * (p.dEpsI[k] - vol * a.dEpsV[i]);
        const double dsJ = 2.0 * Gj * (p.dEpsJ[k] - vol * a.dEpsV[j]);
        const double sIOld = p.sI[k], sJOld = p.sJ[k], tauIOld = p.tauI[k], tauJOld = p.tauJ[k];
        if (linked) {
            // The work of s on the eps_v/3 part of the side's strain (the out-of-plane
            // deviator of plane strain), and of tau over the arm's change: Delta gamma is
            // Delta l over the current arms q (docs/formulation.md 2.2), the work S q tau
            // Delta gamma, of which (s^2 + tau^2)/4G over S q0 holds S q0 tau Delta gamma.
            const double S = p.area[k];
            p.pathI[k] += S * (vol * p.q0i[k] * (sIOld + 0.5 * dsI) * a.dEpsV[i] +
                               (p.qi[k] - p.q0i[k]) * (tauIOld + Gi * p.dGamI[k]) * p.dGamI[k]);
            p.pathJ[k] += S * (vol * p.q0j[k] * (sJOld + 0.5 * dsJ) * a.dEpsV[j] +
                               (p.qj[k] - p.q0j[k]) * (tauJOld + Gj * p.dGamJ[k]) * p.dGamJ[k]);
        }
        p.sI[k] = sIOld + dsI;
        p.sJ[k] = sJOld + dsJ;
        p.tauI[k] = tauIOld + 2.0 * Gi * p.dGamI[k];
        p.tauJ[k] = tauJOld + 2.0 * Gj * p.dGamJ[k];
        if (h <= 0.0) continue;
        if (!linked) {
            p.hgI[k] = p.hgJ[k] = 0.0;
            continue;
        }
        const double nx = p.nx[k], ny = p.ny[k];
        const double gx = nx * nx, gy = ny * ny, gxy = 2.0 * nx * ny;
        p.hgI[k] = hourglassSide(a, h, i, gx, gy, gxy, p.qi[k] / p.q0i[k] - 1.0);
        p.hgJ[k] = hourglassSide(a, h, j, gx, gy, gxy, p.qj[k] / p.q0j[k] - 1.0);
    }
}

} // namespace

void Simulation::stagePairTrialStress() {
    const step::QuietSkip& quiet = work_->quiet;
    step::forBlocks(
        work_->none, pairs.size(), [&](step::NoSums&, std::size_t begin, std::size_t end) {
            if (quiet.skipsPairs(begin, end, latticePairs_)) return;
            trialBlock(step::PairView(pairs), step::AutomatonView(automata), work_->shear.data(),
                       config.manyBody ? step::kThird : 0.0, config.hourglass, begin, end);
        });
}

} // namespace mca

// Steps 6-7 of the 2D step (docs/formulation.md 3.1 steps 1-5): per automaton the homogenised
// deviator of its linked pairs, and the radial return (laws/RadialReturn.hpp): if sigma_int >
// sigma_Y, the return factor M = sigma_Y / sigma_int by which every side of its linked pairs is
// scaled in the force stage (the homogenisation is linear, so sigma_bar lands exactly on the yield
// surface; sigma_m is not scaled), and Delta eps_p = (sigma_int - sigma_Y)/(3G + H).
#include "step/Work.hpp"

#include "mca/laws/RadialReturn.hpp"

namespace mca {

namespace {

// The homogenised deviator of automaton k from its linked pairs' parts (docs/formulation.md 3.1
// steps 1-3), D = (1/Omega0) sum S q0 (s n(x)n + tau sym(n(x)t)): for an interior automaton this
// equals sigma_bar - sigma_m I exactly (the lattice identity of docs/formulation.md 6.5), and at a
// free surface, where fewer pairs leave sum S q0 n(x)n != Omega0 I, it avoids counting the pressure
// as shear [CHOICE]. Plane strain: s_zz = -(s_xx + s_yy). Sets dxx, dyy, dxy and vonMises.
void homogeniseOne(const Pairs& p, Automata& a, const step::Incidence& inc, std::size_t k) {
    double dxx = 0.0, dyy = 0.0, dxy = 0.0;
    // w: the side's S q0 / Omega0 (computed where the incidence lists are built).
    inc.forEach(k, [&](std::size_t q, bool sideJ, double w) {
        // Linked pairs only: a contact's s and tau are the state of its contact law (capped at the
        // overlap's elastic force and by friction), not part of the automaton's stress.
        if (!p.active[q] || p.state[q] != PairState::Linked) return;
        const double nx = p.nx[q], ny = p.ny[q], tx = -ny, ty = nx;
        const double nnxx = nx * nx, nnyy = ny * ny, nnxy = nx * ny;
        const double ntxx = nx * tx, ntyy = ny * ty, ntxy = 0.5 * (nx * ty + ny * tx);
        const double s = sideJ ? p.sJ[q] : p.sI[q], tau = sideJ ? p.tauJ[q] : p.tauI[q];
        dxx += w * (s * nnxx + tau * ntxx);
        dyy += w * (s * nnyy + tau * ntyy);
        dxy += w * (s * nnxy + tau * ntxy);
    });
    a.dxx[k] = dxx;
    a.dyy[k] = dyy;
    a.dxy[k] = dxy;
    a.vonMises[k] = laws::vonMisesPlaneStrain(dxx, dyy, dxy);
}

} // namespace

bool Simulation::needsDeviator() const {
    if (config.plasticity) return true;
    if (!config.fracture) return false;
    for (const auto& m : materials) // the Drucker-Prager criterion reads the von Mises stress
        if (m.compressiveStrength > 0.0) return true;
    return false;
}

void Simulation::homogeniseStress() {
    const std::size_t n = automata.size();
    if (work_->incidence.latStart.size() != n + 1) buildIncidence(); // not initialised yet
    const step::Incidence inc = work_->lists();
    step::forBlocks(work_->none, n, [&](step::NoSums&, std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) homogeniseOne(pairs, automata, inc, k);
    });
}

void Simulation::stageAutomatonStress() {
    auto& a = automata;
    const bool plastic = config.plasticity;
    const step::Incidence inc = work_->lists();
    const std::size_t nb = step::forBlocks(
        work_->plastic, a.size(), [&](step::ReturnSums& s, std::size_t begin, std::size_t end) {
            if (work_->quiet.skipsAutomata(begin)) return;
            for (std::size_t k = begin; k < end; ++k) {
                homogeniseOne(pairs, a, inc, k);
                if (!plastic) continue;
                const MaterialModel& m = materials[a.material[k]];
                const double yield =
                    laws::yieldStress(a.xi[k], m.yieldStress, m.hardeningModulus, a.epsP[k]);
                const laws::ReturnResult r =
                    laws::radialReturn(a.vonMises[k], yield, m.shearModulus, m.hardeningModulus);
                a.returnFactor[k] = r.factor;
                if (!r.yielded) continue;
                s.plasticWork += returnDissipation(k, r.factor);
                a.epsP[k] += r.dEpsP;
                a.vonMises[k] = yield;
                a.dxx[k] *= r.factor;
                a.dyy[k] *= r.factor;
                a.dxy[k] *= r.factor;
            }
        });
    for (std::size_t b = 0; b < nb; ++b) ledger_.plastic += work_->plastic[b].plasticWork;
}

// What the radial return of automaton k (factor M) dissipates in this step, booked as the
// integrator sees it: the work its sides' stresses do over the step, at the stresses the forces
// use (the returned s_old at the start, M s_trial at the end: velocity Verlet's trapezoid), less
// the change of the energy stored in them (energy(): (s^2 + tau^2)/4G per side and the side's
// path share, which the return scales by M^2 with the rest of the deviator). Per side and
// channel this is S q0 (s_old + M s_trial)(1 - M) s_trial / 4G, the mean stress times the plastic
// strain increment; without a return it is zero. Booking the deviatoric energy above the yield
// surface instead, Omega0 (sigma_int^2 - sigma_Y^2)/6G, missed that the sides' energies do not add
// up to the homogenised deviator's (non-affine parts) and that the trial stores more than the
// returned forces do work (docs/physics-notes.md).
double Simulation::returnDissipation(std::size_t k, double M) const {
    const auto& a = automata;
    const auto& p = pairs;
    const double G = materials[a.material[k]].shearModulus;
    if (!(G > 0.0)) return 0.0;
    const double vol = config.manyBody ? step::kThird : 0.0;
    const double dEpsV = a.dEpsV[k];
    double side = 0.0, path = 0.0;
    work_->lists().forEach(k, [&](std::size_t q, bool sideJ) {
        if (!p.active[q] || p.state[q] != PairState::Linked) return;
        const double S = p.area[q], q0 = sideJ ? p.q0j[q] : p.q0i[q],
                     arm = sideJ ? p.qj[q] : p.qi[q];
        const double sT = sideJ ? p.sJ[q] : p.sI[q], tT = sideJ ? p.tauJ[q] : p.tauI[q];
        const double ds = 2.0 * G * ((sideJ ? p.dEpsJ[q] : p.dEpsI[q]) - vol * dEpsV);
        const double dGam = sideJ ? p.dGamJ[q] : p.dGamI[q];
        const double sOld = sT - ds, tOld = tT - 2.0 * G * dGam;
        side += S * q0 * ((sOld + M * sT) * sT + (tOld + M * tT) * tT);
        // The path-integrated share (stagePairTrialStress): its work at the returned stresses,
        // less what the trial stored, less what the return removes of it, (1 - M^2) E.
        const double mean = 0.5 * (sOld + M * sT) - (sOld + 0.5 * ds);
        const double meanT = 0.5 * (tOld + M * tT) - (tOld + G * dGam);
        const double stored = sideJ ? p.pathJ[q] : p.pathI[q];
        path += S * (vol * q0 * mean * dEpsV + (arm - q0) * meanT * dGam) - (M * M - 1.0) * stored;
    });
    return side * (1.0 - M) / (4.0 * G) + path;
}

} // namespace mca

// Steps 7-9 of the 2D step, per pair: the pair forces.
//
// The radial return scales the sides of linked pairs by their automaton's M (docs/formulation.md
// 3.1). Fracture (docs/formulation.md 3.2, laws/Fracture.hpp): a linked pair switches to unlinked
// when its central stress reaches sigma_t, the mean plastic strain of its automata reaches eps_f,
// or the Drucker-Prager equivalent stress reaches sigma_c, each threshold scaled by min(xi_i,
// xi_j). The switch zeroes s and tau at once; from then on the pair acts only in compression, as a
// contact. Forces (docs/formulation.md 2.4, 3.3, 4.1): sigma_ij = (sigma_i(j) + sigma_j(i))/2 and
// tau likewise, the same on both automata (exact action-reaction); unlinked pairs push only (sigma
// <= 0, laws/Contact.hpp) and their tau is capped at mu |sigma| (laws/Friction.hpp); a small
// dashpot on the slip rate damps rotational ringing. F on i = S (sigma n + tau t), on j the
// opposite; torques q_i S tau on i and q_j S tau on j.
#include "step/Views.hpp"
#include "step/Work.hpp"

#include "mca/laws/Contact.hpp"
#include "mca/laws/Fracture.hpp"
#include "mca/laws/Friction.hpp"
#include "mca/laws/RadialReturn.hpp"
#include "mca/laws/StrainFit.hpp"

namespace mca {

namespace {

struct ForceParams {
    double mu, zeta, dt, hourglass;
    bool plastic, fracture, manyBody;
    std::size_t lattice;
    const MaterialModel* mat;
    const double* impedance; // per material
    const double* shift;     // per automaton: the return's side shift (step/AutomatonStress.cpp)
};

// (sigma_i(j) + sigma_j(i))/2: sigma_m + s (s alone without the many-body term) plus the
// hourglass part, per side.
inline double central(const step::PairView& p, const step::AutomatonView& a, bool manyBody,
                      std::size_t k, std::int32_t i, std::int32_t j) {
    return 0.5 * (((manyBody ? a.sigmaM[i] + p.sI[k] : p.sI[k]) + p.hgI[k]) +
                  ((manyBody ? a.sigmaM[j] + p.sJ[k] : p.sJ[k]) + p.hgJ[k]));
}

// The radial return on a linked pair's sides (step/AutomatonStress.cpp): each side scales by its
// automaton's M and takes its shift n.B.n, n.B.t; the path share of the side's energy scales by
// M^2.
inline void applyReturn(const step::PairView& p, const step::AutomatonView& a,
                        const double* __restrict shift, std::size_t k, std::int32_t i,
                        std::int32_t j) {
    const double Mi = a.returnFactor[i], Mj = a.returnFactor[j];
    const double* bi = shift + 3 * static_cast<std::size_t>(i);
    const double* bj = shift + 3 * static_cast<std::size_t>(j);
    // An automaton that did not return (M = 1, no shift: most of them) leaves its sides as they
    // are; M s + 0 would give the same value (only a -0 would become +0).
    const bool keepI = Mi == 1.0 && bi[0] == 0.0 && bi[1] == 0.0 && bi[2] == 0.0;
    const bool keepJ = Mj == 1.0 && bj[0] == 0.0 && bj[1] == 0.0 && bj[2] == 0.0;
    if (keepI && keepJ) return;
    const double nx = p.nx[k], ny = p.ny[k];
    if (!keepI) {
        p.sI[k] = Mi * p.sI[k] + laws::shiftNormal(bi, nx, ny);
        p.tauI[k] = Mi * p.tauI[k] + laws::shiftTangential(bi, nx, ny);
        p.pathI[k] *= Mi * Mi;
    }
    if (!keepJ) {
        p.sJ[k] = Mj * p.sJ[k] + laws::shiftNormal(bj, nx, ny);
        p.tauJ[k] = Mj * p.tauJ[k] + laws::shiftTangential(bj, nx, ny);
        p.pathJ[k] *= Mj * Mj;
    }
}

// Whether linked pair k, of central stress sigma, reaches a fracture criterion.
inline bool reachesFracture(const step::AutomatonView& a, const MaterialModel& mi,
                            const MaterialModel& mj, std::int32_t i, std::int32_t j, double sigma) {
    const double weakest = std::min(a.xi[i], a.xi[j]);
    const double st = std::min(mi.tensileStrength, mj.tensileStrength);
    const double ef = std::min(mi.failureStrain, mj.failureStrain);
    const double sc = std::min(mi.compressiveStrength, mj.compressiveStrength);
    if (laws::tensileFracture(sigma, st, weakest)) return true;
    if (laws::failureStrainFracture(a.epsP[i], a.epsP[j], ef, weakest)) return true;
    if (!(sc > 0.0)) return false;
    const double eq =
        laws::druckerPragerStress(st, sc, a.vonMises[i], a.vonMises[j], a.sigmaM[i], a.sigmaM[j]);
    return laws::druckerPragerFracture(eq, sc, weakest);
}

// The energy a linked pair holds, released when it breaks: its sides' (with their path shares)
// and the hourglass terms' (which still act in this step's force, then vanish).
inline double storedEnergy(const step::PairView& p, const step::AutomatonView& a,
                           const MaterialModel& mi, const MaterialModel& mj, double hourglass,
                           std::size_t k, std::int32_t i, std::int32_t j) {
    const double hg = hourglass > 0.0 ? laws::hourglassPairEnergy(hourglass, p.area[k], p.q0i[k],
                                                                  p.q0j[k], p.hgI[k], p.hgJ[k],
                                                                  a.tangentK[i], a.tangentK[j])
                                      : 0.0;
    return p.area[k] * (p.q0i[k] * sideEnergyDensity(p.sI[k], p.tauI[k], mi.shearModulus) +
                        p.q0j[k] * sideEnergyDensity(p.sJ[k], p.tauJ[k], mj.shearModulus)) +
           p.pathI[k] + p.pathJ[k] + hg;
}

// A broken pair of the lattice keeps the central law, compression only, capped by the elastic
// uniaxial strain of its own overlap (laws::brokenPairCap; it creates a little energy: 0.26 % of
// E0 at 5000 m/s, docs/physics-notes.md). Its sides follow the force it carries, so that s does
// not grow without bound behind the cap (it would count as stored and plastic energy).
inline double brokenPairStress(const step::PairView& p, const step::AutomatonView& a,
                               const MaterialModel& mi, const MaterialModel& mj, std::size_t k,
                               std::int32_t i, std::int32_t j, double sigma) {
    const double stiff =
        0.5 * (a.tangentK[i] + a.tangentK[j] + 4.0 * (mi.shearModulus + mj.shearModulus) / 3.0);
    const double capped = laws::brokenPairCap(sigma, stiff, p.r[k] - p.r0[k], p.r0[k]);
    if (capped != sigma) {
        const double shift = capped - sigma;
        p.sI[k] += shift;
        p.sJ[k] += shift;
    }
    return capped;
}

// Coulomb friction of an unlinked pair (laws/Friction.hpp): its tangential stress, the spring
// and the slip dashpot together, is capped at mu |sigma|; where it slides the springs of both
// sides are scaled so that spring + dashpot sits on the cap. Returns the work of the tangential
// force over the slip (velocity Verlet's trapezoid: the applied tau of the last step and this
// one's). A contact stores nothing (energy()): what its tangential spring takes up before it
// slides is given back only while it stays closed, and is lost when it opens.
inline double applyFriction(const step::PairView& p, const ForceParams& c, std::size_t k,
                            double sigma, double damp, double& tau) {
    const double tauOld = p.tau[k];
    const double f = laws::coulombFactor(tau + damp, c.mu, sigma);
    if (f != 1.0) {
        // On the cap: tau_spring + damp = f (tau_spring + damp); the springs take the rest.
        const double total = f * (tau + damp);
        const double spring = total - damp;
        const double g = tau != 0.0 ? spring / tau : 0.0;
        p.tauI[k] *= g;
        p.tauJ[k] *= g;
        tau = total;
    } else {
        tau += damp;
    }
    return p.area[k] * 0.5 * (tauOld + tau) * p.slipRate[k] * c.dt;
}

// F on i = S (sigma n + tau t), on j the opposite; torques q_i S tau on i and q_j S tau on j.
inline void assemble(const step::PairView& p, std::size_t k, double sigma, double tau) {
    p.sigma[k] = sigma;
    p.tau[k] = tau;
    const double S = p.area[k];
    p.fx[k] = S * (sigma * p.nx[k] - tau * p.ny[k]);
    p.fy[k] = S * (sigma * p.ny[k] + tau * p.nx[k]);
    p.torqueI[k] = p.qi[k] * S * tau;
    p.torqueJ[k] = p.qj[k] * S * tau;
}

[[gnu::noinline]] void forcesOfBlock(step::PairView p, step::AutomatonView a, ForceParams c,
                                     std::uint8_t* __restrict brokeNow, step::ForceSums& s,
                                     std::size_t begin, std::size_t end) {
    double dashPower = 0.0;
    for (std::size_t k = begin; k < end; ++k) {
        if (!p.active[k]) {
            p.sigma[k] = p.tau[k] = 0.0;
            continue;
        }
        const std::int32_t i = p.i[k], j = p.j[k];
        const MaterialModel& mi = c.mat[a.material[i]];
        const MaterialModel& mj = c.mat[a.material[j]];
        bool sigmaKnown = false; // the fracture test's sigma is the force's where nothing broke
        double sigma = 0.0;
        if (p.state[k] == PairState::Linked) {
            if (c.plastic) applyReturn(p, a, c.shift, k, i, j);
            if (c.fracture && k < c.lattice) {
                sigma = central(p, a, c.manyBody, k, i, j);
                sigmaKnown = true;
                if (reachesFracture(a, mi, mj, i, j, sigma)) {
                    brokeNow[k] = 1;
                    ++s.broken;
                    s.fractureEnergy += storedEnergy(p, a, mi, mj, c.hourglass, k, i, j);
                    p.state[k] = PairState::Unlinked;
                    p.sI[k] = p.sJ[k] = p.tauI[k] = p.tauJ[k] = 0.0;
                    p.pathI[k] = p.pathJ[k] = 0.0;
                    sigmaKnown = false;
                    if (p.r[k] >= p.r0[k]) { // open: no compression to carry
                        p.active[k] = 0;
                        p.sigma[k] = p.tau[k] = 0.0;
                        continue;
                    }
                }
            }
        }
        double tau = 0.5 * (p.tauI[k] + p.tauJ[k]);
        if (k >= c.lattice) {
            // A contact found by the search (docs/formulation.md 3.3 [CHOICE], laws/Contact.hpp):
            // its materials' mean stress in uniaxial strain at its own overlap eps = h/r0, a
            // function of h alone that starts from 0 when the contact closes; its overlap is not in
            // eps_v.
            const double eps = (p.r[k] - p.r0[k]) / p.r0[k];
            sigma = 0.5 * (mi.contactStress(eps) + mj.contactStress(eps));
            p.sI[k] = p.sJ[k] = 0.0;
        } else if (!sigmaKnown) {
            sigma = central(p, a, c.manyBody, k, i, j);
        }
        const double damp = laws::slipDashpot(
            c.zeta, 0.5 * (c.impedance[a.material[i]] + c.impedance[a.material[j]]), p.slipRate[k]);
        if (p.state[k] != PairState::Linked) {
            // Friction, the dashpot within the Coulomb cap; its work is friction's.
            if (k < c.lattice) sigma = brokenPairStress(p, a, mi, mj, k, i, j, sigma);
            s.frictionWork += applyFriction(p, c, k, sigma, damp, tau);
        } else {
            dashPower += damp * p.slipRate[k] * p.area[k];
            tau += damp;
        }
        assemble(p, k, sigma, tau);
    }
    s.dashpotPower = dashPower;
}

} // namespace

void Simulation::stagePairForces2D() {
    const std::size_t lattice = latticePairs_;
    if (work_->brokeNow.size() < lattice) work_->brokeNow.assign(lattice, 0);
    work_->brokenList.clear();
    const ForceParams c{config.friction,
                        config.viscosity.shear,
                        dt_,
                        config.hourglass,
                        config.plasticity,
                        config.fracture,
                        config.manyBody,
                        lattice,
                        materials.data(),
                        work_->impedance.data(),
                        work_->shift.data()};
    const step::QuietSkip& quiet = work_->quiet;
    std::uint8_t* const brokeNow = work_->brokeNow.data();
    const std::size_t nb = step::forBlocks(
        work_->forces, pairs.size(), [&](step::ForceSums& s, std::size_t begin, std::size_t end) {
            if (quiet.skipsPairs(begin, end, lattice)) return;
            forcesOfBlock(step::PairView(pairs), step::AutomatonView(automata), c, brokeNow, s,
                          begin, end);
        });
    double dash = 0.0;
    for (std::size_t b = 0; b < nb; ++b) {
        const step::ForceSums& s = work_->forces[b];
        dash += s.dashpotPower;
        ledger_.friction += s.frictionWork;
        if (s.broken == 0) continue;
        ledger_.fracture += s.fractureEnergy;
        noteBrokenPairs(b);
    }
    viscousPower_ += dash;
}

const std::vector<std::int32_t>& Simulation::brokenInStep() const {
    return work_->brokenList;
}

// The automaton side of the pairs of block b that broke in this step, in pair order: the counts,
// the contact candidates (both automata and their lattice neighbours), and the volume offset of a
// pair that broke open (it fades out in stageAutomatonVolume).
void Simulation::noteBrokenPairs(std::size_t b) {
    auto& a = automata;
    const auto& p = pairs;
    const step::IncidenceLists& l = work_->incidence;
    std::vector<std::uint8_t>& candidate = work_->contacts.candidate;
    const std::size_t end = std::min(latticePairs_, (b + 1) * step::kBlock);
    for (std::size_t k = b * step::kBlock; k < end; ++k) {
        if (!work_->brokeNow[k]) continue;
        work_->brokeNow[k] = 0;
        work_->brokenList.push_back(static_cast<std::int32_t>(k));
        ++brokenPairs_;
        ++a.broken[p.i[k]];
        ++a.broken[p.j[k]];
        for (const std::int32_t id : {p.i[k], p.j[k]}) {
            candidate[static_cast<std::size_t>(id)] = 1;
            for (std::int32_t e = l.nbrStart[id]; e < l.nbrStart[id + 1]; ++e)
                candidate[static_cast<std::size_t>(l.nbrList[e])] = 1;
        }
        if (!p.active[k]) {
            a.volOffset[p.i[k]] += p.area[k] * (p.qi[k] - p.q0i[k]);
            a.volOffset[p.j[k]] += p.area[k] * (p.qj[k] - p.q0j[k]);
        }
    }
}

} // namespace mca

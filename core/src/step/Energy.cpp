// The energy balance (docs/formulation.md 5, docs/physics-notes.md "Energy bookkeeping"): the
// kinetic and stored energy of the state, the running dissipation of every category, the blow-up
// check.
#include "step/Work.hpp"

#include "mca/laws/StrainFit.hpp"

namespace mca {

double EnergyBalance::relativeError() const {
    const double scale = std::max({std::abs(initial), std::abs(boundaryWork), 1e-300});
    return (mechanical() + dissipated() - initial - boundaryWork) / scale;
}

double Simulation::drivenPower() const {
    double power = 0.0;
    for (const std::int32_t k : driven_)
        power -= automata.fx[k] * automata.vx[k] + automata.fy[k] * automata.vy[k];
    return power;
}

// One pass over the automata and one over the pairs, in blocks on the solver's threads, each
// block's sums added in block order (so the bits do not depend on the thread count). Called for
// every history row and by the blow-up check every dtUpdateInterval steps: done serially it cost
// about as much as a third of a step. With `bodies` the same passes split the sums per body as
// well (the penetration's history columns), into per-block slots of Work::energyBodies.
EnergyBalance Simulation::energy(BodyEnergies* bodies) const {
    double verlet = 0.0, scale = 0.0;
    return energyParts(verlet, scale, bodies);
}

EnergyBalance Simulation::energyParts(double& verlet, double& scale, BodyEnergies* bodies) const {
    EnergyBalance e = ledger_;
    const auto& a = automata;
    const auto& p = pairs;
    const double d = config.referenceSize;
    const bool volumetric = !config.oneDimensional && config.manyBody;
    std::vector<step::EnergySums>& blocks = work_->energy;
    // Per block and body: kinetic, Verlet's term, stored energy (3 x nBodies doubles a block),
    // bodies counted from the automata (initialise()), not from bodyNames.
    const std::size_t nBodies = bodies ? work_->bodyCount : 0;
    const std::size_t slot = 3 * nBodies;
    if (bodies) {
        const std::size_t nb = (std::max(a.size(), p.size()) + step::kBlock - 1) / step::kBlock;
        if (work_->energyBodies.size() < nb * slot) work_->energyBodies.resize(nb * slot);
    }
    double* const perBody = work_->energyBodies.data();
    double kinetic = 0.0, elastic = 0.0, sidePath = 0.0;
    verlet = scale = 0.0;
    auto automataPass = [&](auto withBodies) {
        return step::forBlocks(
            blocks, a.size(), [&](step::EnergySums& s, std::size_t begin, std::size_t end) {
                double* const mine = withBodies ? perBody + begin / step::kBlock * slot : nullptr;
                if (withBodies) std::fill(mine, mine + slot, 0.0);
                for (std::size_t k = begin; k < end; ++k) {
                    const double kin = 0.5 * a.mass[k] * (a.vx[k] * a.vx[k] + a.vy[k] * a.vy[k]);
                    const double rot = 0.5 * a.mass[k] * d * d / 8.0 * a.omega[k] * a.omega[k];
                    const double ver = a.fx[k] * a.fx[k] * a.invMassX[k] +
                                       a.fy[k] * a.fy[k] * a.invMassY[k] +
                                       a.torque[k] * a.torque[k] * a.invInertia[k];
                    s.kinetic += kin;
                    s.kinetic += rot; // J = m d^2/8
                    s.verlet += ver;
                    const MaterialModel& m = materials[a.material[k]];
                    s.scale += a.mass[k] * m.c0 * m.c0;
                    // The volumetric part per automaton (2D).
                    const double vol =
                        volumetric ? a.volume0[k] * m.response.energy(a.epsV[k]) : 0.0;
                    if (volumetric) s.elastic += vol;
                    if constexpr (decltype(withBodies)::value) {
                        const std::size_t b = a.body[k];
                        mine[b] += kin + rot;
                        mine[nBodies + b] += ver;
                        mine[2 * nBodies + b] += vol;
                    }
                }
            });
    };
    const std::size_t na =
        bodies ? automataPass(std::true_type{}) : automataPass(std::false_type{});
    for (std::size_t b = 0; b < na; ++b) {
        kinetic += blocks[b].kinetic;
        verlet += blocks[b].verlet;
        scale += blocks[b].scale;
        elastic += blocks[b].elastic;
    }
    // Velocity Verlet's kinetic energy at a whole step, with v_(n-1/2) = v_n - dt/2 F_n/m and
    // v_(n+1/2) = v_n + dt/2 F_n/m: (m/2) v_(n-1/2).v_(n+1/2) = (m/2) v_n^2 - dt^2 F_n^2/(8m). For
    // a linear elastic system this form, plus the stored energy at x_n, is exactly conserved by the
    // scheme; (m/2) v_n^2 alone oscillates by dt^2 F^2/8m (up to 3e-4 of the energy in the long run
    // of issue 6, bounded, no drift). Prescribed automata (inverse mass 0) have no such term.
    const double verletFactor = 0.125 * dt_ * dt_;
    verlet *= verletFactor;
    e.kinetic = kinetic - verlet;
    if (bodies) {
        bodies->kinetic.assign(nBodies, 0.0);
        bodies->elastic.assign(nBodies, 0.0);
        for (std::size_t blk = 0; blk < na; ++blk)
            for (std::size_t b = 0; b < nBodies; ++b) {
                const double* const mine = perBody + blk * slot;
                bodies->kinetic[b] += mine[b] - verletFactor * mine[nBodies + b];
                bodies->elastic[b] += mine[2 * nBodies + b];
            }
    }
    auto pairsPass = [&](auto withBodies) {
        return step::forBlocks(
            blocks, p.size(), [&](step::EnergySums& s, std::size_t begin, std::size_t end) {
                double* const mine = withBodies ? perBody + begin / step::kBlock * slot : nullptr;
                if (withBodies) std::fill(mine, mine + nBodies, 0.0);
                // Each side's share to its automaton's body.
                auto book = [&]([[maybe_unused]] std::int32_t id, [[maybe_unused]] double w) {
                    if constexpr (decltype(withBodies)::value)
                        mine[a.body[static_cast<std::size_t>(id)]] += w;
                };
                for (std::size_t k = begin; k < end; ++k) {
                    if (config.oneDimensional) {
                        const auto& mi = materials[a.material[p.i[k]]];
                        const auto& mj = materials[a.material[p.j[k]]];
                        const double w =
                            0.5 * (mi.response.energy(p.eps[k]) + mj.response.energy(p.eps[k]));
                        s.elastic += w * p.area[k] * p.r0[k];
                        book(p.i[k], w * p.area[k] * p.r0[k]);
                        continue;
                    }
                    if (!p.active[k]) continue;
                    if (k >= latticePairs_) { // a contact: what its overlap holds
                        const double wi = contactHalfEnergy(k, p.i[k]);
                        const double wj = contactHalfEnergy(k, p.j[k]);
                        s.elastic += wi + wj;
                        book(p.i[k], wi);
                        book(p.j[k], wj);
                        continue;
                    }
                    // Deviatoric and shear parts per side of a linked pair, (s^2 + tau^2)/4G over
                    // the side's volume S q0 (the sides of an interior automaton add up to its
                    // energy), and its hourglass part. An unlinked pair's s and tau are capped by
                    // its contact law and do not measure stored energy.
                    if (p.state[k] != PairState::Linked) continue;
                    const double Gi = materials[a.material[p.i[k]]].shearModulus;
                    const double Gj = materials[a.material[p.j[k]]].shearModulus;
                    const double ei = p.q0i[k] * sideEnergyDensity(p.sI[k], p.tauI[k], Gi);
                    const double ej = p.q0j[k] * sideEnergyDensity(p.sJ[k], p.tauJ[k], Gj);
                    double hgI = 0.0, hgJ = 0.0;
                    hourglassSideEnergies(k, hgI, hgJ);
                    const double hg = 0.0 + hgI + hgJ; // as laws::hourglassPairEnergy adds them
                    s.elastic += p.area[k] * (ei + ej);
                    s.elastic += hg;
                    // What (s^2 + tau^2)/4G over S q0 leaves out of the work done on the side: that
                    // of s on the -eps_v/3 part of its strain (the out-of-plane deviator of plane
                    // strain) and that of tau over the arm's change from q0 (physics-notes.md).
                    s.sidePath += p.pathI[k] + p.pathJ[k];
                    book(p.i[k], p.area[k] * ei + hgI + p.pathI[k]);
                    book(p.j[k], p.area[k] * ej + hgJ + p.pathJ[k]);
                }
            });
    };
    const std::size_t np = bodies ? pairsPass(std::true_type{}) : pairsPass(std::false_type{});
    for (std::size_t b = 0; b < np; ++b) {
        elastic += blocks[b].elastic;
        sidePath += blocks[b].sidePath;
    }
    if (bodies)
        for (std::size_t blk = 0; blk < np; ++blk)
            for (std::size_t b = 0; b < nBodies; ++b) bodies->elastic[b] += perBody[blk * slot + b];
    e.elastic = elastic;
    e.sidePath = sidePath;
    return e;
}

// Each side's hourglass term hg = h K' r (r the residual of the fit) stores (S q0/2) h K' r^2 =
// (S q0/2) hg^2/(h K'): for a fixed K' and pair direction the side force is its gradient, so it is
// elastic energy like the pair springs' (without it the long run of issue 6 lost up to 6e-4 of its
// energy whenever the pulse deformed the lattice non-affinely).
void Simulation::hourglassSideEnergies(std::size_t k, double& i, double& j) const {
    const auto& p = pairs;
    const auto& a = automata;
    const double h = config.hourglass;
    i = j = 0.0;
    if (!(h > 0.0) || config.oneDimensional || !p.active[k] || p.state[k] != PairState::Linked)
        return;
    i = laws::hourglassEnergy(p.area[k], p.q0i[k], p.hgI[k],
                              h * a.tangentK[static_cast<std::size_t>(p.i[k])]);
    j = laws::hourglassEnergy(p.area[k], p.q0j[k], p.hgJ[k],
                              h * a.tangentK[static_cast<std::size_t>(p.j[k])]);
}

// What contact k holds is S r0 times the mean of its two materials' contact energy densities at
// eps = h/r0 (MaterialModel::contactEnergy; stagePairForces2D): the half of automaton id's side.
double Simulation::contactHalfEnergy(std::size_t k, std::int32_t id) const {
    const auto& p = pairs;
    const double eps = (p.r[k] - p.r0[k]) / p.r0[k];
    return 0.5 * p.area[k] * p.r0[k] * materials[automata.material[id]].contactEnergy(eps);
}

void Simulation::checkEnergy() {
    double verlet = 0.0, scale = 0.0;
    EnergyBalance e = energyParts(verlet, scale);
    // The blow-up check uses (m/2) v_n^2: the leapfrog form is no energy once dt is past the
    // stability limit (it can turn negative there), which is what this check is for.
    e.kinetic += verlet;
    const double input = e.initial + std::max(e.boundaryWork, 0.0);
    const double slack = 1e-9 * scale;
    if (!(e.mechanical() <= config.energyBlowUpFactor * input + slack)) {
        std::int64_t worst = 0;
        double worstKe = -1.0;
        for (std::size_t k = 0; k < automata.size(); ++k) {
            const double ke = automata.mass[k] *
                              (automata.vx[k] * automata.vx[k] + automata.vy[k] * automata.vy[k]);
            if (!(ke <= worstKe)) {
                worstKe = ke;
                worst = static_cast<std::int64_t>(k);
            }
        }
        stop(Instability::Kind::EnergyBlowUp, worst, "total mechanical energy (J)", e.mechanical(),
             time_);
    }
}

} // namespace mca

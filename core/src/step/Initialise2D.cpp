// The 2D state at t = 0 (Simulation::initialise): the geometry of every pair, eps_v and sigma_m,
// the forces, the incidence lists, the quiet skip's block graph and the scratch of the step, sized
// once so that a step does not allocate.
#include "step/Work.hpp"

#include <omp.h>

namespace mca {

void Simulation::initialise2D() {
    auto& a = automata;
    auto& p = pairs;
    const std::size_t n = a.size();
    buildIncidence();
    work_->quiet.setUp(pairs, n, latticePairs_, config.skipQuiet);
    work_->impedance.resize(materials.size()); // rho0 c_s per material, for the slip dashpot
    for (std::size_t m = 0; m < materials.size(); ++m)
        work_->impedance[m] = materials[m].density * materials[m].shearSpeed();
    work_->shear.resize(n);
    for (std::size_t k = 0; k < n; ++k) work_->shear[k] = materials[a.material[k]].shearModulus;
    // Counted afresh, so that initialise() may be called again after the state was changed
    // through the API (a velocity field, a time-step factor).
    std::fill(a.linked0.begin(), a.linked0.end(), std::uint8_t{0});
    for (std::size_t k = 0; k < latticePairs_; ++k) {
        if (p.state[k] == PairState::Linked) {
            ++a.linked0[p.i[k]];
            ++a.linked0[p.j[k]];
        }
    }
    reserveScratch();
    for (std::size_t k = 0; k < p.size(); ++k) {
        const double dx = step::wrap(a.x[p.j[k]] - a.x[p.i[k]], config.periodicWidth);
        const double dy = a.y[p.j[k]] - a.y[p.i[k]];
        p.r[k] = std::sqrt(dx * dx + dy * dy);
        const double inv = 1.0 / p.r[k]; // as the kinematics computes the axis (the same bits)
        p.nx[k] = dx * inv;
        p.ny[k] = dy * inv;
        const double f = p.r[k] / p.r0[k];
        p.qi[k] = p.q0i[k] * f;
        p.qj[k] = p.q0j[k] * f;
        p.active[k] = p.state[k] == PairState::Linked || f < 1.0;
    }
    work_->n0x.assign(latticePairs_, 0.0);
    work_->n0y.assign(latticePairs_, 0.0);
    for (std::size_t k = 0; k < latticePairs_; ++k) {
        const double dx = step::wrap(a.x0[p.j[k]] - a.x0[p.i[k]], config.periodicWidth);
        const double dy = a.y0[p.j[k]] - a.y0[p.i[k]];
        const double len = std::sqrt(dx * dx + dy * dy);
        work_->n0x[k] = len > 0.0 ? dx / len : 0.0;
        work_->n0y[k] = len > 0.0 ? dy / len : 0.0;
    }
    work_->shift.assign(3 * n, 0.0);
    sumPairVolumes();
    for (std::size_t k = 0; k < n; ++k) {
        a.epsV[k] = a.volSum[k] / a.volume0[k];
        a.dEpsV[k] = 0.0;
        a.sigmaM[k] = materials[a.material[k]].response.stress(a.epsV[k]);
        a.tangentK[k] = materials[a.material[k]].response.tangent(a.epsV[k]);
    }
    // The forces at t = 0: no return (M = 1), no fracture yet.
    const bool plastic = config.plasticity, fracture = config.fracture;
    config.plasticity = config.fracture = false;
    stagePairForces2D();
    config.plasticity = plastic;
    config.fracture = fracture;
    const step::Incidence inc = work_->lists();
    for (std::size_t k = 0; k < n; ++k) {
        double fx = 0.0, fy = 0.0, torque = 0.0;
        step::gatherPairForces(p, inc, k, fx, fy, torque);
        a.fx[k] = fx;
        a.fy[k] = fy;
        a.torque[k] = torque;
    }
    viscousPower_ = 0.0;
}

// The scratch of the step and the contact search, sized once (a contact list longer than this
// grows it), and the contact candidates: a free side (a body's surface) or a lattice neighbour
// with one; pairs that break add their automata and neighbours (stagePairForces2D).
void Simulation::reserveScratch() {
    auto& p = pairs;
    const std::size_t n = automata.size();
    step::ContactSearchState& cs = work_->contacts;
    const std::size_t contactReserve = std::max<std::size_t>(1024, 2 * n);
    for (auto* v : p.doubleArrays()) v->reserve(latticePairs_ + contactReserve);
    p.i.reserve(latticePairs_ + contactReserve);
    p.j.reserve(latticePairs_ + contactReserve);
    p.state.reserve(latticePairs_ + contactReserve);
    p.active.reserve(latticePairs_ + contactReserve);
    for (auto& v : cs.oldContact) v.reserve(contactReserve);
    cs.oldActive.reserve(contactReserve);
    cs.freshI.reserve(contactReserve);
    cs.freshJ.reserve(contactReserve);
    cs.carried.reserve(contactReserve);
    work_->incidence.conList.reserve(2 * contactReserve);
    work_->incidence.conWeight.reserve(2 * contactReserve);
    cs.candidates.reserve(n);
    cs.found.reserve(contactReserve);
    cs.foundPart.resize(static_cast<std::size_t>(std::max(1, omp_get_max_threads())));
    for (auto& part : cs.foundPart) part.reserve(contactReserve);
    const step::IncidenceLists& l = work_->incidence;
    cs.candidate.assign(n, 0);
    for (std::size_t k = 0; k < n; ++k) {
        if (automata.linked0[k] >= step::kFullyLinked) continue;
        cs.candidate[k] = 1;
        for (std::int32_t e = l.nbrStart[k]; e < l.nbrStart[k + 1]; ++e)
            cs.candidate[l.nbrList[e]] = 1;
    }
    cs.xAtBuild.assign(n, 0.0);
    cs.yAtBuild.assign(n, 0.0);
    cs.cellOfAutomaton.assign(n, 0);
    cs.candidateNow.assign(n, 0);
    work_->brokeNow.assign(latticePairs_, 0);
    work_->brokenList.clear();
    work_->brokenList.reserve(latticePairs_);
    work_->reserveBlocks(latticePairs_ + contactReserve);
}

// volSum = sum_j S (q_ij - q0_ij) over the pairs that carry force, per automaton (seed eq 3).
void Simulation::sumPairVolumes() {
    auto& a = automata;
    const auto& p = pairs;
    std::fill(a.volSum.begin(), a.volSum.end(), 0.0);
    for (std::size_t k = 0; k < latticePairs_; ++k) {
        if (!p.active[k]) continue;
        a.volSum[p.i[k]] += p.area[k] * (p.qi[k] - p.q0i[k]);
        a.volSum[p.j[k]] += p.area[k] * (p.qj[k] - p.q0j[k]);
    }
}

void Simulation::takeLatticeReference() {
    auto& a = automata;
    auto& p = pairs;
    // Centres inside the period first, as the drift keeps them (a periodic builder may put a centre
    // on x = period, which the first drift moves to 0, changing its pairs' lengths by round-off).
    const double w = config.periodicWidth;
    for (std::size_t k = 0; k < a.size() && w > 0.0; ++k)
        a.x[k] = a.x0[k] = step::intoPeriod(a.x[k], w);
    for (std::size_t k = 0; k < latticePairs_; ++k) {
        const double dx = step::wrap(a.x[p.j[k]] - a.x[p.i[k]], config.periodicWidth);
        const double dy = a.y[p.j[k]] - a.y[p.i[k]];
        p.r0[k] = std::sqrt(dx * dx + dy * dy);
        p.q0i[k] = p.q0j[k] = 0.5 * p.r0[k];
    }
}

} // namespace mca

// The stages of the 1D chain (docs/formulation.md 5, 6.1): each pair is one cell of reference
// length r0 split equally between its two automata, and eps is the cell's volumetric strain. No
// shear, rotation, plasticity, fracture or contact stage.
#include "step/Work.hpp"

#include "mca/laws/Viscosity.hpp"

namespace mca {

// Steps 1-2: V += a dt/2, R += V dt. Prescribed automata have invMass = 0, so their velocity (the
// piston's u, or 0 when fixed) is kept and they move with it.
void Simulation::stageHalfKickDrift() {
    auto& a = automata;
    const double h = 0.5 * dt_;
    const std::size_t n = a.size();
    for (std::size_t k = 0; k < n; ++k) {
        a.vx[k] += h * a.fx[k] * a.invMassX[k];
        a.vy[k] += h * a.fy[k] * a.invMassY[k];
        a.x[k] += dt_ * a.vx[k];
        a.y[k] += dt_ * a.vy[k];
    }
}

// Step 4: the cell between i and j has strain eps = (r - r0)/r0 (total form, from positions: no
// drift); r is signed along x so that an inverted cell (volume <= 0) is seen.
void Simulation::stagePairKinematics1D() {
    auto& p = pairs;
    const auto& a = automata;
    const double invDt = 1.0 / dt_;
    const std::size_t n = p.size();
    std::size_t collapsed = n;
    for (std::size_t k = 0; k < n; ++k) {
        const double r = a.x[p.j[k]] - a.x[p.i[k]];
        const double invR0 = 1.0 / p.r0[k];
        p.epsRate[k] = (r - p.r[k]) * invR0 * invDt;
        p.r[k] = r;
        p.eps[k] = (r - p.r0[k]) * invR0;
        if (p.eps[k] <= -1.0 && collapsed == n) collapsed = k;
    }
    if (collapsed != n)
        stop(Instability::Kind::VolumeCollapse, p.i[collapsed], "volumetric strain",
             p.eps[collapsed], time_ + dt_);
}

// docs/formulation.md 2.3 and 4.1: sigma = f(eps) + q(eps_rate) on each side, averaged (2.4).
void Simulation::stagePairResponse1D() {
    auto& p = pairs;
    auto& a = automata;
    const double cq2d2 = config.viscosity.quadratic * config.viscosity.quadratic *
                         config.referenceSize * config.referenceSize;
    const double cld = config.viscosity.linear * config.referenceSize;
    const std::size_t n = p.size();
    double maxRate = 0.0, viscPower = 0.0, maxTangent = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        const double e = p.eps[k];
        const double rate = p.epsRate[k];
        const MaterialModel& mi = materials[a.material[p.i[k]]];
        const MaterialModel& mj = materials[a.material[p.j[k]]];
        const double qi = laws::bulkViscosity(mi.density, mi.c0, rate, cq2d2, cld);
        const double qj = laws::bulkViscosity(mj.density, mj.c0, rate, cq2d2, cld);
        if (rate < 0.0) maxRate = std::max(maxRate, -rate);
        maxTangent = std::max(maxTangent, mi.response.tangent(e) / mi.density);
        p.sigmaVisc[k] = 0.5 * (qi + qj);
        viscPower += p.sigmaVisc[k] * rate * p.area[k] * p.r0[k]; // >= 0: absorbed by the cell
        p.sigma[k] = 0.5 * (mi.response.stress(e) + mj.response.stress(e)) + p.sigmaVisc[k];
        if (mi.response.capped(e) || mj.response.capped(e)) {
            noteCapped(p.i[k], e, mi.response.kMax);
            noteCapped(p.j[k], e, mj.response.kMax);
        }
    }
    maxCompressionRate_ = maxRate;
    viscousPower_ = viscPower;
    // As in 2D: a piston driving the first cells up the shock adiabat must not wait for the next
    // scheduled dt update (at 1000 m/s the first cell reached K'/K ~ 3 within those steps).
    if (maxTangent > step::kStiffeningTrigger * stiffest1D_) updateTimeStep();
}

// docs/formulation.md 2.1 and 2.4: F_ij = S sigma n_ij with n_ij = +x; exact action-reaction.
void Simulation::stagePairForces1D() {
    auto& p = pairs;
    auto& a = automata;
    std::fill(a.fx.begin(), a.fx.end(), 0.0);
    const std::size_t n = p.size();
    for (std::size_t k = 0; k < n; ++k) {
        const double f = p.area[k] * p.sigma[k];
        a.fx[p.i[k]] += f;
        a.fx[p.j[k]] -= f;
    }
}

// Step 10: V += a dt/2 (prescribed automata keep theirs), then the bookkeeping of the step.
void Simulation::stageHalfKickBoundaries() {
    auto& a = automata;
    const double h = 0.5 * dt_;
    const std::size_t n = a.size();
    bool finite = true;
    for (std::size_t k = 0; k < n; ++k) {
        a.vx[k] += h * a.fx[k] * a.invMassX[k];
        a.vy[k] += h * a.fy[k] * a.invMassY[k];
        finite &= std::abs(a.vx[k]) <= kMaxSpeed && std::abs(a.vy[k]) <= kMaxSpeed;
    }
    endStep(finite);
}

} // namespace mca

// The time step (docs/formulation.md 5) and the end of each step: the stable dt from the current
// largest tangent modulus, the bookkeeping every step ends with, and stopping on numerical trouble.
#include "step/Work.hpp"

#include <cstdio>

namespace mca {

namespace {
// 2D: the longitudinal limit's Courant number (the rotational limit d0/(2 sqrt2 c_s) has none).
constexpr double kCourant2D = 0.9;
// dt grows by at most this factor per update (it shrinks at once): a stiffening front met right
// after an update cannot find a dt that has grown far past what it allows.
constexpr double kMaxGrowth = 1.05;

// The viscosity's lowering of the stable step, sqrt(1 + z^2) - z, with z the viscous damping
// ratio of the fastest mode: (C_L c0 + C_Q^2 d0 |rate|) / c.
double viscousFactor(const ViscosityDesc& v, double maxC0, double d0, double maxRate, double c) {
    const double zeta = (v.linear * maxC0 + v.quadratic * v.quadratic * d0 * maxRate) / c;
    return std::sqrt(1.0 + zeta * zeta) - zeta;
}
} // namespace

// 1D chain: dt_stable = d0/c' (Courant 1) with c' = sqrt(K'_max/rho0) from the current strains,
// lowered by the viscosity factor. dt = C dt_stable; it shrinks at once and grows by at most
// kMaxGrowth per update.
void Simulation::updateTimeStep() {
    if (!config.oneDimensional) {
        updateTimeStep2D();
        return;
    }
    double maxC2 = 0.0, maxC0 = 0.0;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        for (const std::int32_t id : {pairs.i[k], pairs.j[k]}) {
            const MaterialModel& m = materials[automata.material[id]];
            maxC2 = std::max(maxC2, m.response.tangent(pairs.eps[k]) / m.density);
        }
    }
    for (const auto& m : materials) maxC0 = std::max(maxC0, m.c0);
    stiffest1D_ = maxC2;
    const double c = std::sqrt(maxC2);
    const double d0 = config.referenceSize;
    dtStable_ = d0 / c * viscousFactor(config.viscosity, maxC0, d0, maxCompressionRate_, c);
    const double target = config.timeStepFactor * dtStable_;
    dt_ = (dt_ > 0.0) ? std::min(target, kMaxGrowth * dt_) : target;
}

// 2D: dt_stable = min(d0/(2 sqrt2 c_s), kCourant2D d0/c_L') with c_L' from the largest K' over
// the automata, lowered by the viscosity factor.
void Simulation::updateTimeStep2D() {
    const auto& a = automata;
    double maxTangent = 0.0; // max (K' + 4G/3)/rho
    stiffestAtUpdate_ = 0.0; // max K'/rho over compressed automata
    for (std::size_t k = 0; k < a.size(); ++k) {
        const MaterialModel& m = materials[a.material[k]];
        maxTangent = std::max(maxTangent, (a.tangentK[k] + 4.0 * m.shearModulus / 3.0) / m.density);
        if (a.epsV[k] < 0.0)
            stiffestAtUpdate_ = std::max(stiffestAtUpdate_, a.tangentK[k] / m.density);
    }
    double rotLimit = 1e300, maxC0 = 0.0;
    for (const auto& m : materials) {
        rotLimit =
            std::min(rotLimit, config.referenceSize / (2.0 * std::sqrt(2.0) * m.shearSpeed()));
        maxC0 = std::max(maxC0, m.c0);
    }
    const double cl = std::sqrt(maxTangent);
    const double d0 = config.referenceSize;
    dtStable_ = std::min(rotLimit, kCourant2D * d0 / cl) *
                viscousFactor(config.viscosity, maxC0, d0, maxCompressionRate_, cl);
    const double target = config.timeStepFactor * dtStable_;
    dt_ = (dt_ > 0.0) ? std::min(target, kMaxGrowth * dt_) : target;
}

// What every step ends with, 1D and 2D: the viscous work and the boundary work of the step
// (trapezoid over the driven automata's power), and the non-finite and blow-up check of the kick.
void Simulation::endStep(bool finite) {
    ledger_.viscous += viscousPower_ * dt_;
    const double power = drivenPower();
    ledger_.boundaryWork += 0.5 * (power + lastDrivenPower_) * dt_;
    lastDrivenPower_ = power;
    if (finite) return;
    // The first automaton with a non-finite velocity, or else the fastest.
    const auto& a = automata;
    std::int64_t fastest = -1;
    double top = -1.0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        if (!std::isfinite(a.vx[k]) || !std::isfinite(a.vy[k]) || !std::isfinite(a.omega[k])) {
            stop(Instability::Kind::NonFinite, static_cast<std::int64_t>(k), "velocity",
                 std::isfinite(a.vx[k]) ? a.vy[k] : a.vx[k], time_ + dt_);
            return;
        }
        const double v = std::max(
            {std::abs(a.vx[k]), std::abs(a.vy[k]), std::abs(a.omega[k]) * config.referenceSize});
        if (v > top) {
            top = v;
            fastest = static_cast<std::int64_t>(k);
        }
    }
    stop(Instability::Kind::EnergyBlowUp, fastest, "speed (m/s), over 1e6", top, time_ + dt_);
}

void Simulation::stop(Instability::Kind kind, std::int64_t automaton, std::string quantity,
                      double value, double at) {
    if (instability_) return;
    // Found inside a step (at = time + dt): that step's number is steps_ + 1; found after it (the
    // energy check, at = time): steps_.
    const std::int64_t step = at > time_ ? steps_ + 1 : steps_;
    instability_ = Instability{kind, automaton, step, at, std::move(quantity), value};
}

void Simulation::noteCapped(std::size_t id, double eps, double kMax) {
    if (automata.cappedOnce[id]) return;
    automata.cappedOnce[id] = 1;
    ++cappedCount_;
    if (!cappedWarning_.empty()) return;
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "warning: automaton %zu entered the capped branch of the shock adiabat at t = "
                  "%.6g s (volumetric strain %.4g, K' capped at %.3g Pa)",
                  id, time_ + dt_, eps, kMax);
    cappedWarning_ = buf;
}

} // namespace mca

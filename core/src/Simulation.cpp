// Simulation: the stages of one velocity-Verlet step (PHYSICS.md 5) and the time-step control.
#include "mca/Simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

namespace mca {

std::string Instability::message() const {
    const char* what = "numerical trouble";
    switch (kind) {
    case Kind::NonFinite: what = "non-finite value"; break;
    case Kind::VolumeCollapse: what = "automaton volume at or below zero"; break;
    case Kind::EnergyBlowUp: what = "energy blow-up"; break;
    case Kind::Runaway: what = "automaton far outside the scene"; break;
    }
    char buf[320];
    std::snprintf(buf, sizeof buf, "unstable: %s at automaton %lld, t = %.6g s (step %lld): %s = %.6g",
                  what, static_cast<long long>(automaton), time, static_cast<long long>(step),
                  quantity.c_str(), value);
    return buf;
}

double EnergyBalance::relativeError() const {
    const double scale = std::max({std::abs(initial), std::abs(boundaryWork), 1e-300});
    return (mechanical() + dissipated() - initial - boundaryWork) / scale;
}

// ---------------------------------------------------------------------------------------------
// Stages. Each is one pass over contiguous arrays; none allocates.

// PHYSICS.md 5 steps 1-2: V += a dt/2, R += V dt. Prescribed automata have invMass = 0, so their
// velocity (the piston's u, or 0 when fixed) is kept and they move with it.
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

// PHYSICS.md 5 step 4, 1D mode: the cell between i and j has strain eps = (r - r0)/r0 (total form,
// from positions: no drift), split equally between the two automata; r is signed along x so that an
// inverted cell (volume <= 0) is seen.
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

// PHYSICS.md 2.3 and 4.1, 1D mode: sigma = f(eps) + q(eps_rate) on each side, averaged (2.4).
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
        double qi = 0.0, qj = 0.0;
        if (rate < 0.0) {
            // q = -rho0 (C_Q^2 d^2 rate^2 + C_L c_B d |rate|): adds compression, dissipates.
            qi = -mi.density * rate * (cq2d2 * rate - cld * mi.c0);
            qj = -mj.density * rate * (cq2d2 * rate - cld * mj.c0);
            maxRate = std::max(maxRate, -rate);
        }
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
    if (maxTangent > 1.1 * stiffest1D_) updateTimeStep();
}

// PHYSICS.md 2.1 and 2.4, 1D mode: F_ij = S sigma n_ij with n_ij = +x; exact action-reaction.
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

// PHYSICS.md 5 step 10: V += a dt/2 (prescribed automata keep theirs), then the bookkeeping of the
// step: boundary work, time, the non-finite check, dt and energy checks.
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
    viscousWork_ += viscousPower_ * dt_;
    const double power = drivenPower();
    boundaryWork_ += 0.5 * (power + lastDrivenPower_) * dt_;
    lastDrivenPower_ = power;
    if (!finite) {
        for (std::size_t k = 0; k < n; ++k) {
            if (!std::isfinite(a.vx[k]) || !std::isfinite(a.vy[k])) {
                stop(Instability::Kind::NonFinite, static_cast<std::int64_t>(k), "velocity",
                     std::isfinite(a.vx[k]) ? a.vy[k] : a.vx[k], time_ + dt_);
                break;
            }
        }
        for (std::size_t k = 0; k < n && !stopped(); ++k)
            if (!(std::abs(a.vx[k]) <= kMaxSpeed && std::abs(a.vy[k]) <= kMaxSpeed))
                stop(Instability::Kind::EnergyBlowUp, static_cast<std::int64_t>(k), "speed (m/s), over 1e6",
                     std::max(std::abs(a.vx[k]), std::abs(a.vy[k])), time_ + dt_);
    }
}

// ---------------------------------------------------------------------------------------------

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

double Simulation::drivenPower() const {
    double power = 0.0;
    for (const std::int32_t k : driven_)
        power -= automata.fx[k] * automata.vx[k] + automata.fy[k] * automata.vy[k];
    return power;
}

void Simulation::initialise() {
    driven_.clear();
    for (std::size_t k = 0; k < automata.size(); ++k)
        if (automata.boundary[k] == Boundary::Driven) driven_.push_back(static_cast<std::int32_t>(k));
    if (config.oneDimensional) {
        // Forces at t = 0 from the initial positions; the rates are zero.
        for (std::size_t k = 0; k < pairs.size(); ++k) {
            pairs.r[k] = automata.x[pairs.j[k]] - automata.x[pairs.i[k]];
            pairs.eps[k] = (pairs.r[k] - pairs.r0[k]) / pairs.r0[k];
            pairs.epsRate[k] = 0.0;
            pairs.sigmaVisc[k] = 0.0;
            const auto& mi = materials[automata.material[pairs.i[k]]];
            const auto& mj = materials[automata.material[pairs.j[k]]];
            pairs.sigma[k] =
                0.5 * (mi.response.stress(pairs.eps[k]) + mj.response.stress(pairs.eps[k]));
        }
        stagePairForces1D();
    } else {
        initialise2D();
    }
    lastDrivenPower_ = drivenPower();
    dt_ = 0.0;
    updateTimeStep();
    initialEnergy_ = 0.0;
    initialEnergy_ = energy().mechanical();
}

void Simulation::step() {
    if (stopped()) return;
    using Clock = std::chrono::steady_clock;
    for (Stage& s : stages) {
        const auto t0 = Clock::now();
        (this->*s.run)();
        s.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
        if (stopped()) return;
    }
    time_ += dt_;
    ++steps_;
    if (steps_ % config.dtUpdateInterval == 0) {
        updateTimeStep();
        checkEnergy();
    }
}

// PHYSICS.md 5, 1D chain: dt_stable = d0/c' (Courant 1) with c' = sqrt(K'_max/rho0) from the
// current strains, lowered by the viscosity factor sqrt(1+z^2) - z. dt = C dt_stable; it shrinks
// at once and grows by at most 5 % per update.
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
    const double zeta = (config.viscosity.linear * maxC0 +
                         config.viscosity.quadratic * config.viscosity.quadratic * d0 *
                             maxCompressionRate_) / c;
    dtStable_ = d0 / c * (std::sqrt(1.0 + zeta * zeta) - zeta);
    const double target = config.timeStepFactor * dtStable_;
    dt_ = (dt_ > 0.0) ? std::min(target, 1.05 * dt_) : target;
}

EnergyBalance Simulation::energy() const {
    EnergyBalance e;
    const auto& a = automata;
    const double d = config.referenceSize;
    for (std::size_t k = 0; k < a.size(); ++k) {
        e.kinetic += 0.5 * a.mass[k] * (a.vx[k] * a.vx[k] + a.vy[k] * a.vy[k]);
        e.kinetic += 0.5 * a.mass[k] * d * d / 8.0 * a.omega[k] * a.omega[k]; // J = m d^2/8
    }
    // Velocity Verlet's kinetic energy at a whole step, with v_(n-1/2) = v_n - dt/2 F_n/m and
    // v_(n+1/2) = v_n + dt/2 F_n/m: (m/2) v_(n-1/2).v_(n+1/2) = (m/2) v_n^2 - dt^2 F_n^2/(8m). For a
    // linear elastic system this form, plus the stored energy at x_n, is exactly conserved by the
    // scheme; (m/2) v_n^2 alone oscillates by dt^2 F^2/8m (up to 3e-4 of the energy in the long run
    // of issue 6, bounded, no drift). Prescribed automata (inverse mass 0) have no such term.
    e.kinetic -= verletKineticTerm();
    if (config.oneDimensional) {
        for (std::size_t k = 0; k < pairs.size(); ++k) {
            const auto& mi = materials[a.material[pairs.i[k]]];
            const auto& mj = materials[a.material[pairs.j[k]]];
            const double w =
                0.5 * (mi.response.energy(pairs.eps[k]) + mj.response.energy(pairs.eps[k]));
            e.elastic += w * pairs.area[k] * pairs.r0[k];
        }
    } else {
        // Volumetric part per automaton, deviatoric and shear parts per pair side (s^2 + tau^2)/4G
        // over the side's volume S q0 (the sides of an interior automaton add up to its energy).
        if (config.manyBody)
            for (std::size_t k = 0; k < a.size(); ++k)
                e.elastic += a.volume0[k] * materials[a.material[k]].response.energy(a.epsV[k]);
        // Linked pairs only: an unlinked pair's s and tau are capped by its contact law and do not
        // measure stored energy.
        const auto& p = pairs;
        for (std::size_t k = 0; k < p.size(); ++k) {
            if (!p.active[k] || p.state[k] != PairState::Linked) continue;
            const double Gi = materials[a.material[p.i[k]]].shearModulus;
            const double Gj = materials[a.material[p.j[k]]].shearModulus;
            e.elastic += p.area[k] * (p.q0i[k] * sideEnergyDensity(p.sI[k], p.tauI[k], Gi) +
                                      p.q0j[k] * sideEnergyDensity(p.sJ[k], p.tauJ[k], Gj));
            // What (s^2 + tau^2)/4G over S q0 leaves out of the work done on the side: that of s
            // on the -eps_v/3 part of its strain (the out-of-plane deviator of plane strain) and
            // that of tau over the arm's change from q0 (docs/physics-notes.md).
            e.elastic += p.pathI[k] + p.pathJ[k];
        }
        e.elastic += hourglassEnergy() + contactEnergy();
    }
    e.viscous = viscousWork_;
    e.plastic = plasticWork_;
    e.fracture = fractureWork_;
    e.friction = frictionWork_;
    e.damping = dampingWork_;
    e.boundaryWork = boundaryWork_;
    e.initial = initialEnergy_;
    return e;
}

void Simulation::energyByBody(std::vector<double>& kinetic, std::vector<double>& elastic) const {
    const auto& a = automata;
    const std::size_t bodies = std::max<std::size_t>(1, bodyNames.size());
    kinetic.assign(bodies, 0.0);
    elastic.assign(bodies, 0.0);
    const double d = config.referenceSize;
    for (std::size_t k = 0; k < a.size(); ++k) {
        kinetic[a.body[k]] += 0.5 * a.mass[k] * (a.vx[k] * a.vx[k] + a.vy[k] * a.vy[k] +
                                                 d * d / 8.0 * a.omega[k] * a.omega[k]);
        if (!config.oneDimensional && config.manyBody)
            elastic[a.body[k]] += a.volume0[k] * materials[a.material[k]].response.energy(a.epsV[k]);
    }
    if (config.oneDimensional) {
        elastic[0] = energy().elastic;
        return;
    }
    const auto& p = pairs;
    for (std::size_t k = 0; k < p.size(); ++k) {
        if (!p.active[k] || p.state[k] != PairState::Linked) continue;
        const double Gi = materials[a.material[p.i[k]]].shearModulus;
        const double Gj = materials[a.material[p.j[k]]].shearModulus;
        elastic[a.body[p.i[k]]] += p.area[k] * p.q0i[k] * sideEnergyDensity(p.sI[k], p.tauI[k], Gi) + p.pathI[k];
        elastic[a.body[p.j[k]]] += p.area[k] * p.q0j[k] * sideEnergyDensity(p.sJ[k], p.tauJ[k], Gj) + p.pathJ[k];
    }
    // A contact's energy, each side's half to its body.
    for (std::size_t k = latticePairs_; k < p.size(); ++k) {
        if (!p.active[k]) continue;
        elastic[a.body[p.i[k]]] += contactHalfEnergy(k, p.i[k]);
        elastic[a.body[p.j[k]]] += contactHalfEnergy(k, p.j[k]);
    }
}

double Simulation::verletKineticTerm() const {
    const auto& a = automata;
    double t = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k)
        t += a.fx[k] * a.fx[k] * a.invMassX[k] + a.fy[k] * a.fy[k] * a.invMassY[k] +
             a.torque[k] * a.torque[k] * a.invInertia[k];
    return 0.125 * dt_ * dt_ * t;
}

// Each side's hourglass term hg = h K' r (r the residual of the fit) stores (S q0/2) h K' r^2 =
// (S q0/2) hg^2/(h K'): for a fixed K' and pair direction the side force is its gradient, so it is
// elastic energy like the pair springs' (without it the long run of issue 6 lost up to 6e-4 of its
// energy whenever the pulse deformed the lattice non-affinely).
double Simulation::hourglassSideEnergy(std::size_t k) const {
    const auto& p = pairs;
    const auto& a = automata;
    const double h = config.hourglass;
    if (!(h > 0.0) || config.oneDimensional || !p.active[k] || p.state[k] != PairState::Linked) return 0.0;
    double e = 0.0;
    for (int side = 0; side < 2; ++side) {
        const std::int32_t id = side ? p.j[k] : p.i[k];
        const double hg = side ? p.hgJ[k] : p.hgI[k];
        const double stiff = h * a.tangentK[static_cast<std::size_t>(id)];
        if (stiff > 0.0) e += 0.5 * p.area[k] * (side ? p.q0j[k] : p.q0i[k]) * hg * hg / stiff;
    }
    return e;
}

// What contact k holds is S r0 times the mean of its two materials' contact energy densities at
// eps = h/r0 (MaterialModel::contactEnergy; stagePairForces2D): the half of automaton id's side.
double Simulation::contactHalfEnergy(std::size_t k, std::int32_t id) const {
    const auto& p = pairs;
    const double eps = (p.r[k] - p.r0[k]) / p.r0[k];
    return 0.5 * p.area[k] * p.r0[k] * materials[automata.material[id]].contactEnergy(eps);
}

double Simulation::contactEnergy() const {
    const auto& p = pairs;
    double e = 0.0;
    for (std::size_t k = latticePairs_; k < p.size(); ++k)
        if (p.active[k]) e += contactHalfEnergy(k, p.i[k]) + contactHalfEnergy(k, p.j[k]);
    return e;
}

double Simulation::hourglassEnergy() const {
    double e = 0.0;
    for (std::size_t k = 0; k < latticePairs_; ++k) e += hourglassSideEnergy(k);
    return e;
}

void Simulation::checkEnergy() {
    EnergyBalance e = energy();
    // The blow-up check uses (m/2) v_n^2: the leapfrog form is no energy once dt is past the
    // stability limit (it can turn negative there), which is what this check is for.
    e.kinetic += verletKineticTerm();
    const double input = e.initial + std::max(e.boundaryWork, 0.0);
    double scale = 0.0;
    for (std::size_t k = 0; k < automata.size(); ++k) {
        const double c = materials[automata.material[k]].c0;
        scale += automata.mass[k] * c * c;
    }
    const double slack = 1e-9 * scale;
    if (!(e.mechanical() <= config.energyBlowUpFactor * input + slack)) {
        std::int64_t worst = 0;
        double worstKe = -1.0;
        for (std::size_t k = 0; k < automata.size(); ++k) {
            const double ke = automata.mass[k] * (automata.vx[k] * automata.vx[k] +
                                                  automata.vy[k] * automata.vy[k]);
            if (!(ke <= worstKe)) {
                worstKe = ke;
                worst = static_cast<std::int64_t>(k);
            }
        }
        stop(Instability::Kind::EnergyBlowUp, worst, "total mechanical energy (J)", e.mechanical(),
             time_);
    }
}

std::uint64_t Simulation::stateHash() const {
    std::uint64_t h = 1469598103934665603ULL;
    auto mix = [&h](std::uint64_t v) {
        for (int b = 0; b < 8; ++b) {
            h ^= (v >> (8 * b)) & 0xffU;
            h *= 1099511628211ULL;
        }
    };
    auto mixDoubles = [&](const std::vector<double>& v) {
        for (const double x : v) {
            const double y = x + 0.0; // -0 -> +0
            std::uint64_t bits;
            std::memcpy(&bits, &y, sizeof bits);
            mix(bits);
        }
    };
    const auto& a = automata;
    for (const auto* v : {&a.x, &a.y, &a.vx, &a.vy, &a.theta, &a.omega, &a.fx, &a.fy, &a.torque,
                          &a.epsV, &a.sigmaM, &a.epsP, &a.volOffset})
        mixDoubles(*v);
    const auto& p = pairs;
    mix(p.size());
    for (std::size_t k = 0; k < p.size(); ++k) {
        mix((static_cast<std::uint64_t>(static_cast<std::uint32_t>(p.i[k])) << 32) |
            static_cast<std::uint32_t>(p.j[k]));
        mix(static_cast<std::uint64_t>(p.state[k]) | (static_cast<std::uint64_t>(p.active[k]) << 8));
    }
    for (const auto* v : {&p.r, &p.sigma, &p.tau, &p.sI, &p.sJ, &p.tauI, &p.tauJ, &p.qi, &p.qj})
        mixDoubles(*v);
    mixDoubles({time_, dt_});
    mix(static_cast<std::uint64_t>(steps_));
    mix(static_cast<std::uint64_t>(brokenPairs_));
    return h;
}

void Simulation::stop(Instability::Kind kind, std::int64_t automaton, std::string quantity,
                      double value, double at) {
    if (instability_) return;
    // Found inside a step (at = time + dt): that step's number is steps_ + 1; found after it (the
    // energy check, at = time): steps_.
    const std::int64_t step = at > time_ ? steps_ + 1 : steps_;
    instability_ = Instability{kind, automaton, step, at, std::move(quantity), value};
}

} // namespace mca

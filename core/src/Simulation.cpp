// Simulation: the state of one MCA run and its step, an ordered list of stages (docs/formulation.md
// 5). The stages live one per file in step/, the constitutive laws they call in mca/laws/.
#include "mca/Simulation.hpp"

#include "step/Work.hpp"

#include <chrono>
#include <cstdio>
#include <cstring>

namespace mca {

Simulation::Simulation() : work_(std::make_unique<Work>()) {}
Simulation::~Simulation() = default;

std::string Instability::message() const {
    // Indexed by Kind: NonFinite, VolumeCollapse, EnergyBlowUp, Runaway.
    static const char* const kWhat[] = {"non-finite value", "automaton volume at or below zero",
                                        "energy blow-up", "automaton far outside the scene"};
    const char* what = kWhat[static_cast<int>(kind)];
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "unstable: %s at automaton %lld, t = %.6g s (step %lld): %s = %.6g", what,
                  static_cast<long long>(automaton), time, static_cast<long long>(step),
                  quantity.c_str(), value);
    return buf;
}

void Simulation::initialise() {
    driven_.clear();
    work_->bodyCount = std::max<std::size_t>(1, bodyNames.size());
    for (std::size_t k = 0; k < automata.size(); ++k) {
        if (automata.boundary[k] == Boundary::Driven)
            driven_.push_back(static_cast<std::int32_t>(k));
        work_->bodyCount = std::max<std::size_t>(work_->bodyCount, automata.body[k] + 1u);
    }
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
    ledger_.initial = 0.0;
    ledger_.initial = energy().mechanical();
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
        mix(static_cast<std::uint64_t>(p.state[k]) |
            (static_cast<std::uint64_t>(p.active[k]) << 8));
    }
    for (const auto* v : {&p.r, &p.sigma, &p.tau, &p.sI, &p.sJ, &p.tauI, &p.tauJ, &p.qi, &p.qj})
        mixDoubles(*v);
    mixDoubles({time_, dt_});
    mix(static_cast<std::uint64_t>(steps_));
    mix(static_cast<std::uint64_t>(brokenPairs_));
    return h;
}

} // namespace mca

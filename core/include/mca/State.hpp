// State: the solver state as structure-of-arrays, referred to by index (PHYSICS.md 1.2-1.3).
//
// Automata and pairs are plain contiguous arrays; nothing here allocates during a step. The arrays
// are sized once by the SceneBuilder. Units are SI; strains are Lagrangian (relative to the
// reference geometry), stresses are tension-positive.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace mca {

enum class Boundary : std::uint8_t {
    Free = 0,
    Fixed = 1,  // V = 0, omega = 0
    Driven = 2  // prescribed V (the piston of the chain)
};

enum class PairState : std::uint8_t { Linked = 0, Unlinked = 1 };

struct Automata {
    // Kinematics.
    std::vector<double> x, y;   // centre, m
    std::vector<double> vx, vy; // velocity, m/s
    std::vector<double> fx, fy; // total force of the current step, N
    // Reference properties.
    std::vector<double> x0, y0;    // reference centre, m
    std::vector<double> mass;      // m = rho0 Omega0, kg
    std::vector<double> invMass;   // 1/m, 0 for kinematically prescribed automata
    std::vector<double> volume0;   // Omega0, m^3
    std::vector<std::uint16_t> material;
    std::vector<Boundary> boundary;
    std::vector<std::uint8_t> cappedOnce; // 1 once the automaton entered the capped branch

    std::size_t size() const { return x.size(); }

    void resize(std::size_t n) {
        for (auto* v : {&x, &y, &vx, &vy, &fx, &fy, &x0, &y0, &mass, &invMass, &volume0})
            v->assign(n, 0.0);
        material.assign(n, 0);
        boundary.assign(n, Boundary::Free);
        cappedOnce.assign(n, 0);
    }
};

// A pair (i, j), i < j, stored once. In the 1D mode of the chain (PHYSICS.md 6.1, see
// docs/physics-notes.md) each pair is one cell of reference length r0 split equally between its two
// automata, and eps is the cell's volumetric strain.
struct Pairs {
    std::vector<std::int32_t> i, j;
    std::vector<double> r0;       // reference centre distance, m
    std::vector<double> area;     // contact "square" S_ij, m^2
    std::vector<double> r;        // current centre distance (signed along x in 1D), m
    std::vector<double> eps;      // central (volumetric) strain of the pair's cell
    std::vector<double> epsRate;  // its rate, 1/s
    std::vector<double> sigma;    // applied central specific force, Pa, tension positive
    std::vector<double> sigmaVisc; // viscous part of sigma, Pa (<= 0)
    std::vector<PairState> state;

    std::size_t size() const { return i.size(); }

    void resize(std::size_t n) {
        i.assign(n, 0);
        j.assign(n, 0);
        for (auto* v : {&r0, &area, &r, &eps, &epsRate, &sigma, &sigmaVisc}) v->assign(n, 0.0);
        state.assign(n, PairState::Linked);
    }
};

} // namespace mca

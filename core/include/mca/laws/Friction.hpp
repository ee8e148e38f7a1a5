// The tangential laws of pairs (docs/formulation.md 2.4, 3.3), pure functions.
//
// Coulomb: an unlinked pair's tangential stress, its sides' springs and the slip dashpot together,
// is capped at mu |sigma| (it pushes only, sigma <= 0); above the cap it slides and its two sides'
// springs are scaled by the same factor (step/PairForces2D.cpp). Slip dashpot: zeta rho c_s times
// the slip rate, to damp rotational ringing: on a linked pair added to its tangential stress (its
// power zeta rho c_s v^2 S dissipated as viscous work), on an unlinked pair inside the Coulomb cap
// (its work is friction's).
#pragma once

#include <algorithm>
#include <cmath>

namespace mca::laws {

// The factor on tau that caps it at mu |sigma| of a compression (sigma < 0); an unlinked pair in
// tension carries no tangential force (factor 0). 1 below the cap.
inline double coulombFactor(double tau, double mu, double sigma) {
    const double cap = mu * std::max(0.0, -sigma);
    if (!(std::abs(tau) > cap)) return 1.0;
    return std::abs(tau) > 0.0 ? cap / std::abs(tau) : 0.0;
}

// The dashpot's tangential stress (Pa) for the impedance rho c_s (Pa s/m) and slip rate (m/s).
inline double slipDashpot(double zeta, double impedance, double slipRate) {
    return zeta * impedance * slipRate;
}

} // namespace mca::laws

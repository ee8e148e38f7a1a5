// The tangential laws of pairs (docs/formulation.md 2.4, 3.3), pure functions.
//
// Coulomb: an unlinked pair's tangential stress is capped at mu |sigma| (it pushes only, sigma <=
// 0); above the cap it slides and its two sides are scaled by the same factor. Slip dashpot: zeta
// rho c_s times the slip rate, added to the tangential stress of every pair that carries force, to
// damp rotational ringing; its power zeta rho c_s v^2 S is always dissipated.
#pragma once

#include <cmath>

namespace mca::laws {

// The factor on tau that caps it at mu (-sigma): 1 below the cap. For sigma <= 0 only (the callers
// pass the compressive stress of an unlinked pair; a tension would give a negative factor).
inline double coulombFactor(double tau, double mu, double sigma) {
    const double cap = mu * -sigma;
    if (!(std::abs(tau) > cap)) return 1.0;
    return std::abs(tau) > 0.0 ? cap / std::abs(tau) : 0.0;
}

// The dashpot's tangential stress (Pa) for the impedance rho c_s (Pa s/m) and slip rate (m/s).
inline double slipDashpot(double zeta, double impedance, double slipRate) {
    return zeta * impedance * slipRate;
}

} // namespace mca::laws

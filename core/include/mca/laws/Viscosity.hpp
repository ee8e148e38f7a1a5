// Bulk (artificial) viscosity of an automaton's volume (docs/formulation.md 4.1), a pure function.
//
// Only under compression (rate < 0): q = -rho0 rate (C_Q^2 d^2 rate - C_L d c0), that is
// q = -rho0 (C_Q^2 d^2 rate^2 + C_L c0 d |rate|) <= 0: it adds compression and always dissipates,
// q rate >= 0. In expansion q = 0.
#pragma once

namespace mca::laws {

// q (Pa, tension positive, so <= 0) for the volumetric strain rate `rate` (1/s), with
// cq2d2 = C_Q^2 d^2 (m^2) and cld = C_L d (m).
inline double bulkViscosity(double density, double c0, double rate, double cq2d2, double cld) {
    return rate < 0.0 ? -density * rate * (cq2d2 * rate - cld * c0) : 0.0;
}

} // namespace mca::laws

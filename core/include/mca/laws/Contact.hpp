// The normal laws of unlinked pairs (docs/formulation.md 3.3), pure functions.
//
// A contact found by the search carries the stress of its materials in uniaxial strain at the
// strain eps = h/r0 of its own overlap, f(eps) + 4G eps/3 (compression only), with the energy
// density W(eps) + 2G eps^2/3 whose derivative it is: it gives back what it took up
// (docs/physics-notes.md, "contact law").
//
// A broken pair of the lattice keeps its central stress (its overlap stays in eps_v), compression
// only, capped by what an elastic uniaxial strain of its own overlap would give, M' h/r0 with
// M' = K'(eps_v) + 4G/3 averaged over its two automata [CHOICE]: a pair that broke open and closes
// again does not take the automata's pressure at once.
#pragma once

#include "mca/laws/VolumeResponse.hpp"

#include <algorithm>

namespace mca::laws {

inline double uniaxialContactStress(const VolumeResponse& response, double shearModulus,
                                    double eps) {
    return eps < 0.0 ? response.stress(eps) + 4.0 * shearModulus * eps / 3.0 : 0.0;
}

inline double uniaxialContactEnergy(const VolumeResponse& response, double shearModulus,
                                    double eps) {
    return eps < 0.0 ? response.energy(eps) + 2.0 * shearModulus * eps * eps / 3.0 : 0.0;
}

// The broken pair's central stress: sigma, no tension, no more compression than stiff h/r0.
inline double brokenPairCap(double sigma, double stiff, double h, double r0) {
    return std::min(std::max(sigma, stiff * h / r0), 0.0);
}

} // namespace mca::laws

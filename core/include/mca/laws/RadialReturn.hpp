// The radial return of an automaton's homogenised deviator (docs/formulation.md 3.1), pure
// functions.
//
// Linear isotropic hardening: sigma_Y = xi sigma_Y0 + H eps_p, xi the automaton's strength scatter
// multiplier (docs/formulation.md 4.3). When the trial von Mises stress sigma_int exceeds sigma_Y,
// every deviatoric part of the automaton's linked pair sides is scaled by M = sigma_Y / sigma_int
// (the homogenisation is linear, so the homogenised deviator lands exactly on the yield surface of
// the start of the step), and the equivalent plastic strain grows by (sigma_int - sigma_Y)/(3G +
// H). With hardening (H > 0) the consistent return would land on the surface after the step,
// sigma_Y + H Delta eps_p: the stress lags it by H/(3G + H) (sigma_int - sigma_Y), one step's
// hardening (tst_Laws pins this; a known gap, docs/physics-notes.md).
#pragma once

#include <cmath>

namespace mca::laws {

inline double yieldStress(double xi, double yield0, double hardening, double epsP) {
    return xi * yield0 + hardening * epsP;
}

struct ReturnResult {
    bool yielded = false; // sigma_int > sigma_Y
    double factor = 1.0;  // M: the deviator's scale (1 when elastic)
    double dEpsP = 0.0;   // increment of the equivalent plastic strain
};

inline ReturnResult radialReturn(double vonMises, double yield, double shearModulus,
                                 double hardening) {
    if (!(vonMises > yield)) return {};
    return {true, yield / vonMises, (vonMises - yield) / (3.0 * shearModulus + hardening)};
}

// The 3D von Mises stress of a plane-strain deviator (dxx, dyy, dxy), s_zz = -(dxx + dyy).
inline double vonMisesPlaneStrain(double dxx, double dyy, double dxy) {
    const double zz = -(dxx + dyy);
    return std::sqrt(1.5 * (dxx * dxx + dyy * dyy + zz * zz + 2.0 * dxy * dxy));
}

} // namespace mca::laws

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

#include <algorithm>
#include <cmath>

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

// A material without shear stiffness or hardening (3G + H = 0, allowed by the scene format) is
// never returned: its sides carry no deviator (what its automata's tensor holds is the geometric
// part), and Delta eps_p = (sigma_int - sigma_Y)/(3G + H) would be infinite (`mca bench
// stability`'s random scene 47 wrote plastic_strain = inf).
inline ReturnResult radialReturn(double vonMises, double yield, double shearModulus,
                                 double hardening) {
    if (!(vonMises > yield) || !(3.0 * shearModulus + hardening > 0.0)) return {};
    return {true, yield / vonMises, (vonMises - yield) / (3.0 * shearModulus + hardening)};
}

// The side stresses that add a given in-plane tensor to an automaton's stress: side j of weight w_j
// and direction n_j (t_j = (-ny, nx)) takes s_j = n.B.n and tau_j = n.B.t, which homogenise to
// F(B) = sum_j w_j ((n.B.n) n(x)n + (n.B.t) sym(n(x)t)); for the six equal sides of an undeformed
// interior automaton F is the identity. add() accumulates F over the sides, solve() returns the B
// with F(B) = delta (components xx, yy, xy), or false where F is singular (too few directions).
struct SideMap {
    double m[3][3] = {};

    void add(double w, double nx, double ny) {
        const double u[3] = {nx * nx, ny * ny, 2.0 * nx * ny};              // n.B.n = u . b
        const double v[3] = {-nx * ny, nx * ny, nx * nx - ny * ny};         // n.B.t = v . b
        const double p[3] = {nx * nx, ny * ny, nx * ny};                    // n(x)n
        const double r[3] = {-nx * ny, nx * ny, 0.5 * (nx * nx - ny * ny)}; // sym(n(x)t)
        for (int a = 0; a < 3; ++a)
            for (int c = 0; c < 3; ++c) m[a][c] += w * (p[a] * u[c] + r[a] * v[c]);
    }

    bool solve(const double delta[3], double b[3]) const {
        const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
        double norm2 = 0.0;
        for (const auto& row : m)
            for (const double x : row) norm2 += x * x;
        const double scale = norm2 * std::sqrt(norm2); // |F|^3: det relative to the map's size
        if (!(scale > 0.0) || !(std::abs(det) > 1e-9 * scale)) return false;
        for (int c = 0; c < 3; ++c) { // Cramer's rule
            double t[3][3];
            for (int a = 0; a < 3; ++a)
                for (int e = 0; e < 3; ++e) t[a][e] = e == c ? delta[a] : m[a][e];
            b[c] = (t[0][0] * (t[1][1] * t[2][2] - t[1][2] * t[2][1]) -
                    t[0][1] * (t[1][0] * t[2][2] - t[1][2] * t[2][0]) +
                    t[0][2] * (t[1][0] * t[2][1] - t[1][1] * t[2][0])) /
                   det;
        }
        return true;
    }
};

// The side stresses of a shift B (xx, yy, xy) on a side of direction (nx, ny): n.B.n and n.B.t.
inline double shiftNormal(const double* b, double nx, double ny) {
    return nx * nx * b[0] + ny * ny * b[1] + 2.0 * nx * ny * b[2];
}
inline double shiftTangential(const double* b, double nx, double ny) {
    return nx * ny * (b[1] - b[0]) + (nx * nx - ny * ny) * b[2];
}

// The 3D von Mises stress of a plane-strain deviator (dxx, dyy, dxy), s_zz = -(dxx + dyy).
inline double vonMisesPlaneStrain(double dxx, double dyy, double dxy) {
    const double zz = -(dxx + dyy);
    return std::sqrt(1.5 * (dxx * dxx + dyy * dyy + zz * zz + 2.0 * dxy * dxy));
}

// The largest lambda in [0, 1] at which the quadratic through f(0) = f0, f(1/2) = fh, f(1) = f1
// is >= 0, for f(0) >= 0 (0 when f0 < 0 too): the share of the side shift a return can take and
// still dissipate (step/AutomatonStress.cpp).
inline double largestNonNegative(double f0, double fh, double f1) {
    if (f1 >= 0.0) return 1.0;
    if (f0 < 0.0) return 0.0;
    // f(l) = f0 + b l + c l^2 with b = 4 fh - 3 f0 - f1, c = 2 (f0 + f1 - 2 fh).
    const double b = 4.0 * fh - 3.0 * f0 - f1, c = 2.0 * (f0 + f1 - 2.0 * fh);
    if (std::abs(c) < 1e-300) return b < 0.0 ? std::clamp(-f0 / b, 0.0, 1.0) : 1.0;
    const double disc = b * b - 4.0 * c * f0;
    if (disc < 0.0) return 0.0;
    // The root between 0 and 1 where f falls through 0 (f0 >= 0 > f1).
    const double sq = std::sqrt(disc);
    const double r1 = (-b - sq) / (2.0 * c), r2 = (-b + sq) / (2.0 * c);
    double best = 0.0;
    for (const double r : {r1, r2})
        if (r >= 0.0 && r <= 1.0) best = std::max(best, r);
    // Round-off can leave f(best) a hair below 0: step back until it is not.
    for (int k = 0; k < 4 && f0 + b * best + c * best * best < 0.0; ++k) best *= 1.0 - 1e-9;
    return best;
}

} // namespace mca::laws

// The Lambert-Jonas relation between impact velocity V and residual velocity V_r of a perforating
// rod (Lambert & Jonas 1976, BRL-R-1852):
//     V_r = a (V^p - V_bl^p)^(1/p)  for V > V_bl,   V_r = 0 otherwise,
// fitted by least squares through every run of a ballistic-limit search (stopped runs count as
// V_r = 0). For fixed V_bl and p the model is linear in a (a = sum g V_r / sum g^2 with
// g = (V^p - V_bl^p)^(1/p)), so the fit is a search over (V_bl, p) only: a grid over V_bl within
// the velocities run and p in [1, 6], refined twice around the best cell. The uncertainty of V_bl
// is the jackknife's: the fit repeated leaving out one run at a time,
//     se = sqrt((n - 1)/n sum_i (V_bl(i) - mean V_bl(.))^2).
#pragma once

#include <vector>

namespace mca::study {

struct LambertJonasFit {
    bool ok = false; // at least 2 perforated runs with V_r > 0 and one stopped or slower
    double a = 0.0, p = 0.0, vbl = 0.0;       // V_bl in m/s
    double vblSe = 0.0, aSe = 0.0, pSe = 0.0; // jackknife standard errors
    double rms = 0.0;                         // root mean square residual of V_r, m/s
    int n = 0;                                // runs fitted
    double at(double v) const;                // the fitted V_r at impact velocity v
};

LambertJonasFit fitLambertJonas(const std::vector<double>& v, const std::vector<double>& vr);

} // namespace mca::study

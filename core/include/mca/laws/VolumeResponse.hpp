// VolumeResponse: the mean-stress response f(eps) of an automaton's volume
// (docs/formulation.md 2.3).
//
// Linear (seed eq 2):       f(eps) = K eps.
// Shock adiabat (eqs 6-7):  f(eps) = K eps / (1 + b eps)^2 for eps < 0,  K' = K (1 - b eps)/(1 + b
// eps)^3,
//                           linear K eps in tension (eps >= 0) [CHOICE: eq 6 softens in tension],
//                           and beyond the cap strain eps_c, where K'(eps_c) = ratio * K, continued
//                           linearly with slope K'_max so that f stays monotone and C1 and dt
//                           bounded.
// Sign convention: f is the mean stress, tension positive; in compression f = -p < 0. At a Hugoniot
// state eps = -U/D the law gives f = -rho0 D U exactly (seed eq 5).
// energy(eps) is the strain-energy density W with dW/deps = f, W(0) = 0 (J/m^3).
#pragma once

#include <cmath>

namespace mca {

struct VolumeResponse {
    double K = 0.0; // bulk modulus rho0 c0^2, Pa
    double b = 0.0; // shock-adiabat slope; 0 for the linear law
    bool nonlinear = false;
    double epsCap = -1.0; // strain where the tangent reaches kMax (nonlinear only), < 0
    double kMax = 0.0;    // capped tangent K'_max, Pa
    double fCap = 0.0;    // f(epsCap), Pa
    double wCap = 0.0;    // energy(epsCap), J/m^3

    static VolumeResponse linear(double K) {
        VolumeResponse r;
        r.K = K;
        r.kMax = K;
        return r;
    }

    // `ratio` = K'_max / K (docs/formulation.md 2.3: 30). b == 0 degenerates to the linear law.
    static VolumeResponse shockAdiabat(double K, double b, double ratio) {
        if (b <= 0.0) return linear(K);
        VolumeResponse r;
        r.K = K;
        r.b = b;
        r.nonlinear = true;
        // g(y) = (1-y)/(1+y)^3 decreases monotonically on (-1, 0] from +inf to 1: bisect g = ratio.
        double lo = -1.0 + 1e-12, hi = 0.0;
        for (int it = 0; it < 200; ++it) {
            const double y = 0.5 * (lo + hi);
            const double g = (1.0 - y) / ((1.0 + y) * (1.0 + y) * (1.0 + y));
            (g > ratio ? lo : hi) = y;
        }
        const double y = 0.5 * (lo + hi);
        r.epsCap = y / b;
        r.kMax = K * (1.0 - y) / ((1.0 + y) * (1.0 + y) * (1.0 + y));
        r.fCap = K * r.epsCap / ((1.0 + y) * (1.0 + y));
        r.wCap = K / (b * b) * (std::log1p(y) + 1.0 / (1.0 + y) - 1.0);
        return r;
    }

    bool capped(double eps) const { return nonlinear && eps < epsCap; }

    double stress(double eps) const {
        if (!nonlinear || eps >= 0.0) return K * eps;
        if (eps < epsCap) return fCap + kMax * (eps - epsCap);
        const double x = 1.0 + b * eps;
        return K * eps / (x * x);
    }

    double tangent(double eps) const {
        if (!nonlinear || eps >= 0.0) return K;
        if (eps < epsCap) return kMax;
        const double x = 1.0 + b * eps;
        return K * (1.0 - b * eps) / (x * x * x);
    }

    double energy(double eps) const {
        if (!nonlinear || eps >= 0.0) return 0.5 * K * eps * eps;
        if (eps < epsCap) {
            const double de = eps - epsCap;
            return wCap + fCap * de + 0.5 * kMax * de * de;
        }
        const double x = 1.0 + b * eps;
        // W = K/b^2 (ln x + 1/x - 1): integral of K e/(1+be)^2 from 0.
        return K / (b * b) * (std::log(x) + 1.0 / x - 1.0);
    }
};

} // namespace mca

// Lambert-Jonas fit (LambertJonas.hpp).
#include "LambertJonas.hpp"

#include <algorithm>
#include <cmath>

namespace mca::study {

namespace {

double g(double v, double vbl, double p) {
    if (v <= vbl) return 0.0;
    return std::pow(std::pow(v, p) - std::pow(vbl, p), 1.0 / p);
}

struct Best {
    double sse = INFINITY, a = 0, p = 0, vbl = 0;
};

Best evaluate(const std::vector<double>& v, const std::vector<double>& vr, double vbl, double p) {
    double sg = 0, sgg = 0;
    for (std::size_t k = 0; k < v.size(); ++k) {
        const double x = g(v[k], vbl, p);
        sg += x * vr[k];
        sgg += x * x;
    }
    Best b;
    b.vbl = vbl;
    b.p = p;
    b.a = sgg > 0 ? std::max(0.0, sg / sgg) : 0.0;
    b.sse = 0;
    for (std::size_t k = 0; k < v.size(); ++k) {
        const double r = vr[k] - b.a * g(v[k], vbl, p);
        b.sse += r * r;
    }
    return b;
}

Best fit(const std::vector<double>& v, const std::vector<double>& vr) {
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    double vLo = 0.5 * *lo, vHi = *hi, pLo = 1.0, pHi = 6.0;
    Best best;
    for (int round = 0; round < 3; ++round) {
        constexpr int nv = 120, np = 50;
        const double dv = (vHi - vLo) / nv, dp = (pHi - pLo) / np;
        for (int i = 0; i <= nv; ++i)
            for (int j = 0; j <= np; ++j) {
                const Best b = evaluate(v, vr, vLo + i * dv, pLo + j * dp);
                if (b.sse < best.sse) best = b;
            }
        vLo = std::max(0.0, best.vbl - 2 * dv);
        vHi = best.vbl + 2 * dv;
        pLo = std::max(1.0, best.p - 2 * dp);
        pHi = std::min(6.0, best.p + 2 * dp);
    }
    return best;
}

} // namespace

double LambertJonasFit::at(double v) const {
    return a * g(v, vbl, p);
}

LambertJonasFit fitLambertJonas(const std::vector<double>& v, const std::vector<double>& vr) {
    LambertJonasFit f;
    f.n = static_cast<int>(v.size());
    int moving = 0;
    for (double x : vr) moving += x > 0;
    if (v.size() < 3 || moving < 2 || moving == f.n) return f;
    const Best b = fit(v, vr);
    f.ok = true;
    f.a = b.a;
    f.p = b.p;
    f.vbl = b.vbl;
    f.rms = std::sqrt(b.sse / double(v.size()));
    // Jackknife: leave one run out.
    std::vector<double> jv, ja, jp;
    for (std::size_t k = 0; k < v.size(); ++k) {
        std::vector<double> v1, r1;
        for (std::size_t i = 0; i < v.size(); ++i)
            if (i != k) v1.push_back(v[i]), r1.push_back(vr[i]);
        const Best bk = fit(v1, r1);
        jv.push_back(bk.vbl);
        ja.push_back(bk.a);
        jp.push_back(bk.p);
    }
    auto se = [&](const std::vector<double>& x) {
        double m = 0;
        for (double e : x) m += e;
        m /= double(x.size());
        double ss = 0;
        for (double e : x) ss += (e - m) * (e - m);
        return std::sqrt(double(x.size() - 1) / double(x.size()) * ss);
    };
    f.vblSe = se(jv);
    f.aSe = se(ja);
    f.pSe = se(jp);
    return f;
}

} // namespace mca::study

// Step 6 of the 2D step (docs/formulation.md 2.3): the elastic trial of the side forces,
// Delta s = 2G (Delta eps - Delta eps_v/3) (2G Delta eps without the many-body term) and
// Delta tau = 2G Delta gamma; the part of the work done on a linked side that (s^2 + tau^2)/4G over
// S q0 leaves out (pathI, pathJ: see energy()); and the hourglass side forces h K' (eps - n.E.n).
//
// Two kernels (step/TrialKernels.hpp): the scalar loop, and an AVX2 version of it chosen at run
// time where the CPU has AVX2, 4 pairs per vector, the same bits (docs/performance.md "SIMD with
// runtime dispatch").
#include "step/TrialKernels.hpp"
#include "step/Views.hpp"
#include "step/Work.hpp"

#include <cstdlib>
#include <cstring>

#if MCA_STEP_AVX2
#include <immintrin.h>
#endif

namespace mca {

namespace step {

namespace {

// h K' (eps - n.E.n) of the side of automaton id with central strain e, along the pair axis with
// g = (nx^2, ny^2, 2 nx ny) (0 without a fit).
inline double hourglassSide(const AutomatonView& a, double h, std::int32_t id, double gx, double gy,
                            double gxy, double e) {
    if (std::isnan(a.exx[id])) return 0.0;
    const double fitted = gx * a.exx[id] + gy * a.eyy[id] + gxy * a.exy[id];
    return h * a.tangentK[id] * (e - fitted);
}

} // namespace

// One block of the pass (the views by value: step/Views.hpp).
[[gnu::noinline]] void trialBlockScalar(PairView p, AutomatonView a, const double* __restrict shear,
                                        double vol, double h, std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
        const bool linked = p.state[k] == PairState::Linked;
        if (!p.active[k] || !linked) p.pathI[k] = p.pathJ[k] = 0.0;
        if (!p.active[k]) {
            p.hgI[k] = p.hgJ[k] = 0.0;
            continue;
        }
        const std::int32_t i = p.i[k], j = p.j[k];
        const double Gi = shear[i];
        const double Gj = shear[j];
        const double dsI = 2.0 * Gi * (p.dEpsI[k] - vol * a.dEpsV[i]);
        const double dsJ = 2.0 * Gj * (p.dEpsJ[k] - vol * a.dEpsV[j]);
        const double sIOld = p.sI[k], sJOld = p.sJ[k], tauIOld = p.tauI[k], tauJOld = p.tauJ[k];
        if (linked) {
            // The work of s on the eps_v/3 part of the side's strain (the out-of-plane
            // deviator of plane strain), and of tau over the arm's change: Delta gamma is
            // Delta l over the current arms q (docs/formulation.md 2.2), the work S q tau
            // Delta gamma, of which (s^2 + tau^2)/4G over S q0 holds S q0 tau Delta gamma.
            const double S = p.area[k];
            p.pathI[k] += S * (vol * p.q0i[k] * (sIOld + 0.5 * dsI) * a.dEpsV[i] +
                               (p.qi[k] - p.q0i[k]) * (tauIOld + Gi * p.dGamI[k]) * p.dGamI[k]);
            p.pathJ[k] += S * (vol * p.q0j[k] * (sJOld + 0.5 * dsJ) * a.dEpsV[j] +
                               (p.qj[k] - p.q0j[k]) * (tauJOld + Gj * p.dGamJ[k]) * p.dGamJ[k]);
        }
        p.sI[k] = sIOld + dsI;
        p.sJ[k] = sJOld + dsJ;
        p.tauI[k] = tauIOld + 2.0 * Gi * p.dGamI[k];
        p.tauJ[k] = tauJOld + 2.0 * Gj * p.dGamJ[k];
        if (h <= 0.0) continue;
        if (!linked) {
            p.hgI[k] = p.hgJ[k] = 0.0;
            continue;
        }
        const double nx = p.nx[k], ny = p.ny[k];
        const double gx = nx * nx, gy = ny * ny, gxy = 2.0 * nx * ny;
        p.hgI[k] = hourglassSide(a, h, i, gx, gy, gxy, p.qi[k] / p.q0i[k] - 1.0);
        p.hgJ[k] = hourglassSide(a, h, j, gx, gy, gxy, p.qj[k] / p.q0j[k] - 1.0);
    }
}

#if MCA_STEP_AVX2

bool cpuHasAvx2() {
    // __builtin_cpu_supports checks the OS's YMM state too (XGETBV), not only CPUID. MCA_SIMD=off
    // in the environment keeps the scalar kernels (to test and time them on an AVX2 machine).
    static const bool has = [] {
        if (const char* e = std::getenv("MCA_SIMD"); e && std::strcmp(e, "off") == 0) return false;
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx2") != 0;
    }();
    return has;
}

namespace {

// The lanes' masks, all ones or all zeros per 64-bit lane, from 4 bytes at b (0: false).
[[gnu::target("avx2")]] inline __m256d byteLanes(const std::uint8_t* b, std::uint8_t value,
                                                 bool equal) {
    std::int32_t four;
    std::memcpy(&four, b, sizeof four);
    const __m256i wide = _mm256_cvtepu8_epi64(_mm_cvtsi32_si128(four));
    const __m256i eq = _mm256_cmpeq_epi64(wide, _mm256_set1_epi64x(value));
    return _mm256_castsi256_pd(equal ? eq : _mm256_xor_si256(eq, _mm256_set1_epi64x(-1)));
}

// The automata of 4 pairs.
struct Index4 {
    std::size_t s[4];
};

inline Index4 index4(const std::int32_t* at) {
    return {{static_cast<std::size_t>(at[0]), static_cast<std::size_t>(at[1]),
             static_cast<std::size_t>(at[2]), static_cast<std::size_t>(at[3])}};
}

// base[id] per lane, by 4 scalar loads: on this project's Zen 5 machine the kernel ran 1.63x the
// scalar one, against 1.23x with vgatherdpd (docs/performance.md "SIMD with runtime dispatch").
// Every pair holds real automata, so lanes the caller masks out load too; their results are
// blended away.
[[gnu::target("avx2")]] inline __m256d gather(const double* base, const Index4& id) {
    return _mm256_set_pd(base[id.s[3]], base[id.s[2]], base[id.s[1]], base[id.s[0]]);
}

// The path work of one side of 4 pairs before its factor S (the scalar loop's pathI term):
// vol q0 (s_old + ds/2) dEps_v + (q - q0) (tau_old + G dGam) dGam.
[[gnu::target("avx2")]] inline __m256d sidePathWork(__m256d vol, __m256d q0, __m256d sOld,
                                                    __m256d ds, __m256d dEpsV, __m256d q,
                                                    __m256d tauOld, __m256d G, __m256d dGam) {
    const __m256d half = _mm256_set1_pd(0.5);
    const __m256d volume = _mm256_mul_pd(
        _mm256_mul_pd(_mm256_mul_pd(vol, q0), _mm256_add_pd(sOld, _mm256_mul_pd(half, ds))), dEpsV);
    const __m256d arm = _mm256_mul_pd(
        _mm256_mul_pd(_mm256_sub_pd(q, q0), _mm256_add_pd(tauOld, _mm256_mul_pd(G, dGam))), dGam);
    return _mm256_add_pd(volume, arm);
}

// hourglassSide() on 4 lanes; 0 where exx is NaN.
[[gnu::target("avx2")]] inline __m256d hourglassSides(const AutomatonView& a, __m256d h,
                                                      const Index4& id, __m256d gx, __m256d gy,
                                                      __m256d gxy, __m256d e) {
    const __m256d exx = gather(a.exx, id);
    const __m256d eyy = gather(a.eyy, id);
    const __m256d exy = gather(a.exy, id);
    const __m256d tk = gather(a.tangentK, id);
    const __m256d fitted = _mm256_add_pd(
        _mm256_add_pd(_mm256_mul_pd(gx, exx), _mm256_mul_pd(gy, eyy)), _mm256_mul_pd(gxy, exy));
    const __m256d side = _mm256_mul_pd(_mm256_mul_pd(h, tk), _mm256_sub_pd(e, fitted));
    return _mm256_andnot_pd(_mm256_cmp_pd(exx, exx, _CMP_UNORD_Q), side);
}

} // namespace

// The scalar loop's operations, in its order, on 4 pairs at a time: add, sub, mul and div are
// exact per lane, and there is no FMA (the target is "avx2" alone, and no fma intrinsic), so each
// lane gets the bits trialBlockScalar() computes. The branches become masks: every array the
// scalar loop may write is loaded, blended and stored whole (the block is this thread's alone).
[[gnu::target("avx2"), gnu::noinline]] void trialBlockAvx2(PairView p, AutomatonView a,
                                                           const double* __restrict shear,
                                                           double vol, double h, std::size_t begin,
                                                           std::size_t end) {
    const __m256d zero = _mm256_setzero_pd();
    const __m256d two = _mm256_set1_pd(2.0), one = _mm256_set1_pd(1.0);
    const __m256d vv = _mm256_set1_pd(vol), vh = _mm256_set1_pd(h);
    const bool hourglass = !(h <= 0.0); // the scalar loop's `if (h <= 0.0) continue;`
    std::size_t k = begin;
    for (; k + 4 <= end; k += 4) {
        const __m256d active = byteLanes(p.active + k, 0, false);
        const __m256d linked = byteLanes(reinterpret_cast<const std::uint8_t*>(p.state + k),
                                         static_cast<std::uint8_t>(PairState::Linked), true);
        const __m256d both = _mm256_and_pd(active, linked);
        if (_mm256_movemask_pd(active) == 0) {
            _mm256_storeu_pd(p.pathI + k, zero);
            _mm256_storeu_pd(p.pathJ + k, zero);
            _mm256_storeu_pd(p.hgI + k, zero);
            _mm256_storeu_pd(p.hgJ + k, zero);
            continue;
        }
        const Index4 i = index4(p.i + k), j = index4(p.j + k);
        const __m256d Gi = gather(shear, i), Gj = gather(shear, j);
        const __m256d dEpsVi = gather(a.dEpsV, i), dEpsVj = gather(a.dEpsV, j);
        const __m256d twoGi = _mm256_mul_pd(two, Gi), twoGj = _mm256_mul_pd(two, Gj);
        const __m256d dsI = _mm256_mul_pd(
            twoGi, _mm256_sub_pd(_mm256_loadu_pd(p.dEpsI + k), _mm256_mul_pd(vv, dEpsVi)));
        const __m256d dsJ = _mm256_mul_pd(
            twoGj, _mm256_sub_pd(_mm256_loadu_pd(p.dEpsJ + k), _mm256_mul_pd(vv, dEpsVj)));
        const __m256d sIOld = _mm256_loadu_pd(p.sI + k), sJOld = _mm256_loadu_pd(p.sJ + k);
        const __m256d tauIOld = _mm256_loadu_pd(p.tauI + k), tauJOld = _mm256_loadu_pd(p.tauJ + k);
        const __m256d dGamI = _mm256_loadu_pd(p.dGamI + k), dGamJ = _mm256_loadu_pd(p.dGamJ + k);
        const __m256d q0i = _mm256_loadu_pd(p.q0i + k), q0j = _mm256_loadu_pd(p.q0j + k);
        const __m256d qi = _mm256_loadu_pd(p.qi + k), qj = _mm256_loadu_pd(p.qj + k);
        {
            const __m256d S = _mm256_loadu_pd(p.area + k);
            const __m256d workI = sidePathWork(vv, q0i, sIOld, dsI, dEpsVi, qi, tauIOld, Gi, dGamI);
            const __m256d workJ = sidePathWork(vv, q0j, sJOld, dsJ, dEpsVj, qj, tauJOld, Gj, dGamJ);
            const __m256d pathI =
                _mm256_add_pd(_mm256_loadu_pd(p.pathI + k), _mm256_mul_pd(S, workI));
            const __m256d pathJ =
                _mm256_add_pd(_mm256_loadu_pd(p.pathJ + k), _mm256_mul_pd(S, workJ));
            _mm256_storeu_pd(p.pathI + k, _mm256_and_pd(both, pathI));
            _mm256_storeu_pd(p.pathJ + k, _mm256_and_pd(both, pathJ));
        }
        _mm256_storeu_pd(p.sI + k, _mm256_blendv_pd(sIOld, _mm256_add_pd(sIOld, dsI), active));
        _mm256_storeu_pd(p.sJ + k, _mm256_blendv_pd(sJOld, _mm256_add_pd(sJOld, dsJ), active));
        _mm256_storeu_pd(
            p.tauI + k,
            _mm256_blendv_pd(tauIOld, _mm256_add_pd(tauIOld, _mm256_mul_pd(twoGi, dGamI)), active));
        _mm256_storeu_pd(
            p.tauJ + k,
            _mm256_blendv_pd(tauJOld, _mm256_add_pd(tauJOld, _mm256_mul_pd(twoGj, dGamJ)), active));
        if (!hourglass) {
            // Active pairs keep their hourglass forces, inactive ones get 0.
            _mm256_storeu_pd(p.hgI + k, _mm256_and_pd(active, _mm256_loadu_pd(p.hgI + k)));
            _mm256_storeu_pd(p.hgJ + k, _mm256_and_pd(active, _mm256_loadu_pd(p.hgJ + k)));
            continue;
        }
        const __m256d nx = _mm256_loadu_pd(p.nx + k), ny = _mm256_loadu_pd(p.ny + k);
        const __m256d gx = _mm256_mul_pd(nx, nx), gy = _mm256_mul_pd(ny, ny);
        const __m256d gxy = _mm256_mul_pd(_mm256_mul_pd(two, nx), ny);
        const __m256d eI = _mm256_sub_pd(_mm256_div_pd(qi, q0i), one);
        const __m256d eJ = _mm256_sub_pd(_mm256_div_pd(qj, q0j), one);
        _mm256_storeu_pd(p.hgI + k, _mm256_and_pd(both, hourglassSides(a, vh, i, gx, gy, gxy, eI)));
        _mm256_storeu_pd(p.hgJ + k, _mm256_and_pd(both, hourglassSides(a, vh, j, gx, gy, gxy, eJ)));
    }
    if (k < end) trialBlockScalar(p, a, shear, vol, h, k, end);
}

#else

bool cpuHasAvx2() {
    return false;
}

#endif

} // namespace step

void Simulation::stagePairTrialStress() {
    const step::QuietSkip& quiet = work_->quiet;
#if MCA_STEP_AVX2
    const bool avx2 = step::cpuHasAvx2();
#endif
    step::forBlocks(
        work_->none, pairs.size(), [&](step::NoSums&, std::size_t begin, std::size_t end) {
            if (quiet.skipsPairs(begin, end, latticePairs_)) return;
            const step::PairView p(pairs);
            const step::AutomatonView a(automata);
            const double vol = config.manyBody ? step::kThird : 0.0;
#if MCA_STEP_AVX2
            if (avx2) {
                step::trialBlockAvx2(p, a, work_->shear.data(), vol, config.hourglass, begin, end);
                return;
            }
#endif
            step::trialBlockScalar(p, a, work_->shear.data(), vol, config.hourglass, begin, end);
        });
}

} // namespace mca

// The constitutive laws of core/include/mca/laws/, each checked against its closed form or its
// defining identity (a derivative, a balance, a surface it must land on), recomputed here
// independently of the header (Eigen for the tensor algebra, finite differences for derivatives).
// Every tolerance is stated where it is used; each check can fail (none reads back a value the
// law just assigned).
#include "mca/laws/Contact.hpp"
#include "mca/laws/Fracture.hpp"
#include "mca/laws/Friction.hpp"
#include "mca/laws/PairSplit.hpp"
#include "mca/laws/RadialReturn.hpp"
#include "mca/laws/StrainFit.hpp"
#include "mca/laws/Viscosity.hpp"
#include "mca/laws/VolumeResponse.hpp"

#include <Eigen/Dense>
#include <QtTest>

#include <cfloat>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

using namespace mca;
using namespace mca::laws;

namespace {

// |a - b| <= tol max(|a|, |b|, floor): relative, with an absolute floor for values near 0.
bool near(double a, double b, double tol, double floor = 0.0) {
    return std::abs(a - b) <= tol * std::max({std::abs(a), std::abs(b), floor});
}

QByteArray msg(const char* what, double got, double want) {
    return QByteArray(what) + ": got " + QByteArray::number(got, 'g', 17) + ", want " +
           QByteArray::number(want, 'g', 17) + " (diff " + QByteArray::number(got - want, 'g', 3) +
           ")";
}

// The von Mises stress of a plane-strain deviator, independently: the full 3x3 deviator
// (s_zz = -(s_xx + s_yy)), its deviatoric part taken again (so a non-deviatoric input would show),
// sqrt(3/2 s:s).
double vonMises3(double dxx, double dyy, double dxy) {
    Eigen::Matrix3d s;
    s << dxx, dxy, 0.0, dxy, dyy, 0.0, 0.0, 0.0, -(dxx + dyy);
    const Eigen::Matrix3d dev = s - s.trace() / 3.0 * Eigen::Matrix3d::Identity();
    return std::sqrt(1.5 * (dev.array() * dev.array()).sum());
}

// The von Mises and mean stresses of a full 3x3 stress tensor.
double vonMisesOf(const Eigen::Matrix3d& sigma) {
    const Eigen::Matrix3d dev = sigma - sigma.trace() / 3.0 * Eigen::Matrix3d::Identity();
    return std::sqrt(1.5 * (dev.array() * dev.array()).sum());
}
double meanOf(const Eigen::Matrix3d& sigma) {
    return sigma.trace() / 3.0;
}

// The hexagonal-lattice steel of the solver's defaults (order of magnitude is what matters).
constexpr double kRho = 7850.0, kC0 = 4570.0, kB = 1.49, kG = 81.8e9;
constexpr double kK = kRho * kC0 * kC0; // 1.64e11 Pa
constexpr double kRatio = 30.0;         // docs/formulation.md 2.3: K'_max = 30 K

// The strain fit's normal equations from directions and central strains, built here.
struct Normal {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
};
Eigen::Vector3d gOf(double angle) {
    const double nx = std::cos(angle), ny = std::sin(angle);
    return {nx * nx, ny * ny, 2.0 * nx * ny};
}
// e = n.E.n with the tensor E = [[exx, exy], [exy, eyy]].
double centralStrain(double angle, double exx, double eyy, double exy) {
    const Eigen::Vector2d n(std::cos(angle), std::sin(angle));
    Eigen::Matrix2d E;
    E << exx, exy, exy, eyy;
    return n.dot(E * n);
}
Normal normalEquations(const std::vector<double>& angles, const std::vector<double>& strains) {
    Normal s;
    for (std::size_t k = 0; k < angles.size(); ++k) {
        const Eigen::Vector3d g = gOf(angles[k]);
        s.A += g * g.transpose();
        s.b += g * strains[k];
    }
    return s;
}
StrainFit fit(const Normal& s) {
    return fitStrain(s.A(0, 0), s.A(0, 1), s.A(0, 2), s.A(1, 1), s.A(1, 2), s.A(2, 2), s.b(0),
                     s.b(1), s.b(2));
}

// Whether a strain fit recovered (exx, eyy, exy) to 1e-12 of their size; the message names the
// component that missed.
QByteArray fitMiss(const mca::laws::StrainFit& f, double exx, double eyy, double exy) {
    const double scale = std::max({std::abs(exx), std::abs(eyy), std::abs(exy)});
    if (!(std::abs(f.exx - exx) <= 1e-12 * scale)) return msg("exx", f.exx, exx);
    if (!(std::abs(f.eyy - eyy) <= 1e-12 * scale)) return msg("eyy", f.eyy, eyy);
    if (!(std::abs(f.exy - exy) <= 1e-12 * scale)) return msg("exy (tensor shear)", f.exy, exy);
    return {};
}

} // namespace

class tst_Laws : public QObject {
    Q_OBJECT

private slots:
    // ---- RadialReturn.hpp ----
    void yieldStressClosedForm();
    void vonMisesPlaneStrainMatchesTensor();
    void radialReturnLandsOnYieldSurface();
    void radialReturnElasticBelowYield();
    void radialReturnHardeningConsistency();
    // ---- Fracture.hpp ----
    void tensileFractureThreshold();
    void failureStrainFractureThreshold();
    void crackBandWorkIsFractureEnergy();
    void druckerPragerStressForms();
    void druckerPragerFractureThreshold();
    // ---- Friction.hpp ----
    void coulombCap();
    void slipDashpotDissipatesAndIsLinear();
    // ---- Viscosity.hpp ----
    void bulkViscosityDissipates();
    // ---- VolumeResponse.hpp ----
    void volumeLinearLaw();
    void shockAdiabatEnergyIsPotential();
    void shockAdiabatTangentIsDerivative();
    void shockAdiabatCapIsC1();
    void shockAdiabatHugoniot();
    // ---- Contact.hpp ----
    void uniaxialContactLaw();
    void brokenPairCapBounds();
    // ---- PairSplit.hpp ----
    void splitIncrementBalances();
    // ---- StrainFit.hpp ----
    void fitStrainHexagonalAffine();
    void fitStrainRandomAgainstEigen();
    void fitStrainDegenerate();
};

// ======================================================================= RadialReturn.hpp

void tst_Laws::yieldStressClosedForm() {
    // sigma_Y = xi sigma_Y0 + H eps_p, to rounding (1e-15 relative).
    QVERIFY(near(yieldStress(1.0, 1.2e9, 0.0, 0.3), 1.2e9, 1e-15));
    QVERIFY(near(yieldStress(0.8, 1.0e9, 2.0e9, 0.25), 0.8e9 + 0.5e9, 1e-15));
    QVERIFY(near(yieldStress(1.1, 1.0e9, 5.0e8, 0.0), 1.1e9, 1e-15));
    // Linear in eps_p with slope H.
    const double y0 = yieldStress(0.9, 7e8, 3e9, 0.1), y1 = yieldStress(0.9, 7e8, 3e9, 0.3);
    QVERIFY2(near((y1 - y0) / 0.2, 3e9, 1e-12), msg("slope", (y1 - y0) / 0.2, 3e9));
}

void tst_Laws::vonMisesPlaneStrainMatchesTensor() {
    // Against the full 3x3 deviator (Eigen), 1e-14 relative, on random deviators.
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1e9, 1e9);
    for (int t = 0; t < 1000; ++t) {
        const double dxx = u(rng), dyy = u(rng), dxy = u(rng);
        const double got = vonMisesPlaneStrain(dxx, dyy, dxy), want = vonMises3(dxx, dyy, dxy);
        QVERIFY2(near(got, want, 1e-14), msg("von Mises", got, want));
    }
    // Hand cases: pure shear tau gives sqrt(3) tau; the deviator of uniaxial stress sigma
    // (2/3, -1/3, -1/3) sigma gives sigma.
    QVERIFY(near(vonMisesPlaneStrain(0.0, 0.0, 1e8), std::sqrt(3.0) * 1e8, 1e-15));
    QVERIFY(near(vonMisesPlaneStrain(2.0 / 3.0 * 6e8, -1.0 / 3.0 * 6e8, 0.0), 6e8, 1e-15));
}

void tst_Laws::radialReturnLandsOnYieldSurface() {
    // A trial deviator above the yield stress: the scaled deviator M (dxx, dyy, dxy) has a von
    // Mises stress (recomputed with Eigen) equal to sigma_Y within 1e-12 relative; dEpsP =
    // (sigma_int - sigma_Y)/(3G + H) within 1e-14 relative; 0 < M < 1.
    std::mt19937_64 rng(12);
    std::uniform_real_distribution<double> u(-2e9, 2e9), f(0.05, 0.999), h(0.0, 5e9);
    for (int t = 0; t < 1000; ++t) {
        const double dxx = u(rng), dyy = u(rng), dxy = u(rng);
        const double sInt = vonMises3(dxx, dyy, dxy);
        const double Y = f(rng) * sInt, H = t % 4 == 0 ? 0.0 : h(rng);
        const ReturnResult r = radialReturn(sInt, Y, kG, H);
        QVERIFY(r.yielded);
        QVERIFY(r.factor > 0.0 && r.factor < 1.0);
        const double after = vonMises3(r.factor * dxx, r.factor * dyy, r.factor * dxy);
        QVERIFY2(near(after, Y, 1e-12), msg("returned von Mises", after, Y));
        const double dEpsP = (sInt - Y) / (3.0 * kG + H);
        QVERIFY2(near(r.dEpsP, dEpsP, 1e-14), msg("dEpsP", r.dEpsP, dEpsP));
        QVERIFY(r.dEpsP > 0.0);
    }
}

void tst_Laws::radialReturnElasticBelowYield() {
    // At or below the yield stress nothing changes: not yielded, M = 1, dEpsP = 0 (exact).
    for (const double ratio : {0.0, 0.3, 0.999999, 1.0}) {
        const double Y = 1e9;
        const ReturnResult r = radialReturn(ratio * Y, Y, kG, 2e9);
        QVERIFY(!r.yielded);
        QCOMPARE(r.factor, 1.0);
        QCOMPARE(r.dEpsP, 0.0);
    }
    // Just above (one part in 1e12): yielded, with M just below 1.
    const ReturnResult r = radialReturn(1e9 * (1.0 + 1e-12), 1e9, kG, 0.0);
    QVERIFY(r.yielded);
    QVERIFY(r.factor < 1.0 && r.factor > 1.0 - 1e-11);
    // No shear stiffness and no hardening (G = H = 0): never returned, nothing infinite.
    const ReturnResult fluid = radialReturn(2e9, 1e9, 0.0, 0.0);
    QVERIFY(!fluid.yielded);
    QCOMPARE(fluid.factor, 1.0);
    QCOMPARE(fluid.dEpsP, 0.0);
}

void tst_Laws::radialReturnHardeningConsistency() {
    // What holds with linear hardening H > 0 (sigma_Y = xi sigma_Y0 + H eps_p):
    //  (1) dEpsP is the classical consistent increment: sigma_int - 3G dEpsP equals the yield
    //  stress
    //      AFTER the step, xi sigma_Y0 + H (eps_p + dEpsP), within 1e-12 relative;
    //  (2) the returned stress M sigma_int equals the yield stress BEFORE the step (M uses the
    //      sigma_Y passed in), so it lies below the hardened surface by exactly H dEpsP; the
    //      returned state is inside the new surface, so the next trial with no further strain is
    //      elastic;
    //  (3) with H = 0 both coincide: M sigma_int = sigma_int - 3G dEpsP = sigma_Y.
    const double xi = 0.95, y0 = 1.0e9, G = kG;
    for (const double H : {0.0, 1e9, 5e9, 20e9}) {
        for (const double epsP : {0.0, 0.05, 0.4}) {
            const double Y = yieldStress(xi, y0, H, epsP);
            const double sInt = 1.7 * Y;
            const ReturnResult r = radialReturn(sInt, Y, G, H);
            QVERIFY(r.yielded);
            const double yAfter = yieldStress(xi, y0, H, epsP + r.dEpsP);
            const double classical = sInt - 3.0 * G * r.dEpsP;
            QVERIFY2(near(classical, yAfter, 1e-12),
                     msg("sigma_int - 3G dEpsP vs Y after", classical, yAfter));
            const double returned = r.factor * sInt;
            QVERIFY2(near(returned, Y, 1e-14), msg("returned vs Y before", returned, Y));
            QVERIFY2(near(yAfter - returned, H * r.dEpsP, 1e-9, Y),
                     msg("lag", yAfter - returned, H * r.dEpsP));
            QVERIFY(!radialReturn(returned, yAfter, G, H).yielded);
            if (H == 0.0) QVERIFY(near(classical, returned, 1e-14));
        }
    }
}

// ======================================================================= Fracture.hpp

void tst_Laws::tensileFractureThreshold() {
    // sigma >= sigma_t weakest breaks; one part in 1e12 below does not; sigma_t = 0 switches it
    // off.
    const double st = 1.5e9;
    for (const double w : {1.0, 0.73, 1.2}) {
        const double th = st * w;
        QVERIFY(!tensileFracture(th * (1.0 - 1e-12), st, w));
        QVERIFY(tensileFracture(th, st, w));
        QVERIFY(tensileFracture(th * (1.0 + 1e-12), st, w));
        QVERIFY(!tensileFracture(-th, st, w)); // compression never breaks it
    }
    // The scaling by weakest: a stress between 0.73 sigma_t and sigma_t breaks the weak pair only.
    QVERIFY(tensileFracture(0.9 * st, st, 0.73));
    QVERIFY(!tensileFracture(0.9 * st, st, 1.0));
    // Off.
    QVERIFY(!tensileFracture(1e30, 0.0, 1.0));
    QVERIFY(!tensileFracture(0.0, 0.0, 1.0));
}

void tst_Laws::failureStrainFractureThreshold() {
    // The MEAN plastic strain (eps_p,i + eps_p,j)/2 >= eps_f weakest breaks.
    const double ef = 1.3;
    for (const double w : {1.0, 0.8}) {
        const double th = ef * w;
        QVERIFY(!failureStrainFracture(th * (1.0 - 1e-12), th * (1.0 - 1e-12), ef, w));
        QVERIFY(failureStrainFracture(th, th, ef, w));
        // Mean at the threshold with unequal sides: 2 th and 0.
        QVERIFY(failureStrainFracture(2.0 * th, 0.0, ef, w));
        QVERIFY(failureStrainFracture(0.0, 2.0 * th, ef, w));
        // One side past it but the mean below: no fracture (it is the mean, not the max).
        QVERIFY(!failureStrainFracture(1.5 * th, 0.4 * th, ef, w));
    }
    QVERIFY(failureStrainFracture(1.1, 1.1, ef, 0.8));
    QVERIFY(!failureStrainFracture(1.1, 1.1, ef, 1.0));
    QVERIFY(!failureStrainFracture(100.0, 100.0, 0.0, 1.0));
}

// laws::bandFailureStrain: the plastic work of a band one automaton wide, d times the integral of
// sigma_Y0 + H eps from eps_i to the returned eps_f, is G_c per unit area; recomputed here with
// Simpson's rule (exact for the linear yield stress up to round-off), at three automaton sizes and
// with and without hardening. The band's strain goes as 1/d without hardening.
void tst_Laws::crackBandWorkIsFractureEnergy() {
    const double Gc = 4.0e5, Y = 1.0e9;
    for (const double H : {0.0, 2.0e9}) {
        for (const double epsI : {0.0, 0.3}) {
            for (const double d : {1e-3, 0.5e-3, 0.25e-3}) {
                const double ef = bandFailureStrain(epsI, Gc, Y, H, d);
                QVERIFY(ef > epsI);
                const int n = 1000; // even
                const double h = (ef - epsI) / n;
                double sum = 0.0;
                for (int k = 0; k <= n; ++k) {
                    const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
                    sum += w * (Y + H * (epsI + k * h));
                }
                const double work = d * sum * h / 3.0;
                QVERIFY2(std::abs(work / Gc - 1.0) < 1e-12,
                         qPrintable(QString("H %1 eps_i %2 d %3: work %4 J/m^2")
                                        .arg(H)
                                        .arg(epsI)
                                        .arg(d)
                                        .arg(work)));
            }
        }
    }
    // Without hardening the band strain halves when d doubles.
    QCOMPARE(bandFailureStrain(0.0, Gc, Y, 0.0, 1e-3) * 2.0,
             bandFailureStrain(0.0, Gc, Y, 0.0, 0.5e-3));
    // No fracture energy (or no yield stress): the local failure strain alone.
    QCOMPARE(bandFailureStrain(0.7, 0.0, Y, 0.0, 1e-3), 0.7);
    QCOMPARE(bandFailureStrain(0.7, Gc, 0.0, 0.0, 1e-3), 0.7);
}

void tst_Laws::druckerPragerStressForms() {
    // alpha = 1 (sigma_c = sigma_t, or no tensile strength) reduces sigma_eq to the mean von Mises
    // stress, whatever the mean stresses (1e-15 relative).
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<double> vm(0.0, 3e9), sm(-3e9, 3e9);
    for (int t = 0; t < 200; ++t) {
        const double vi = vm(rng), vj = vm(rng), mi = sm(rng), mj = sm(rng);
        const double want = 0.5 * (vi + vj);
        QVERIFY(near(druckerPragerStress(2e9, 2e9, vi, vj, mi, mj), want, 1e-15, 1.0));
        QVERIFY(near(druckerPragerStress(0.0, 4e9, vi, vj, mi, mj), want, 1e-15, 1.0));
    }
    // A hand-computed case: sigma_t 100, sigma_c 400 (alpha 4); von Mises 200 and 300 (mean 250),
    // mean stresses -50 and -150 (mean -100): 5/2 250 + 3/2 3 (-100) = 625 - 450 = 175.
    QVERIFY2(
        near(druckerPragerStress(100.0, 400.0, 200.0, 300.0, -50.0, -150.0), 175.0, 1e-15),
        msg("hand case", druckerPragerStress(100.0, 400.0, 200.0, 300.0, -50.0, -150.0), 175.0));
    // The defining property of the two-parameter surface: uniaxial tension at sigma_t and uniaxial
    // compression at sigma_c both lie exactly on sigma_eq = sigma_c (stresses built as tensors,
    // von Mises and mean recomputed with Eigen), 1e-14 relative.
    for (const auto& [st, sc] :
         {std::pair{1.0e9, 3.0e9}, std::pair{0.5e9, 0.5e9}, std::pair{2e8, 4.2e9}}) {
        Eigen::Matrix3d tension = Eigen::Matrix3d::Zero(), compression = Eigen::Matrix3d::Zero();
        tension(0, 0) = st;
        compression(1, 1) = -sc;
        const double eqT = druckerPragerStress(st, sc, vonMisesOf(tension), vonMisesOf(tension),
                                               meanOf(tension), meanOf(tension));
        const double eqC =
            druckerPragerStress(st, sc, vonMisesOf(compression), vonMisesOf(compression),
                                meanOf(compression), meanOf(compression));
        QVERIFY2(near(eqT, sc, 1e-14), msg("uniaxial tension at sigma_t", eqT, sc));
        QVERIFY2(near(eqC, sc, 1e-14), msg("uniaxial compression at sigma_c", eqC, sc));
        // And hydrostatic pressure lowers sigma_eq when alpha > 1 (compression strengthens).
        if (sc > st) QVERIFY(druckerPragerStress(st, sc, 1e9, 1e9, -1e9, -1e9) < 1e9);
    }
}

void tst_Laws::druckerPragerFractureThreshold() {
    const double sc = 3e9;
    for (const double w : {1.0, 0.6}) {
        const double th = sc * w;
        QVERIFY(!druckerPragerFracture(th * (1.0 - 1e-12), sc, w));
        QVERIFY(druckerPragerFracture(th, sc, w));
        QVERIFY(druckerPragerFracture(th * 1.5, sc, w));
    }
    QVERIFY(druckerPragerFracture(2e9, sc, 0.6));
    QVERIFY(!druckerPragerFracture(2e9, sc, 1.0));
    QVERIFY(!druckerPragerFracture(1e30, 0.0, 1.0));
}

// ======================================================================= Friction.hpp

void tst_Laws::coulombCap() {
    // Above the cap: |factor tau| = mu |sigma| within 2 ulp, the sign of tau kept (0 < factor < 1);
    // below or at it: factor exactly 1; sigma = 0: tau becomes 0; mu = 0: frictionless.
    // (sigma <= 0 is the law's domain: the callers pass compressive or zero normal stresses.)
    std::mt19937_64 rng(14);
    std::uniform_real_distribution<double> tauD(-5e9, 5e9), muD(0.01, 1.2), sD(-5e9, 0.0);
    int above = 0, below = 0;
    for (int t = 0; t < 5000; ++t) {
        const double tau = tauD(rng), mu = muD(rng), sigma = sD(rng);
        const double cap = mu * std::abs(sigma);
        const double f = coulombFactor(tau, mu, sigma);
        if (std::abs(tau) > cap) {
            ++above;
            QVERIFY(f > 0.0 && f < 1.0);
            const double capped = f * tau;
            QVERIFY2(std::abs(std::abs(capped) - cap) <= 2.0 * DBL_EPSILON * cap,
                     msg("|f tau|", std::abs(capped), cap));
            QVERIFY(std::signbit(capped) == std::signbit(tau));
        } else {
            ++below;
            QCOMPARE(f, 1.0);
        }
    }
    QVERIFY(above > 500 && below > 500);
    // Exactly at the cap: not above, factor 1.
    QCOMPARE(coulombFactor(0.5 * 2e9, 0.5, -2e9), 1.0);
    QCOMPARE(coulombFactor(-0.5 * 2e9, 0.5, -2e9), 1.0);
    // Zero normal stress: no tangential stress (and no NaN, also for tau = 0).
    QCOMPARE(coulombFactor(3e8, 0.4, 0.0) * 3e8, 0.0);
    QCOMPARE(coulombFactor(-3e8, 0.4, 0.0) * -3e8, 0.0);
    QVERIFY(std::isfinite(coulombFactor(0.0, 0.4, 0.0)));
    QCOMPARE(coulombFactor(0.0, 0.4, 0.0) * 0.0, 0.0);
    // mu = 0: any tau is removed.
    QCOMPARE(coulombFactor(1e6, 0.0, -1e9) * 1e6, 0.0);
    // A hand case: tau 3e8 against 0.2 * 1e9 = 2e8: factor 2/3.
    QVERIFY(near(coulombFactor(3e8, 0.2, -1e9), 2.0 / 3.0, 1e-15));
    QVERIFY(near(coulombFactor(-3e8, 0.2, -1e9), 2.0 / 3.0, 1e-15));
}

void tst_Laws::slipDashpotDissipatesAndIsLinear() {
    // tau = zeta Z v (1e-15 relative); its power tau v = zeta Z v^2 >= 0 for either sign of v;
    // odd and linear in v (superposition within 1e-14 relative).
    const double Z = kRho * std::sqrt(kG / kRho); // rho c_s
    std::mt19937_64 rng(15);
    std::uniform_real_distribution<double> v(-500.0, 500.0), z(0.0, 0.5), c(-3.0, 3.0);
    for (int t = 0; t < 1000; ++t) {
        const double zeta = z(rng), v1 = v(rng), v2 = v(rng), a = c(rng), b = c(rng);
        const double tau = slipDashpot(zeta, Z, v1);
        QVERIFY2(near(tau, zeta * Z * v1, 1e-15, 1e-300), msg("dashpot", tau, zeta * Z * v1));
        QVERIFY(tau * v1 >= 0.0);
        QVERIFY(slipDashpot(zeta, Z, -v1) * -v1 >= 0.0);
        QCOMPARE(slipDashpot(zeta, Z, -v1), -tau);
        const double lin = slipDashpot(zeta, Z, a * v1 + b * v2);
        const double sup = a * slipDashpot(zeta, Z, v1) + b * slipDashpot(zeta, Z, v2);
        const double scale = zeta * Z * (std::abs(a * v1) + std::abs(b * v2));
        QVERIFY2(std::abs(lin - sup) <= 1e-14 * scale, msg("superposition", lin, sup));
    }
    QCOMPARE(slipDashpot(0.1, Z, 0.0), 0.0);
    QVERIFY(near(slipDashpot(0.1, 2e7, 3.0), 6e6, 1e-15));
}

// ======================================================================= Viscosity.hpp

void tst_Laws::bulkViscosityDissipates() {
    // Compression (rate < 0): q = -rho0 (C_Q^2 d^2 rate^2 + C_L d c0 |rate|) within 1e-14
    // relative, q < 0 and q rate > 0; expansion and rest: q = 0 exactly.
    const double d = 1e-3, cq2d2 = 1.5 * 1.5 * d * d, cld = 0.06 * d;
    std::mt19937_64 rng(16);
    std::uniform_real_distribution<double> lr(-2.0, 8.0); // |rate| from 1e-2 to 1e8 1/s
    for (int t = 0; t < 1000; ++t) {
        const double rate = -std::pow(10.0, lr(rng));
        const double q = bulkViscosity(kRho, kC0, rate, cq2d2, cld);
        const double want = -kRho * (cq2d2 * rate * rate + cld * kC0 * std::abs(rate));
        QVERIFY2(near(q, want, 1e-14), msg("q", q, want));
        QVERIFY(q < 0.0);
        QVERIFY(q * rate > 0.0);
        QCOMPARE(bulkViscosity(kRho, kC0, -rate, cq2d2, cld), 0.0);
    }
    QCOMPARE(bulkViscosity(kRho, kC0, 0.0, cq2d2, cld), 0.0);
    // Each term alone: linear rho0 C_L d c0 rate, quadratic -rho0 C_Q^2 d^2 rate^2.
    QVERIFY(near(bulkViscosity(kRho, kC0, -1e5, 0.0, cld), kRho * cld * kC0 * -1e5, 1e-15));
    QVERIFY(near(bulkViscosity(kRho, kC0, -1e5, cq2d2, 0.0), -kRho * cq2d2 * 1e10, 1e-15));
    // Continuous at rate = 0 (the linear term vanishes with the rate).
    QVERIFY(std::abs(bulkViscosity(kRho, kC0, -1e-12, cq2d2, cld)) < 1e-6);
}

// ======================================================================= VolumeResponse.hpp

void tst_Laws::volumeLinearLaw() {
    // f = K eps, W = K eps^2/2, K' = K (1e-15 relative), never capped, on both sides of 0; and
    // shockAdiabat with b = 0 degenerates to it.
    for (const VolumeResponse& r :
         {VolumeResponse::linear(kK), VolumeResponse::shockAdiabat(kK, 0.0, kRatio)}) {
        for (const double eps : {-0.6, -0.1, -1e-6, 0.0, 1e-6, 0.02, 0.3}) {
            QVERIFY(near(r.stress(eps), kK * eps, 1e-15, 1e-300));
            QVERIFY(near(r.energy(eps), 0.5 * kK * eps * eps, 1e-15, 1e-300));
            QVERIFY(near(r.tangent(eps), kK, 1e-15));
            QVERIFY(!r.capped(eps));
        }
    }
}

namespace {
// The sample strains of the shock adiabat: tension, the adiabat's compression branch, both sides of
// the cap and deep behind it.
std::vector<double> adiabatStrains(const VolumeResponse& r) {
    std::vector<double> e{0.2, 0.05, 1e-3, 0.0, -1e-3, -0.02, -0.1, -0.2, -0.3};
    for (const double s : {0.999, 0.99, 0.9, 1.0, 1.01, 1.1, 1.3, 1.6}) e.push_back(s * r.epsCap);
    return e;
}
} // namespace

void tst_Laws::shockAdiabatEnergyIsPotential() {
    // dW/deps = f by central differences (step 2e-6), on every branch: tension, the adiabat in
    // compression, the capped continuation, and across eps = 0 and eps_cap (where W is C2).
    // Tolerance 5e-7 of max(|f|, 1e-3 K); measured at most 2e-8 of it, the rounding of W's
    // ln x + 1/x - 1 (about 1e-16 K/b^2, divided by 2h) near eps = 0 against the truncation
    // h^2 f'''/6. W(0) = 0 and W > 0 away from 0.
    for (const double b : {1.49, 1.24, 1.34, 2.5}) {
        const VolumeResponse r = VolumeResponse::shockAdiabat(kK, b, kRatio);
        QVERIFY(r.epsCap < 0.0);
        QCOMPARE(r.energy(0.0), 0.0);
        const double h = 2e-6;
        bool sawCapped = false, sawAdiabat = false, sawTension = false;
        for (const double eps : adiabatStrains(r)) {
            const double fd = (r.energy(eps + h) - r.energy(eps - h)) / (2.0 * h);
            const double f = r.stress(eps);
            QVERIFY2(
                std::abs(fd - f) <= 5e-7 * std::max(std::abs(f), 1e-3 * kK),
                msg(("dW/deps at eps " + QByteArray::number(eps) + ", b " + QByteArray::number(b))
                        .constData(),
                    fd, f));
            if (eps != 0.0) QVERIFY(r.energy(eps) > 0.0);
            sawCapped |= r.capped(eps);
            sawAdiabat |= eps < 0.0 && !r.capped(eps);
            sawTension |= eps > 0.0;
        }
        QVERIFY(sawCapped && sawAdiabat && sawTension);
        // Tension: linear K eps [CHOICE in the header], closed forms.
        QVERIFY(near(r.stress(0.05), kK * 0.05, 1e-15));
        QVERIFY(near(r.energy(0.05), 0.5 * kK * 0.05 * 0.05, 1e-15));
        // Compression on the adiabat, the closed forms f = K eps/(1 + b eps)^2 and
        // W = K/b^2 (ln(1 + b eps) + 1/(1 + b eps) - 1), 1e-13 relative.
        const double e = 0.5 * r.epsCap, x = 1.0 + b * e;
        QVERIFY(near(r.stress(e), kK * e / (x * x), 1e-13));
        QVERIFY(near(r.energy(e), kK / (b * b) * (std::log(x) + 1.0 / x - 1.0), 1e-12));
    }
}

void tst_Laws::shockAdiabatTangentIsDerivative() {
    // K' = df/deps by central differences (step 1e-7), 1e-6 relative, on every branch away from the
    // kinks of K' (eps_cap, where K' is continuous but not smooth, is checked in the next test);
    // K'(0) = K from both sides, f strictly increasing (K' > 0) over the whole range.
    for (const double b : {1.49, 1.24, 2.5}) {
        const VolumeResponse r = VolumeResponse::shockAdiabat(kK, b, kRatio);
        const double h = 1e-7;
        for (const double eps : adiabatStrains(r)) {
            if (eps == r.epsCap || eps == 0.0) continue;
            if (std::abs(eps - r.epsCap) < 2.0 * h) continue;
            const double fd = (r.stress(eps + h) - r.stress(eps - h)) / (2.0 * h);
            QVERIFY2(near(fd, r.tangent(eps), 1e-6),
                     msg(("K' at eps " + QByteArray::number(eps)).constData(), fd, r.tangent(eps)));
        }
        // Across eps = 0 the law is C1 (the adiabat's K'(0) = K): one-sided quotients both give K.
        const double left = (r.stress(0.0) - r.stress(-h)) / h,
                     right = (r.stress(h) - r.stress(0.0)) / h;
        QVERIFY2(near(left, kK, 1e-6), msg("K' left of 0", left, kK));
        QVERIFY2(near(right, kK, 1e-6), msg("K' right of 0", right, kK));
        double prev = r.stress(2.0 * r.epsCap);
        for (int k = 1; k <= 2000; ++k) {
            const double eps = 2.0 * r.epsCap + k * (0.1 - 2.0 * r.epsCap) / 2000.0;
            const double f = r.stress(eps);
            QVERIFY(f > prev);
            QVERIFY(r.tangent(eps) > 0.0);
            prev = f;
        }
    }
}

void tst_Laws::shockAdiabatCapIsC1() {
    // The cap strain eps_cap is where the adiabat's tangent K (1 - y)/(1 + y)^3, y = b eps,
    // reaches ratio K (1e-12 relative, computed here from the closed form); behind it K' = ratio K;
    // f continuous (no jump over 2 delta beyond 1e-6 of the slope's share) and C1 (one-sided
    // quotients with delta 1e-8 agree within 1e-5); capped() is true exactly beyond eps_cap.
    for (const double b : {1.49, 1.24, 1.34, 2.5}) {
        for (const double ratio : {30.0, 5.0, 100.0}) {
            const VolumeResponse r = VolumeResponse::shockAdiabat(kK, b, ratio);
            const double c = r.epsCap;
            const double y = b * c;
            QVERIFY(y > -1.0 && y < 0.0);
            const double gCap = (1.0 - y) / ((1.0 + y) * (1.0 + y) * (1.0 + y));
            QVERIFY2(near(gCap, ratio, 1e-12),
                     msg("K'(eps_cap)/K from the closed form", gCap, ratio));
            QVERIFY2(near(r.tangent(c), ratio * kK, 1e-12),
                     msg("tangent at eps_cap", r.tangent(c), ratio * kK));
            QVERIFY(near(r.tangent(1.001 * c), ratio * kK, 1e-12));
            QVERIFY(near(r.tangent(3.0 * c), ratio * kK, 1e-12));
            QVERIFY(r.capped(1.0000001 * c));
            QVERIFY(!r.capped(0.9999999 * c));
            // Linear continuation behind the cap: f(eps) = f(eps_cap) + ratio K (eps - eps_cap),
            // with f(eps_cap) from the adiabat's closed form.
            const double fCap = kK * c / ((1.0 + y) * (1.0 + y));
            const double deep = 2.0 * c;
            QVERIFY2(near(r.stress(deep), fCap + ratio * kK * (deep - c), 1e-12),
                     msg("capped branch", r.stress(deep), fCap + ratio * kK * (deep - c)));
            // Continuity and C1 at the cap.
            const double delta = 1e-8;
            const double fl = r.stress(c - delta), f0 = r.stress(c), fr = r.stress(c + delta);
            const double jump = (fr - fl) - 2.0 * delta * ratio * kK;
            QVERIFY2(std::abs(jump) <= 1e-6 * 2.0 * delta * ratio * kK + 1e-15 * std::abs(f0),
                     msg("jump of f at eps_cap", fr - fl, 2.0 * delta * ratio * kK));
            const double sl = (f0 - fl) / delta, sr = (fr - f0) / delta;
            QVERIFY2(near(sl, sr, 1e-5), msg("one-sided slopes at eps_cap", sl, sr));
            // W continuous too.
            QVERIFY(near(r.energy(c - delta), r.energy(c + delta), 1e-6));
        }
    }
}

void tst_Laws::shockAdiabatHugoniot() {
    // The Hugoniot identity: with D = c0 + b U, K = rho0 c0^2, the state eps = -U/D carries
    // f = -rho0 D U (Rankine-Hugoniot momentum jump), within 1e-13 relative, for steel, tungsten
    // and aluminium at particle velocities up to 2 km/s (all on the adiabat's uncapped branch).
    struct Metal {
        const char* name;
        double rho0, c0, b;
    };
    for (const Metal& m :
         {Metal{"steel", 7850.0, 4570.0, 1.49}, Metal{"tungsten", 19300.0, 4030.0, 1.24},
          Metal{"aluminium", 2700.0, 5350.0, 1.34}}) {
        const VolumeResponse r = VolumeResponse::shockAdiabat(m.rho0 * m.c0 * m.c0, m.b, kRatio);
        for (const double U : {10.0, 200.0, 500.0, 1000.0, 2000.0}) {
            const double D = m.c0 + m.b * U;
            const double eps = -U / D;
            QVERIFY(!r.capped(eps));
            const double f = r.stress(eps), want = -m.rho0 * D * U;
            QVERIFY2(
                near(f, want, 1e-13),
                msg((QByteArray(m.name) + " U " + QByteArray::number(U)).constData(), f, want));
            // Energy: the Hugoniot energy jump is U^2/2 per unit mass, rho0 U^2/2 per unit
            // initial volume, and the Rayleigh line's area is f eps/2 = rho0 U^2/2; the adiabat
            // (|f| convex in |eps|: K' grows) stores less than that chord (W < f eps/2).
            QVERIFY(near(0.5 * f * eps, 0.5 * m.rho0 * U * U, 1e-13));
            QVERIFY(r.energy(eps) < 0.5 * m.rho0 * U * U);
        }
    }
}

// ======================================================================= Contact.hpp

void tst_Laws::uniaxialContactLaw() {
    // The contact stress f(eps) + 4G eps/3 is the derivative of its energy W(eps) + 2G eps^2/3
    // (central differences, step 2e-6, 5e-7 of max(|sigma|, 1e-3 K), as for the volume law) on
    // both volume laws and every branch; it is 0 in tension (and its energy too); its small-strain
    // slope is K + 4G/3 (1e-14 for the linear law, 1e-6 at eps = -1e-8 on the adiabat, whose
    // secant there differs by about 2 b |eps|).
    const VolumeResponse lin = VolumeResponse::linear(kK),
                         shock = VolumeResponse::shockAdiabat(kK, kB, kRatio);
    for (const VolumeResponse* r : {&lin, &shock}) {
        const double h = 2e-6;
        std::vector<double> eps{
            -1e-4, -1e-3, -0.05, -0.2, 0.5 * shock.epsCap, 1.2 * shock.epsCap, 2.0 * shock.epsCap};
        for (const double e : eps) {
            const double fd =
                (uniaxialContactEnergy(*r, kG, e + h) - uniaxialContactEnergy(*r, kG, e - h)) /
                (2.0 * h);
            const double s = uniaxialContactStress(*r, kG, e);
            QVERIFY2(std::abs(fd - s) <= 5e-7 * std::max(std::abs(s), 1e-3 * kK),
                     msg("d energy/d eps", fd, s));
            QVERIFY(s < 0.0);
            QVERIFY(uniaxialContactEnergy(*r, kG, e) > 0.0);
            // The closed form: the volume law plus the uniaxial shear part.
            QVERIFY(near(s, r->stress(e) + 4.0 * kG * e / 3.0, 1e-14));
        }
        for (const double e : {0.0, 1e-9, 0.01, 0.3}) {
            QCOMPARE(uniaxialContactStress(*r, kG, e), 0.0);
            QCOMPARE(uniaxialContactEnergy(*r, kG, e), 0.0);
        }
        const double e = -1e-8;
        const double slope = uniaxialContactStress(*r, kG, e) / e, want = kK + 4.0 * kG / 3.0;
        QVERIFY2(near(slope, want, r == &lin ? 1e-14 : 1e-6),
                 msg("small-strain slope", slope, want));
    }
    // Shear modulus 0: the volume law alone.
    QVERIFY(near(uniaxialContactStress(shock, 0.0, -0.1), shock.stress(-0.1), 1e-15));
}

void tst_Laws::brokenPairCapBounds() {
    // For an overlap h < 0: the result is never positive, never below stiff h/r0 (the elastic
    // uniaxial stress of the overlap), and equals sigma in between (exactly: it passes through).
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> s(-6e9, 2e9), hD(-1e-4, 0.0), st(1e10, 5e12);
    const double r0 = 1e-3;
    int inside = 0, clipped = 0, tension = 0;
    for (int t = 0; t < 5000; ++t) {
        const double sigma = s(rng), h = hD(rng), stiff = st(rng);
        const double bound = stiff * h / r0;
        const double c = brokenPairCap(sigma, stiff, h, r0);
        QVERIFY(c <= 0.0);
        QVERIFY(c >= bound);
        if (sigma >= bound && sigma <= 0.0) {
            QCOMPARE(c, sigma);
            ++inside;
        } else if (sigma > 0.0) {
            QCOMPARE(c, 0.0);
            ++tension;
        } else {
            QCOMPARE(c, bound);
            ++clipped;
        }
    }
    QVERIFY(inside > 100 && clipped > 100 && tension > 100);
    // A hand case: stiff 2e11, overlap 1e-6 of r0 1e-3: bound -2e8.
    QCOMPARE(brokenPairCap(-5e8, 2e11, -1e-6, 1e-3), 2e11 * -1e-6 / 1e-3);
    QCOMPARE(brokenPairCap(-1e8, 2e11, -1e-6, 1e-3), -1e8);
    // A gap (h >= 0): no stress.
    QCOMPARE(brokenPairCap(-1e8, 2e11, 1e-6, 1e-3), 0.0);
    QCOMPARE(brokenPairCap(-1e8, 2e11, 0.0, 1e-3), 0.0);
}

// ======================================================================= PairSplit.hpp

void tst_Laws::splitIncrementBalances() {
    // With R = sigma_known_j - sigma_known_i the split satisfies, to 1e-13 of the terms' size:
    //   a_i de_i + a_j de_j = Delta                       (the sides add up to the pair's change)
    //   2 G_i de_i + sigma_known_i = 2 G_j de_j + sigma_known_j   (equal specific forces,
    //                                                      i.e. 2 G_i de_i - 2 G_j de_j = R)
    // for random moduli (one side possibly without shear stiffness), arms, Delta and known parts.
    std::mt19937_64 rng(18);
    std::uniform_real_distribution<double> g(1e9, 3e11), a(1e-4, 2e-3), dl(-1e-6, 1e-6),
        sk(-2e9, 2e9);
    for (int t = 0; t < 5000; ++t) {
        const double Gi = t % 7 == 0 ? 0.0 : g(rng), Gj = t % 11 == 0 ? 0.0 : g(rng);
        if (Gi == 0.0 && Gj == 0.0) continue;
        const double ai = a(rng), aj = a(rng), delta = dl(rng), ki = sk(rng), kj = sk(rng);
        const double R = kj - ki;
        const SideStrains e = splitIncrement(Gi, Gj, ai, aj, delta, R);
        const double sumScale = std::abs(ai * e.i) + std::abs(aj * e.j) + std::abs(delta);
        QVERIFY2(std::abs(ai * e.i + aj * e.j - delta) <= 1e-13 * sumScale,
                 msg("a_i de_i + a_j de_j", ai * e.i + aj * e.j, delta));
        const double fi = 2.0 * Gi * e.i + ki, fj = 2.0 * Gj * e.j + kj;
        const double forceScale =
            std::abs(2.0 * Gi * e.i) + std::abs(2.0 * Gj * e.j) + std::abs(ki) + std::abs(kj);
        QVERIFY2(std::abs(fi - fj) <= 1e-13 * forceScale,
                 msg("2G_i de_i + known_i vs 2G_j de_j + known_j", fi, fj));
    }
    // R = 0 (the default split): the stiffer side strains less, G_i de_i = G_j de_j.
    const SideStrains e = splitIncrement(2e11, 5e10, 1e-3, 1e-3, 1e-6, 0.0);
    QVERIFY(e.i < e.j);
    QVERIFY(near(2e11 * e.i, 5e10 * e.j, 1e-14));
    // Equal sides: half each, Delta/(a_i + a_j).
    const SideStrains eq = splitIncrement(8e10, 8e10, 1e-3, 1e-3, 1e-6, 0.0);
    QVERIFY(near(eq.i, 0.5e-3, 1e-14) && near(eq.j, 0.5e-3, 1e-14));
    // No shear stiffness on either side: the same strain Delta/(a_i + a_j), whatever R.
    for (const double R : {0.0, 1e9, -3e8}) {
        const SideStrains z = splitIncrement(0.0, 0.0, 1e-3, 3e-3, 2e-6, R);
        QCOMPARE(z.i, z.j);
        QVERIFY(near(z.i, 2e-6 / 4e-3, 1e-15));
    }
}

// ======================================================================= StrainFit.hpp

void tst_Laws::fitStrainHexagonalAffine() {
    // The six directions of the hexagonal lattice (k 60 degrees, and the same lattice rotated):
    // an affine strain's central strains e = n.E.n are fitted back exactly, 1e-12 of |E|.
    std::mt19937_64 rng(19);
    std::uniform_real_distribution<double> u(-0.05, 0.05), rot(0.0, std::numbers::pi);
    for (int t = 0; t < 200; ++t) {
        const double exx = u(rng), eyy = u(rng), exy = u(rng), theta = t == 0 ? 0.0 : rot(rng);
        std::vector<double> angles, strains;
        for (int k = 0; k < 6; ++k) {
            angles.push_back(theta + k * std::numbers::pi / 3.0);
            strains.push_back(centralStrain(angles.back(), exx, eyy, exy));
        }
        const StrainFit f = fit(normalEquations(angles, strains));
        QVERIFY(f.ok);
        const QByteArray miss = fitMiss(f, exx, eyy, exy);
        QVERIFY2(miss.isEmpty(), miss.constData());
    }
    // A surface automaton keeps three of the six (0, 60, 120 degrees): still exact.
    const std::vector<double> three{0.0, std::numbers::pi / 3.0, 2.0 * std::numbers::pi / 3.0};
    std::vector<double> s3;
    for (const double a : three) s3.push_back(centralStrain(a, 0.01, -0.02, 0.004));
    const StrainFit f3 = fit(normalEquations(three, s3));
    QVERIFY(f3.ok);
    QVERIFY(near(f3.exx, 0.01, 1e-12) && near(f3.eyy, -0.02, 1e-12) && near(f3.exy, 0.004, 1e-12));
}

void tst_Laws::fitStrainRandomAgainstEigen() {
    // Random sets of 3 to 8 directions spread over the half circle (so that they are independent):
    // (1) an affine strain is recovered to 1e-12 of |E|; (2) with non-affine central strains the
    // fit equals the least-squares solution computed by Eigen two ways, the normal equations by
    // LDL^T and the overdetermined system g_k . E = e_k by column-pivoting QR, within 1e-10
    // relative (the condition numbers stay below 1e3).
    std::mt19937_64 rng(20);
    std::uniform_real_distribution<double> u(-0.05, 0.05), jitter(-0.35, 0.35);
    std::uniform_int_distribution<int> count(3, 8);
    for (int t = 0; t < 1000; ++t) {
        const int n = count(rng);
        std::vector<double> angles;
        // n directions at least 0.3 pi/n apart on the half circle; on odd t every other one is
        // reversed (n and -n give the same central strain and the same g).
        for (int k = 0; k < n; ++k) {
            const double flip = (t % 2 == 1 && k % 2 == 1) ? std::numbers::pi : 0.0;
            angles.push_back((k + jitter(rng)) * std::numbers::pi / n + flip);
        }
        const double exx = u(rng), eyy = u(rng), exy = u(rng);
        std::vector<double> affine, noisy;
        for (const double a : angles) {
            affine.push_back(centralStrain(a, exx, eyy, exy));
            noisy.push_back(affine.back() + u(rng));
        }
        const StrainFit fa = fit(normalEquations(angles, affine));
        QVERIFY(fa.ok);
        const QByteArray miss = fitMiss(fa, exx, eyy, exy);
        QVERIFY2(miss.isEmpty(), miss.constData());

        const Normal ne = normalEquations(angles, noisy);
        const StrainFit fn = fit(ne);
        QVERIFY(fn.ok);
        const Eigen::Vector3d got(fn.exx, fn.eyy, fn.exy);
        const Eigen::Vector3d ldlt = ne.A.ldlt().solve(ne.b);
        Eigen::MatrixXd Gm(n, 3);
        Eigen::VectorXd ev(n);
        for (int k = 0; k < n; ++k) {
            Gm.row(k) = gOf(angles[static_cast<std::size_t>(k)]).transpose();
            ev(k) = noisy[static_cast<std::size_t>(k)];
        }
        const Eigen::Vector3d qr = Gm.colPivHouseholderQr().solve(ev);
        QVERIFY2((got - ldlt).norm() <= 1e-10 * ldlt.norm(),
                 msg("fit vs LDLT", (got - ldlt).norm(), 0.0));
        QVERIFY2((got - qr).norm() <= 1e-10 * qr.norm(), msg("fit vs QR", (got - qr).norm(), 0.0));
    }
}

void tst_Laws::fitStrainDegenerate() {
    // Too few independent directions: no fit. All directions equal (any number of them); a
    // direction and its opposite (the same g); two distinct directions (rank 2); no directions.
    for (const double a : {0.0, 0.4, std::numbers::pi / 3.0}) {
        for (const int n : {1, 3, 6}) {
            std::vector<double> angles(static_cast<std::size_t>(n), a), strains;
            for (const double x : angles) strains.push_back(centralStrain(x, 0.01, 0.02, 0.003));
            QVERIFY(!fit(normalEquations(angles, strains)).ok);
        }
    }
    {
        const std::vector<double> angles{0.3, 0.3 + std::numbers::pi, 0.3, 0.3 + std::numbers::pi};
        QVERIFY(!fit(normalEquations(angles, {0.01, 0.01, 0.01, 0.01})).ok);
    }
    {
        const std::vector<double> angles{0.0, std::numbers::pi / 2.0, std::numbers::pi,
                                         1.5 * std::numbers::pi};
        QVERIFY(!fit(normalEquations(angles, {0.01, 0.02, 0.01, 0.02})).ok);
    }
    QVERIFY(!fit(Normal{}).ok);
    // Two directions plus a third nearly equal to one of them (1e-5 rad apart): below the
    // 1e-6 tr(A)^3 threshold, no fit; 0.3 rad apart: a fit.
    {
        const std::vector<double> near3{0.0, std::numbers::pi / 2.0, 1e-5};
        QVERIFY(!fit(normalEquations(near3, {0.0, 0.0, 0.0})).ok);
        const std::vector<double> far3{0.0, std::numbers::pi / 2.0, 0.3};
        QVERIFY(fit(normalEquations(far3, {0.0, 0.0, 0.0})).ok);
    }
}

QTEST_GUILESS_MAIN(tst_Laws)
#include "tst_Laws.moc"

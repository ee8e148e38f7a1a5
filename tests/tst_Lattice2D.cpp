// tst_Lattice2D: the 2D hexagonal MCA against its identities and closed forms
// (docs/formulation.md 6.3-6.6, docs/validation.md 4): lattice identities, the affine patch,
// plane-strain Poisson ratio with and without the many-body term, precursor and shear wave speeds
// along two lattice orientations, the HEL and the two-wave structure, and a bar that breaks where
// the fracture criterion says.
#include "mca/SceneBuilder.hpp"
#include "mca/SceneIO.hpp"

#include <Eigen/Dense>
#include <QtTest>

#include <cmath>

using namespace mca;

namespace {

constexpr double kD = 0.5e-3;

SceneDesc specimen(double width, double height, double velocity, double orientation,
                   CompressionDesc::Loading loading = CompressionDesc::Loading::Normal) {
    SceneDesc s;
    s.name = "test-specimen";
    s.type = SceneType::Compression;
    s.materials["steel-4340"] = materialPresets().at("steel-4340");
    s.compression.width = width;
    s.compression.height = height;
    s.compression.material = "steel-4340";
    s.compression.velocity = velocity;
    s.compression.loading = loading;
    s.compression.orientation = orientation;
    s.solver.automatonSize = kD;
    s.solver.endTime = 1.0;
    s.solver.plasticity = false;
    s.solver.fracture = false;
    return s;
}

struct Moduli {
    double K, G, lambda, rho;
};

Moduli moduli(const MaterialDesc& m) {
    const double K = m.bulkModulus(), G = m.shearModulus;
    return {K, G, K - 2.0 * G / 3.0, m.density};
}

bool interior(const Simulation& sim, std::size_t k) {
    return sim.automata.linked0[k] == 6 && sim.automata.boundary[k] == Boundary::Free;
}

// Puts the specimen into the affine state x = (I + e) x0 in one drift and runs the stages of one
// step up to the homogenised stress (no forces were acting before: a pure kinematic check).
void applyAffine(Simulation& sim, double exx, double eyy, double exy) {
    auto& a = sim.automata;
    const double dt = sim.dt();
    for (std::size_t k = 0; k < a.size(); ++k) {
        a.vx[k] = (exx * a.x0[k] + exy * a.y0[k]) / dt;
        a.vy[k] = (exy * a.x0[k] + eyy * a.y0[k]) / dt;
    }
    sim.config.periodicWidth = 0.0; // affine fields are not periodic; interior automata only
    sim.stageHalfKickDrift2D();
    sim.stagePairKinematics2D();
    sim.stageAutomatonVolume();
    sim.stagePairTrialStress();
    sim.homogeniseStress();
}

// The in-plane stress tensor of automaton k recomputed from its pairs' state, independently of the
// solver's homogenisation: sigma = (1/Omega0) sum over its linked pairs of S q0 (sigma_side n(x)n +
// tau_side sym(n(x)t)), with the side's full central stress sigma_m + s + hg (the lattice identity
// of docs/formulation.md 6.5 makes sum S q0 n(x)n = Omega0 I for an interior automaton, so the mean
// stress enters as sigma_m I).
Eigen::Matrix2d stressFromPairs(const Simulation& sim, std::size_t k) {
    const auto& a = sim.automata;
    const auto& p = sim.pairs;
    Eigen::Matrix2d sigma = Eigen::Matrix2d::Zero();
    for (std::size_t q = 0; q < p.size(); ++q) {
        if (p.state[q] != PairState::Linked || !p.active[q]) continue;
        const bool sideJ = static_cast<std::size_t>(p.j[q]) == k;
        if (!sideJ && static_cast<std::size_t>(p.i[q]) != k) continue;
        const Eigen::Vector2d n(p.nx[q], p.ny[q]), t(-p.ny[q], p.nx[q]);
        const double central = a.sigmaM[k] + (sideJ ? p.sJ[q] + p.hgJ[q] : p.sI[q] + p.hgI[q]);
        const double tau = sideJ ? p.tauJ[q] : p.tauI[q];
        const double weight = p.area[q] * (sideJ ? p.q0j[q] : p.q0i[q]) / a.volume0[k];
        sigma += weight * (central * n * n.transpose() + tau * 0.5 * (n * t.transpose() + t * n.transpose()));
    }
    return sigma;
}

// The Cauchy stress of automaton k recomputed from the forces its pairs apply and their current
// geometry alone: sigma = (1/Omega) sum_j sym((q_j n_j) (x) F_j) over its pairs that carry force,
// F_j the pair force on k and q_j n_j the arm from k's centre to the contact point, Omega =
// Omega0 J. Plane strain: sigma_zz = 3 sigma_m - sigma_xx - sigma_yy (the mean stress is the
// automaton's volume response). Returns the von Mises stress.
double vonMisesFromForces(const Simulation& sim, std::size_t k, double jac, Eigen::Matrix2d* out = nullptr) {
    const auto& a = sim.automata;
    const auto& p = sim.pairs;
    Eigen::Matrix2d sigma = Eigen::Matrix2d::Zero();
    for (std::size_t q = 0; q < p.size(); ++q) {
        if (!p.active[q]) continue;
        const bool sideJ = static_cast<std::size_t>(p.j[q]) == k;
        if (!sideJ && static_cast<std::size_t>(p.i[q]) != k) continue;
        // Pair force on i is (fx, fy), along +n from i to j in tension; the arm of i points along
        // +n, that of j along -n; the force on j is the opposite.
        const Eigen::Vector2d n(p.nx[q], p.ny[q]);
        const Eigen::Vector2d arm = sideJ ? Eigen::Vector2d(-p.qj[q] * n) : Eigen::Vector2d(p.qi[q] * n);
        const Eigen::Vector2d f = sideJ ? Eigen::Vector2d(-p.fx[q], -p.fy[q]) : Eigen::Vector2d(p.fx[q], p.fy[q]);
        const Eigen::Matrix2d rf = arm * f.transpose();
        sigma += 0.5 * (rf + rf.transpose());
    }
    sigma /= a.volume0[k] * jac;
    if (out) *out = sigma;
    const double szz = 3.0 * a.sigmaM[k] - sigma(0, 0) - sigma(1, 1);
    const double m = (sigma(0, 0) + sigma(1, 1) + szz) / 3.0;
    const double dxx = sigma(0, 0) - m, dyy = sigma(1, 1) - m, dzz = szz - m;
    return std::sqrt(1.5 * (dxx * dxx + dyy * dyy + dzz * dzz + 2.0 * sigma(0, 1) * sigma(0, 1)));
}

// The von Mises stress of automaton k from its own sides in the current geometry: sigma = sum_j
// (S q_j / Omega) (sigma_j n(x)n + tau_j sym(n(x)t)) over its linked pairs, sigma_j = sigma_m + s_j
// + h_j, Omega = Omega0 (1 + eps_v); sigma_zz = 3 sigma_m - sigma_xx - sigma_yy. For an interior
// automaton (sum S q0 n0(x)n0 = Omega0 I in the reference state) this is what its sides transmit.
double vonMisesFromSides(const Simulation& sim, std::size_t k) {
    const auto& a = sim.automata;
    const auto& p = sim.pairs;
    Eigen::Matrix2d sigma = Eigen::Matrix2d::Zero();
    for (std::size_t q = 0; q < p.size(); ++q) {
        if (p.state[q] != PairState::Linked || !p.active[q]) continue;
        const bool sideJ = static_cast<std::size_t>(p.j[q]) == k;
        if (!sideJ && static_cast<std::size_t>(p.i[q]) != k) continue;
        const Eigen::Vector2d n(p.nx[q], p.ny[q]), t(-p.ny[q], p.nx[q]);
        const double central = a.sigmaM[k] + (sideJ ? p.sJ[q] + p.hgJ[q] : p.sI[q] + p.hgI[q]);
        const double tau = sideJ ? p.tauJ[q] : p.tauI[q];
        const double w = p.area[q] * (sideJ ? p.qj[q] : p.qi[q]) / (a.volume0[k] * (1.0 + a.epsV[k]));
        sigma += w * (central * n * n.transpose() + tau * 0.5 * (n * t.transpose() + t * n.transpose()));
    }
    const double szz = 3.0 * a.sigmaM[k] - sigma(0, 0) - sigma(1, 1);
    const double m = a.sigmaM[k];
    const double dxx = sigma(0, 0) - m, dyy = sigma(1, 1) - m, dzz = szz - m;
    return std::sqrt(1.5 * (dxx * dxx + dyy * dyy + dzz * dzz + 2.0 * sigma(0, 1) * sigma(0, 1)));
}

// The state behind a steady elastic-plastic shock in uniaxial strain driven at u (docs/formulation.md
// 6.4): the elastic precursor at c_L carries HEL = Y (K + 4G/3)/(2G), then the plastic wave brings
// the material to sigma_yy = f(eps) - 2Y/3 with (sigma_2 - sigma_1)(eps_2 - eps_1) = rho0 (u - u_1)^2
// (Rankine-Hugoniot across it), f the shock adiabat K eps/(1 + b eps)^2.
struct PlasticShock {
    double pressure, sigmaYY, eps;
};
PlasticShock rankineHugoniot(const MaterialDesc& m, double u) {
    const double K = m.bulkModulus(), G = m.shearModulus, Y = m.yieldStress, rho = m.density;
    const double cl = std::sqrt((K + 4.0 * G / 3.0) / rho);
    const double hel = Y * (K + 4.0 * G / 3.0) / (2.0 * G), u1 = hel / (rho * cl), e1 = -u1 / cl;
    auto f = [&](double e) { return K * e / ((1.0 + m.b * e) * (1.0 + m.b * e)); };
    auto g = [&](double e) { return (f(e) - 2.0 * Y / 3.0 + hel) * (e - e1) - rho * (u - u1) * (u - u1); };
    double lo = -0.5, hi = e1 - 1e-12;
    for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (lo + hi);
        (g(mid) > 0.0 ? lo : hi) = mid;
    }
    const double e2 = 0.5 * (lo + hi);
    return {-f(e2), -(f(e2) - 2.0 * Y / 3.0), e2};
}

// First time each automaton's velocity component reaches `level` (linear interpolation), or NaN.
struct Arrivals {
    std::vector<double> t;
    std::vector<double> prev;
};

// Least-squares slope of y against t over automata with y in [y0, y1].
double frontSpeed(const Simulation& sim, const Arrivals& arr, double ya, double yb) {
    double st = 0, sy = 0, stt = 0, sty = 0, n = 0;
    for (std::size_t k = 0; k < arr.t.size(); ++k) {
        const double y = sim.automata.y0[k];
        if (y < ya || y > yb || !std::isfinite(arr.t[k])) continue;
        st += arr.t[k];
        sy += y;
        stt += arr.t[k] * arr.t[k];
        sty += arr.t[k] * y;
        n += 1;
    }
    return -(n * sty - st * sy) / (n * stt - st * st); // the front runs towards -y
}

// Runs until `tEnd`, recording when |v . dir| first reaches `level` at each automaton.
Arrivals runArrivals(Simulation& sim, double tEnd, double level, bool alongX) {
    Arrivals arr{std::vector<double>(sim.automata.size(), NAN),
                 std::vector<double>(sim.automata.size(), 0.0)};
    double tPrev = sim.time();
    while (sim.time() < tEnd && !sim.stopped()) {
        sim.step();
        const auto& v = alongX ? sim.automata.vx : sim.automata.vy;
        for (std::size_t k = 0; k < v.size(); ++k) {
            const double x = std::abs(v[k]);
            if (std::isnan(arr.t[k]) && x >= level) {
                const double f = x > arr.prev[k] ? (level - arr.prev[k]) / (x - arr.prev[k]) : 1.0;
                arr.t[k] = tPrev + std::clamp(f, 0.0, 1.0) * (sim.time() - tPrev);
            }
            arr.prev[k] = x;
        }
        tPrev = sim.time();
    }
    return arr;
}

} // namespace

class tst_Lattice2D : public QObject {
    Q_OBJECT

private slots:
    void latticeIdentities_data();
    void latticeIdentities();
    void affinePatchIsHooke_data();
    void affinePatchIsHooke();
    void poissonRatioWithAndWithoutManyBody();
    void elasticWaveSpeeds_data();
    void elasticWaveSpeeds();
    void helAndTwoWaves();
    void plasticShockRankineHugoniot_data();
    void plasticShockRankineHugoniot();
    void barBreaksAtTheCriterion();
    void exactReferenceIsForceFreeAndTheStepLocal();
};

void tst_Lattice2D::latticeIdentities_data() {
    QTest::addColumn<double>("orientation");
    QTest::newRow("0 deg") << 0.0;
    QTest::newRow("30 deg") << 30.0;
    QTest::newRow("17 deg (rotated lattice, constrained)") << 17.0;
}

// docs/formulation.md 6.5: for an interior automaton sum_j S q0 n(x)n = Omega0 I and sum_j S
// q0 = 2 Omega0.
void tst_Lattice2D::latticeIdentities() {
    QFETCH(double, orientation);
    SceneDesc s = specimen(6e-3, 6e-3, 0.0, orientation);
    if (orientation != 0.0 && orientation != 30.0) s.compression.sides = CompressionDesc::Sides::Constrained;
    const auto sim = buildSimulation(s);
    const auto& a = sim->automata;
    const auto& p = sim->pairs;
    std::vector<double> xx(a.size()), yy(a.size()), xy(a.size()), sum(a.size());
    for (std::size_t k = 0; k < p.size(); ++k) {
        for (const std::int32_t id : {p.i[k], p.j[k]}) {
            const double w = p.area[k] * 0.5 * kD;
            xx[id] += w * p.nx[k] * p.nx[k];
            yy[id] += w * p.ny[k] * p.ny[k];
            xy[id] += w * p.nx[k] * p.ny[k];
            sum[id] += w;
        }
    }
    int checked = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        if (!interior(*sim, k)) continue;
        ++checked;
        const double om = a.volume0[k];
        QVERIFY(std::abs(xx[k] / om - 1.0) < 1e-12 && std::abs(yy[k] / om - 1.0) < 1e-12);
        QVERIFY(std::abs(xy[k] / om) < 1e-12);
        QVERIFY(std::abs(sum[k] / om - 2.0) < 1e-12);
        QVERIFY(std::abs(a.mass[k] / (a.volume0[k] * 7810.0) - 1.0) < 1e-12);
    }
    QVERIFY(checked > 20);
}

void tst_Lattice2D::affinePatchIsHooke_data() {
    QTest::addColumn<double>("exx");
    QTest::addColumn<double>("eyy");
    QTest::addColumn<double>("exy");
    QTest::newRow("uniaxial x") << 1e-5 << 0.0 << 0.0;
    QTest::newRow("pure shear") << 0.0 << 0.0 << 1e-5;
    QTest::newRow("arbitrary") << 1.3e-5 << -0.7e-5 << 0.4e-5;
    QTest::newRow("hydrostatic") << -1e-5 << -1e-5 << 0.0;
}

// docs/formulation.md 6.6: for an affine strain e the homogenised stress of an interior automaton
// is sigma = 2G e + lambda tr(e) I in plane, sigma_zz = lambda tr(e), and sigma_m = K eps_v with
// eps_v = tr(e): the split, the many-body term and the stress assembly together.
void tst_Lattice2D::affinePatchIsHooke() {
    QFETCH(double, exx);
    QFETCH(double, eyy);
    QFETCH(double, exy);
    SceneDesc s = specimen(8e-3, 8e-3, 0.0, 0.0);
    s.compression.sides = CompressionDesc::Sides::Constrained;
    s.solver.response = ResponseLaw::Linear;
    s.solver.viscosity = {0.0, 0.0, 0.0};
    auto sim = buildSimulation(s);
    applyAffine(*sim, exx, eyy, exy);
    const Moduli m = moduli(s.materials.at("steel-4340"));
    const double tr = exx + eyy;
    const double scale = 2 * m.G * 1e-5 + m.lambda * 1e-5;
    // Hooke's law in plane strain for the strain e: sigma = 2G e + lambda tr(e) I, sigma_zz = lambda tr(e).
    Eigen::Matrix2d e;
    e << exx, exy, exy, eyy;
    const Eigen::Matrix2d hooke = 2 * m.G * e + m.lambda * tr * Eigen::Matrix2d::Identity();
    int checked = 0;
    for (std::size_t k = 0; k < sim->automata.size(); ++k) {
        if (!interior(*sim, k)) continue;
        const auto& a = sim->automata;
        // Second-order terms of the finite (1e-5) strain are ~1e-5 of the stress.
        QVERIFY(std::abs(a.epsV[k] - tr) < 1e-9);
        // The solver's homogenised stress (sigma_m I + its deviator) and the one recomputed from
        // the pairs, each against Hooke.
        Eigen::Matrix2d solver;
        solver << a.sigmaM[k] + a.dxx[k], a.dxy[k], a.dxy[k], a.sigmaM[k] + a.dyy[k];
        const Eigen::Matrix2d pairs = stressFromPairs(*sim, k);
        for (const auto& [what, got] : {std::pair{"homogenised", solver}, std::pair{"from the pairs", pairs}}) {
            const double miss = (got - hooke).cwiseAbs().maxCoeff();
            QVERIFY2(miss < 1e-4 * scale, qPrintable(QString("automaton %1, %2 stress (%3, %4, %5) expected "
                                                             "(%6, %7, %8)").arg(k).arg(what)
                                                         .arg(got(0, 0)).arg(got(1, 1)).arg(got(0, 1))
                                                         .arg(hooke(0, 0)).arg(hooke(1, 1)).arg(hooke(0, 1))));
        }
        const double szz = a.sigmaM[k] - (a.dxx[k] + a.dyy[k]);
        QVERIFY(std::abs(szz - m.lambda * tr) < 1e-4 * scale);
        QVERIFY(std::abs(a.sigmaM[k] - m.K * tr) < 1e-4 * scale);
        ++checked;
    }
    QVERIFY(checked > 50);
}

// docs/formulation.md 6.5: the pair springs alone (many-body term off) give plane-strain nu = 0;
// with the term on, nu is the input nu = (3K - 2G)/(2(3K + G)) within 1 %. Measured from the
// stresses of a uniaxial strain e_xx: sigma_yy / sigma_xx = nu / (1 - nu).
void tst_Lattice2D::poissonRatioWithAndWithoutManyBody() {
    for (const bool manyBody : {false, true}) {
        SceneDesc s = specimen(8e-3, 8e-3, 0.0, 0.0);
        s.compression.sides = CompressionDesc::Sides::Constrained;
        s.solver.response = ResponseLaw::Linear;
        s.solver.viscosity = {0.0, 0.0, 0.0};
        s.solver.manyBody = manyBody;
        auto sim = buildSimulation(s);
        applyAffine(*sim, 1e-5, 0.0, 0.0);
        double ratio = 0.0;
        int n = 0;
        for (std::size_t k = 0; k < sim->automata.size(); ++k) {
            if (!interior(*sim, k)) continue;
            const auto& a = sim->automata;
            const double sm = manyBody ? a.sigmaM[k] : 0.0;
            ratio += (sm + a.dyy[k]) / (sm + a.dxx[k]);
            ++n;
        }
        ratio /= n;
        const double nu = ratio / (1.0 + ratio);
        const Moduli m = moduli(s.materials.at("steel-4340"));
        const double input = (3 * m.K - 2 * m.G) / (2 * (3 * m.K + m.G));
        if (!manyBody) QVERIFY2(std::abs(nu) < 1e-6, qPrintable(QString::number(nu)));
        else QVERIFY2(std::abs(nu / input - 1.0) < 0.01, qPrintable(QString("nu %1, input %2").arg(nu).arg(input)));
    }
}

void tst_Lattice2D::elasticWaveSpeeds_data() {
    QTest::addColumn<double>("orientation");
    QTest::addColumn<bool>("shear");
    QTest::newRow("c_L, 0 deg") << 0.0 << false;
    QTest::newRow("c_L, 30 deg") << 30.0 << false;
    QTest::newRow("c_s, 0 deg") << 0.0 << true;
    QTest::newRow("c_s, 30 deg") << 30.0 << true;
}

// docs/validation.md 4: precursor speed c_L = sqrt((K + 4G/3)/rho0) and shear speed
// c_s = sqrt(G/rho0) from arrival times (|v| reaching u/2) along a periodic strip, within 2 %, for
// both lattice orientations.
void tst_Lattice2D::elasticWaveSpeeds() {
    QFETCH(double, orientation);
    QFETCH(bool, shear);
    const double u = 10.0, height = 40e-3;
    SceneDesc s = specimen(3e-3, height, u, orientation,
                           shear ? CompressionDesc::Loading::Shear : CompressionDesc::Loading::Normal);
    if (qEnvironmentVariableIsSet("ZETA")) s.solver.viscosity.shear = qEnvironmentVariable("ZETA").toDouble();
    auto sim = buildSimulation(s);
    const Moduli m = moduli(s.materials.at("steel-4340"));
    const double expected = shear ? std::sqrt(m.G / m.rho)
                                  : std::sqrt((m.K + 4.0 * m.G / 3.0) / m.rho);
    const double tEnd = 0.8 * height / expected;
    const Arrivals arr = runArrivals(*sim, tEnd, 0.5 * u, shear);
    QVERIFY2(!sim->stopped(), sim->stopped() ? sim->instability()->message().c_str() : "");
    qInfo("steps %lld, dt %g, speeds over [0.45,0.65] %g, [0.65,0.85] %g", (long long)sim->steps(), sim->dt(),
          frontSpeed(*sim, arr, 0.45 * height, 0.65 * height), frontSpeed(*sim, arr, 0.65 * height, 0.85 * height));
    const double speed = frontSpeed(*sim, arr, 0.45 * height, 0.85 * height);
    QVERIFY2(std::abs(speed / expected - 1.0) < 0.02,
             qPrintable(QString("measured %1 m/s, expected %2 m/s").arg(speed).arg(expected)));
}

// docs/validation.md 4: 4340 with Y = 0.792 GPa: the precursor carries sigma_yy = HEL =
// Y (K + 4G/3)/(2G) = 1.34 GPa (within 5 %), runs at c_L, and the plastic wave behind it is slower;
// every automaton that yielded sits on the yield surface.
void tst_Lattice2D::helAndTwoWaves() {
    const double u = 150.0, height = 80e-3;
    SceneDesc s = specimen(3e-3, height, u, 0.0);
    s.materials.at("steel-4340").yieldStress = 0.792e9;
    s.solver.plasticity = true;
    s.solver.response = ResponseLaw::Linear; // the closed form is for a linear elastic response
    auto sim = buildSimulation(s);
    const Moduli m = moduli(s.materials.at("steel-4340"));
    const double cl = std::sqrt((m.K + 4.0 * m.G / 3.0) / m.rho);
    const double hel = 0.792e9 * (m.K + 4.0 * m.G / 3.0) / (2.0 * m.G);
    QVERIFY(std::abs(hel / 1.34e9 - 1.0) < 0.01);
    const double uHel = hel / (m.rho * cl);
    const double tEnd = 0.75 * height / cl;
    const Arrivals elastic = runArrivals(*sim, tEnd, 0.5 * uHel, false);
    QVERIFY2(!sim->stopped(), sim->stopped() ? sim->instability()->message().c_str() : "");
    const auto& a = sim->automata;
    double sum = 0.0;
    int n = 0, yielded = 0;
    const double vMid = 0.5 * (uHel + u);
    double slowestPlastic = 1e300;
    for (std::size_t k = 0; k < a.size(); ++k) {
        if (!interior(*sim, k)) continue;
        if (a.returnFactor[k] < 1.0) {
            ++yielded;
            // On the yield surface, from its sides' state (not the solver's own value).
            const double vm = vonMisesFromSides(*sim, k);
            QVERIFY2(std::abs(vm / 0.792e9 - 1.0) < 1e-6,
                     qPrintable(QString("a yielded automaton is off the yield surface: %1 Pa").arg(vm)));
        }
        if (std::abs(a.vy[k]) >= vMid) slowestPlastic = std::min(slowestPlastic, a.y0[k]);
        // The precursor's plateau: passed by the elastic front, moving at about u_HEL (the
        // selection uses the velocity; the stress it reports is measured).
        if (std::isfinite(elastic.t[k]) && elastic.t[k] < sim->time() - 6.0 * kD / cl &&
            std::abs(a.vy[k]) < 1.1 * uHel && std::abs(a.vy[k]) > 0.9 * uHel) {
            sum += -(a.sigmaM[k] + a.dyy[k]);
            ++n;
        }
    }
    QVERIFY(yielded > 0);
    QVERIFY2(n > 10, qPrintable(QString::number(n)));
    const double precursor = sum / n;
    qInfo("precursor sigma_yy %.4g Pa over %d automata, HEL %.4g Pa", precursor, n, hel);
    QVERIFY2(std::abs(precursor / hel - 1.0) < 0.05,
             qPrintable(QString("precursor %1 Pa, HEL %2 Pa").arg(precursor).arg(hel)));
    // The precursor front is at height - c_L t; the plastic front (v >= vMid) lags well behind.
    const double precursorSpeed = frontSpeed(*sim, elastic, 0.45 * height, 0.8 * height);
    QVERIFY(std::abs(precursorSpeed / cl - 1.0) < 0.02);
    const double plasticTravel = height - slowestPlastic;
    QVERIFY2(plasticTravel < 0.85 * cl * sim->time(),
             qPrintable(QString("plastic front travelled %1 m, precursor %2 m").arg(plasticTravel).arg(cl * sim->time())));
    QVERIFY(plasticTravel > 0.3 * cl * sim->time());
}

// docs/validation.md 4 (issue 15): behind a steady plastic shock the material is on the yield
// surface, at the Rankine-Hugoniot state with strength. A periodic strip of the shock adiabat is
// driven at u; behind the plastic front (material at u within 0.2 %, away from the piston) the
// pressure must be within 1 % of the closed form, the von Mises stress recomputed from the pairs'
// forces within 5 % of Y, and the stress on the driven layer within 1 % of sigma_yy.
void tst_Lattice2D::plasticShockRankineHugoniot_data() {
    QTest::addColumn<QString>("material");
    QTest::addColumn<double>("yield");
    QTest::addColumn<double>("velocity");
    QTest::addColumn<double>("endTime");
    QTest::newRow("4340 at 500 m/s") << "steel-4340" << 0.792e9 << 500.0 << 8e-6;
    QTest::newRow("tungsten alloy at 300 m/s") << "tungsten-heavy-alloy" << 1.5e9 << 300.0 << 9e-6;
}

void tst_Lattice2D::plasticShockRankineHugoniot() {
    QFETCH(QString, material);
    QFETCH(double, yield);
    QFETCH(double, velocity);
    QFETCH(double, endTime);
    const double height = 50e-3;
    SceneDesc s = specimen(5e-3, height, velocity, 0.0);
    const std::string name = material.toStdString();
    s.materials.clear();
    s.materials[name] = materialPresets().at(name);
    s.materials.at(name).yieldStress = yield;
    s.compression.material = name;
    s.compression.sides = CompressionDesc::Sides::Periodic;
    s.solver.plasticity = true;
    s.solver.endTime = endTime;
    auto sim = buildSimulation(s);
    while (sim->time() < endTime && !sim->stopped()) sim->step();
    QVERIFY(!sim->stopped());
    const PlasticShock rh = rankineHugoniot(s.materials.at(name), velocity);
    const auto& a = sim->automata;
    double top = -1e300;
    for (std::size_t k = 0; k < a.size(); ++k)
        if (a.boundary[k] == Boundary::Driven) top = std::max(top, a.y[k]);
    // J of the shocked material from positions: the strain of the column behind the front.
    double p = 0.0, vm = 0.0, vmMin = 1e300, vmMax = 0.0, sideMin = 1e300, sideMax = 0.0;
    int n = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        if (!interior(*sim, k) || a.y[k] > top - 3e-3) continue;
        if (std::abs(-a.vy[k] / velocity - 1.0) > 2e-3) continue;
        const double jac = 1.0 + rh.eps; // uniaxial strain: J = 1 + eps_yy behind the shock
        const double v = vonMisesFromForces(*sim, k, jac);
        const double own = vonMisesFromSides(*sim, k);
        sideMin = std::min(sideMin, own);
        sideMax = std::max(sideMax, own);
        p += -a.sigmaM[k];
        vm += v;
        vmMin = std::min(vmMin, v);
        vmMax = std::max(vmMax, v);
        ++n;
    }
    QVERIFY2(n > 100, qPrintable(QString("%1 automata behind the front").arg(n)));
    p /= n;
    vm /= n;
    double force = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k)
        if (a.boundary[k] == Boundary::Driven) force += a.fy[k];
    const double driven = force / sim->config.periodicWidth;
    qInfo("%d automata: pressure %.4g Pa (RH %.4g), von Mises %.4g Pa (%.4g-%.4g; Y %.4g), "
          "driven-end stress %.4g Pa (RH sigma_yy %.4g)",
          n, p, rh.pressure, vm, vmMin, vmMax, yield, driven, rh.sigmaYY);
    QVERIFY2(std::abs(p / rh.pressure - 1.0) < 0.01,
             qPrintable(QString("pressure %1 Pa, Rankine-Hugoniot %2 Pa").arg(p).arg(rh.pressure)));
    qInfo("von Mises from each automaton's own sides %.4g-%.4g Pa", sideMin, sideMax);
    // Each pair force is the mean of its two sides, so a single automaton's virial mixes its
    // neighbours' states: the region's mean is compared with Y, each automaton's own sides with
    // Y likewise.
    QVERIFY2(std::abs(vm / yield - 1.0) < 0.05,
             qPrintable(QString("von Mises from the forces %1 Pa, Y %2 Pa").arg(vm).arg(yield)));
    QVERIFY2(std::abs(sideMin / yield - 1.0) < 0.05 && std::abs(sideMax / yield - 1.0) < 0.05,
             qPrintable(QString("von Mises from the sides %1-%2 Pa, Y %3 Pa").arg(sideMin).arg(sideMax).arg(yield)));
    QVERIFY2(std::abs(driven / rh.sigmaYY - 1.0) < 0.01,
             qPrintable(QString("driven-end stress %1 Pa, sigma_yy %2 Pa").arg(driven).arg(rh.sigmaYY)));
}

// docs/formulation.md 3.2 (a): a strip is pulled slowly (each wave round trip adds 1/40 of the
// failure stress), so the stress is nearly uniform uniaxial strain when the first pair breaks. A
// pair at angle n carries n.sigma.n with sigma_xx = lambda/(lambda + 2G) sigma_yy; the 60-degree
// pairs carry the most, so the strip must break when sigma_yy = sigma_t / (0.75 + 0.25
// lambda/(lambda + 2G)). The mean sigma_yy at the first break is compared with that, within 5 %.
void tst_Lattice2D::barBreaksAtTheCriterion() {
    const double height = 20e-3, st = 1.0e9;
    SceneDesc s = specimen(3e-3, height, 0.0, 0.0);
    MaterialDesc& mat = s.materials.at("steel-4340");
    mat.tensileStrength = st;
    s.solver.fracture = true;
    s.solver.response = ResponseLaw::Linear;
    const Moduli m = moduli(mat);
    const double cl = std::sqrt((m.K + 4.0 * m.G / 3.0) / m.rho);
    const double k = m.lambda / (m.lambda + 2 * m.G);
    const double expected = st / (0.75 + 0.25 * k);
    const double u = expected / 40.0 / (2.0 * m.rho * cl);
    s.compression.velocity = -u; // pulls the top upwards
    auto sim = buildSimulation(s);
    const double tEnd = 120.0 * height / cl;
    while (sim->time() < tEnd && !sim->stopped() && sim->brokenPairs() == 0) sim->step();
    QVERIFY2(sim->brokenPairs() > 0, "the strip never broke");
    sim->homogeniseStress();
    double sum = 0.0;
    int n = 0;
    const auto& a = sim->automata;
    for (std::size_t q = 0; q < a.size(); ++q) {
        if (!interior(*sim, q)) continue;
        sum += a.sigmaM[q] + a.dyy[q];
        ++n;
    }
    const double atBreak = sum / n;
    qInfo("mean sigma_yy at the first break %.4g Pa, criterion %.4g Pa (%d automata)", atBreak, expected, n);
    QVERIFY2(std::abs(atBreak / expected - 1.0) < 0.05,
             qPrintable(QString("broke at sigma_yy = %1 Pa, criterion says %2 Pa").arg(atBreak).arg(expected)));
    // Every broken pair is one of the most loaded (60 and 120 degree) pairs.
    for (std::size_t q = 0; q < sim->pairs.size(); ++q)
        if (sim->pairs.state[q] == PairState::Unlinked) QVERIFY(std::abs(sim->pairs.ny[q]) > 0.8);
}


// Simulation::takeLatticeReference: with r0 taken from the built positions (periodic centres put
// inside the period) every automaton not driven starts with exactly zero force and strain. A driven
// top then disturbs the specimen row by row: a step reads each neighbour's neighbours (the volume
// gather, then the pair stresses), so an exactly undisturbed region loses at most two rows per step.
// A global coupling (a sum over all automata feeding back, a seam pair with a round-off strain)
// would disturb rows far away at once.
void tst_Lattice2D::exactReferenceIsForceFreeAndTheStepLocal() {
    SceneDesc s = specimen(5e-3, 20e-3, 100.0, 0.0);
    s.compression.sides = CompressionDesc::Sides::Periodic;
    s.solver.plasticity = true;
    auto sim = buildSimulation(s);
    sim->takeLatticeReference();
    sim->initialise();
    const Automata& a = sim->automata;
    double top = -1.0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        if (a.boundary[k] == Boundary::Driven) {
            top = std::max(top, a.y0[k]);
            continue;
        }
        QVERIFY2(a.fx[k] == 0.0 && a.fy[k] == 0.0 && a.torque[k] == 0.0 && a.epsV[k] == 0.0,
                 qPrintable(QString("automaton %1: force (%2, %3), eps_v %4 at t = 0")
                                .arg(k).arg(a.fx[k]).arg(a.fy[k]).arg(a.epsV[k])));
    }
    QVERIFY(top > 0.0);
    const double row = 0.5 * std::sqrt(3.0) * kD;
    for (int n = 1; n <= 10; ++n) {
        sim->step();
        double lowest = top;
        for (std::size_t k = 0; k < a.size(); ++k) {
            const bool disturbed = a.vx[k] != 0.0 || a.vy[k] != 0.0 || a.omega[k] != 0.0 ||
                                   a.fx[k] != 0.0 || a.fy[k] != 0.0 || a.torque[k] != 0.0 ||
                                   a.x[k] != a.x0[k] || a.y[k] != a.y0[k] || a.epsV[k] != 0.0;
            if (disturbed) lowest = std::min(lowest, a.y0[k]);
        }
        const double rows = (top - lowest) / row;
        QVERIFY2(rows < 2.0 * n + 1e-6,
                 qPrintable(QString("after %1 steps a row %2 below the driven one is disturbed").arg(n).arg(rows)));
        QVERIFY2(rows > 0.5, qPrintable(QString("after %1 steps nothing below the driven row moved").arg(n)));
    }
}
QTEST_APPLESS_MAIN(tst_Lattice2D)
#include "tst_Lattice2D.moc"

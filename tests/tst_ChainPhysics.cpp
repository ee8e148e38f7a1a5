// tst_ChainPhysics: the 1D chain against its closed forms (docs/formulation.md 6.1-6.2,
// docs/validation.md 2-3).
//
// Every number checked here is measured from the simulated field by ChainProbe (arrival times along
// the chain, the force at the driven end), never taken from the formula it is compared with.
#include "mca/ChainProbe.hpp"
#include "mca/Run.hpp"
#include "mca/SceneBuilder.hpp"
#include "mca/SceneIO.hpp"

#include <QtTest>

#include <cmath>

using namespace mca;

namespace {

SceneDesc chainScene(const std::string& preset, ResponseLaw law, double u, int n, double d,
                     double endTime) {
    SceneDesc s;
    s.name = "test-chain";
    s.type = SceneType::Chain;
    s.materials[preset] = materialPresets().at(preset);
    s.chain.automata = n;
    s.chain.material = preset;
    s.chain.drivenVelocity = u;
    s.solver.response = law;
    s.solver.automatonSize = d;
    s.solver.endTime = endTime;
    s.output.historyInterval = 1.0; // no files are written here anyway
    return s;
}

double num(const nlohmann::json& j, const char* key) {
    return j.at(key).is_number() ? j.at(key).get<double>() : NAN;
}

} // namespace

class tst_ChainPhysics : public QObject {
    Q_OBJECT

private slots:
    void responseLawClosedForms_data();
    void responseLawClosedForms();
    void linearStaircase_data();
    void linearStaircase();
    void hugoniotShock_data();
    void hugoniotShock();
    void reflectionMatchesRankineHugoniot();
    void energyConservedForWeakPulse();
    void timeStepFollowsStiffening();
    void cappedBranchEnteredAndWarned();
    void stageListHasOnlyWhatTheChainNeeds();
    void volumeCollapseStopsCleanly();
    void energyBlowUpStopsCleanly();
};

void tst_ChainPhysics::responseLawClosedForms_data() {
    QTest::addColumn<QString>("preset");
    for (const char* p : {"steel", "steel-4340", "tungsten-heavy-alloy"}) QTest::newRow(p) << p;
}

// f at a Hugoniot state is -rho0 D U exactly (seed eq 5-6); K' is df/deps; W' = f; the capped
// branch starts where K' = 30 K and continues f with C1 continuity; tension is linear.
void tst_ChainPhysics::responseLawClosedForms() {
    QFETCH(QString, preset);
    const MaterialDesc& m = materialPresets().at(preset.toStdString());
    const double K = m.bulkModulus();
    const VolumeResponse r = VolumeResponse::shockAdiabat(K, m.b, 30.0);
    for (double u : {10.0, 100.0, 500.0, 1000.0}) {
        const double D = m.c0 + m.b * u;
        QVERIFY(std::abs(r.stress(-u / D) / (-m.density * D * u) - 1.0) < 1e-12);
    }
    for (double e : {-0.6, -0.3, -0.1, -0.01, 0.0, 0.02, 0.2}) {
        if (std::abs(e - r.epsCap) < 1e-3) continue;
        const double h = 1e-7;
        const double dfde = (r.stress(e + h) - r.stress(e - h)) / (2 * h);
        QVERIFY2(std::abs(dfde / r.tangent(e) - 1.0) < 1e-6, qPrintable(QString::number(e)));
        const double dwde = (r.energy(e + h) - r.energy(e - h)) / (2 * h);
        QVERIFY(std::abs(dwde - r.stress(e)) < 1e-6 * std::abs(K));
    }
    QCOMPARE(r.stress(0.01), K * 0.01);
    QVERIFY(std::abs(r.tangent(r.epsCap + 1e-12) / (30.0 * K) - 1.0) < 1e-6);
    QVERIFY(std::abs(m.b * r.epsCap + 0.62) < 0.01); // docs/formulation.md: b eps ~ -0.62
    QVERIFY(std::abs(r.stress(r.epsCap - 1e-9) - r.stress(r.epsCap + 1e-9)) < 1e-6 * K);
    QVERIFY(std::abs(r.energy(r.epsCap - 1e-9) - r.energy(r.epsCap + 1e-9)) < 1e-8 * K);
    double prev = r.stress(-0.99);
    for (double e = -0.98; e < 0.5; e += 0.01) {
        QVERIFY(r.stress(e) > prev);
        prev = r.stress(e);
    }
    QVERIFY(r.capped(r.epsCap - 0.01) && !r.capped(r.epsCap + 0.01));
}

void tst_ChainPhysics::linearStaircase_data() {
    QTest::addColumn<double>("u");
    QTest::newRow("u=1") << 1.0;
    QTest::newRow("u=100") << 100.0;
    QTest::newRow("u=500") << 500.0;
}

// docs/validation.md 2: |sigma| = (2n+1) rho0 c u, every plateau within 2 %, and the stair period
// equal to the round trip 2 (N-1) d / c within one time step for every stair, up to
// 0.75 compression.
void tst_ChainPhysics::linearStaircase() {
    QFETCH(double, u);
    const int n = 51;
    const double d = 0.5e-3, length = (n - 1) * d;
    const SceneDesc s = chainScene("steel", ResponseLaw::Linear, u, n, d, 0.75 * length / u);
    const RunReport r = runScene(s, {});
    QVERIFY(r.status == RunReport::Status::Completed);
    const auto& j = r.summary;
    const MaterialDesc& m = s.materials.at("steel");
    const double c = m.c0, rho = m.density;
    QVERIFY(num(j, "final_deformation") > 0.745);

    const auto levels = j.at("stair_levels").get<std::vector<double>>();
    QVERIFY2(levels.size() >= 3, qPrintable(QString::number(levels.size())));
    for (std::size_t k = 0; k < levels.size(); ++k) {
        const double expected = (2.0 * double(k) + 1.0) * rho * c * u;
        QVERIFY2(std::abs(levels[k] / expected - 1.0) < 0.02,
                 qPrintable(QString("stair %1: %2 Pa, expected %3").arg(k).arg(levels[k]).arg(expected)));
    }
    const double period = 2.0 * length / c;
    const double dt = num(j, "time_step_final");
    const auto durations = j.at("stair_durations").get<std::vector<double>>();
    QVERIFY(!durations.empty());
    QVERIFY(durations.size() + 2 >= levels.size());
    for (std::size_t k = 0; k < durations.size(); ++k)
        QVERIFY2(std::abs(durations[k] - period) <= dt,
                 qPrintable(QString("stair %1 lasts %2 steps more than 2(N-1)d/c")
                                .arg(k).arg((durations[k] - period) / dt)));
    QVERIFY(std::abs(num(j, "wave_speed") / c - 1.0) < 0.01);
}

void tst_ChainPhysics::hugoniotShock_data() {
    QTest::addColumn<QString>("preset");
    QTest::addColumn<double>("density");
    QTest::addColumn<double>("u");
    QTest::addColumn<double>("D");     // m/s, docs/validation.md 3
    QTest::addColumn<double>("sigma"); // Pa
    const struct { const char* preset; double rho; double u, D, sigma; } rows[] = {
        {"tungsten-heavy-alloy", 18167, 10, 4042, 0.734e9},
        {"tungsten-heavy-alloy", 18167, 100, 4154, 7.55e9},
        {"tungsten-heavy-alloy", 18167, 250, 4339, 19.7e9},
        {"tungsten-heavy-alloy", 18167, 500, 4648, 42.2e9},
        {"steel-4340", 7810, 10, 4591, 0.359e9},
        {"steel-4340", 7810, 100, 4711, 3.68e9},
        {"steel-4340", 7810, 250, 4910, 9.59e9},
        {"steel-4340", 7810, 500, 5243, 20.5e9},
        {"steel", 7850, 100, 4719, 3.70e9},
        {"steel", 7850, 500, 5315, 20.9e9},
        {"steel", 7850, 1000, 6060, 47.6e9},
    };
    for (const auto& r : rows)
        QTest::addRow("%s u=%g", r.preset, r.u) << r.preset << r.rho << r.u << r.D << r.sigma;
}

// docs/validation.md 3: shock speed and first plateau within 1 % of every row, measured from the
// field; after each reflection the stairs are shorter and higher (seed Fig 1).
void tst_ChainPhysics::hugoniotShock() {
    QFETCH(QString, preset);
    QFETCH(double, density);
    QFETCH(double, u);
    QFETCH(double, D);
    QFETCH(double, sigma);
    const int n = 201;
    const double d = 0.5e-3, length = (n - 1) * d;
    const double endTime = std::min(8.0 * length / D, 0.6 * length / u);
    SceneDesc s = chainScene(preset.toStdString(), ResponseLaw::ShockAdiabat, u, n, d, endTime);
    s.materials.begin()->second.density = density; // the table's density overrides the preset's
    const RunReport r = runScene(s, {});
    QVERIFY2(r.status == RunReport::Status::Completed, r.message.c_str());
    const auto& j = r.summary;
    const double speed = num(j, "wave_speed"), plateau = num(j, "first_plateau_stress");
    QVERIFY2(std::abs(speed / D - 1.0) < 0.01, qPrintable(QString("D = %1 m/s").arg(speed)));
    QVERIFY2(std::abs(plateau / sigma - 1.0) < 0.01, qPrintable(QString("P = %1 Pa").arg(plateau)));
    // The shock adiabat is not the acoustic answer: at u >= 250 the two differ by more than 1 %.
    const double acoustic = density * s.materials.begin()->second.c0 * u;
    if (u >= 250) QVERIFY(plateau / acoustic - 1.0 > 0.03);

    const auto levels = j.at("stair_levels").get<std::vector<double>>();
    const auto jumps = j.at("stair_jump_times").get<std::vector<double>>();
    QVERIFY2(jumps.size() >= 2, qPrintable(QString::number(jumps.size())));
    // Stairs on the shock adiabat proper: beyond the cap (docs/formulation.md 2.3) the law is
    // linear again and the stairs stop shortening, by construction.
    const MaterialDesc& m = s.materials.begin()->second;
    const double capStress =
        -VolumeResponse::shockAdiabat(m.bulkModulus(), m.b, s.solver.cappedTangentRatio).fCap;
    std::size_t onCurve = 0;
    while (onCurve < levels.size() && levels[onCurve] < capStress) ++onCurve;
    QVERIFY2(onCurve >= (u < 1000 ? 3u : 2u), qPrintable(QString("%1 stairs below the cap").arg(onCurve)));
    std::vector<double> durations{jumps.front()}; // the first stair runs from t = 0
    for (std::size_t k = 1; k < jumps.size(); ++k) durations.push_back(jumps[k] - jumps[k - 1]);
    for (std::size_t k = 1; k < std::min(durations.size(), onCurve); ++k)
        QVERIFY2(durations[k] < durations[k - 1],
                 qPrintable(QString("stair %1 is not shorter").arg(k)));
    double prevRise = levels.front();
    for (std::size_t k = 1; k < onCurve; ++k) {
        const double rise = levels[k] - levels[k - 1];
        QVERIFY2(rise > prevRise, qPrintable(QString("stair %1 is not higher").arg(k)));
        prevRise = rise;
    }
}

// docs/formulation.md 6.2: each reflection is a shock across which (sigma_a - sigma_b)(eps_a -
// eps_b) = rho0 (v_a - v_b)^2 on the same curve. The fixed end brings the material from (u, eps1)
// to rest at eps2; back at the piston it is set moving at u again, at eps3: the piston's second
// plateau.
void tst_ChainPhysics::reflectionMatchesRankineHugoniot() {
    const double u = 500.0;
    const int n = 201;
    const double d = 0.5e-3, length = (n - 1) * d;
    const SceneDesc s = chainScene("steel", ResponseLaw::ShockAdiabat, u, n, d, 4.2 * length / 5315.0);
    const RunReport r = runScene(s, {});
    const auto levels = r.summary.at("stair_levels").get<std::vector<double>>();
    QVERIFY(levels.size() >= 2);
    const MaterialDesc& m = s.materials.at("steel");
    const VolumeResponse law = VolumeResponse::shockAdiabat(m.bulkModulus(), m.b, 30.0);
    auto nextState = [&](double ea) { // the compressed state eb < ea reached by a jump of u
        double lo = -0.95, hi = ea;
        for (int it = 0; it < 200; ++it) {
            const double eb = 0.5 * (lo + hi);
            ((law.stress(ea) - law.stress(eb)) * (ea - eb) > m.density * u * u ? lo : hi) = eb;
        }
        return 0.5 * (lo + hi);
    };
    const double e1 = -u / (m.c0 + m.b * u);
    const double e3 = nextState(nextState(e1));
    const double expected = -law.stress(e3);
    QVERIFY2(std::abs(levels[1] / expected - 1.0) < 0.01,
             qPrintable(QString("second plateau %1 Pa, Rankine-Hugoniot %2 Pa").arg(levels[1]).arg(expected)));
}

// docs/formulation.md 6.2: with q = 0, a weak smooth pulse keeps its energy within 1e-3 over
// 1e4 steps (velocity Verlet is symplectic: the error oscillates, it does not drift).
void tst_ChainPhysics::energyConservedForWeakPulse() {
    const int n = 401;
    SceneDesc s = chainScene("steel", ResponseLaw::ShockAdiabat, 0.0, n, 0.5e-3, 1.0);
    s.solver.viscosity = {0.0, 0.0};
    auto sim = buildSimulation(s);
    for (int k = 1; k < n - 1; ++k) {
        const double x = (k - n / 2) / 10.0;
        sim->automata.vx[k] = 5.0 * std::exp(-x * x); // 5 m/s: strain ~1e-3, K'/K - 1 ~ 5e-3
    }
    sim->initialise();
    const double e0 = sim->energy().mechanical();
    QVERIFY(e0 > 0.0);
    double worst = 0.0, maxElasticShare = 0.0;
    for (int step = 0; step < 10000; ++step) {
        sim->step();
        if (step % 10 == 0) {
            const EnergyBalance e = sim->energy();
            worst = std::max(worst, std::abs(e.mechanical() / e0 - 1.0));
            maxElasticShare = std::max(maxElasticShare, e.elastic / e0);
        }
    }
    QVERIFY(!sim->stopped());
    QVERIFY(maxElasticShare > 0.4); // the pulse really travelled: energy moved into the cells
    QVERIFY2(worst < 1e-3, qPrintable(QString("relative energy drift %1").arg(worst)));
    QVERIFY(std::abs(sim->energy().relativeError()) < 1e-3);
}

// docs/formulation.md 5: dt = C d / c' from the current largest K', recomputed every 10 steps,
// shrinking as the chain stiffens and never growing by more than 5 % per update.
void tst_ChainPhysics::timeStepFollowsStiffening() {
    const int n = 101;
    const double d = 0.5e-3;
    SceneDesc s = chainScene("steel", ResponseLaw::ShockAdiabat, 1000.0, n, d, 1.0);
    auto sim = buildSimulation(s);
    const MaterialDesc& m = s.materials.at("steel");
    const double zeta = sim->config.viscosity.linear; // C_L c0 / c' at rest
    const double expected0 = 0.3 * d / m.c0 * (std::sqrt(1 + zeta * zeta) - zeta);
    QVERIFY(std::abs(sim->dt() / expected0 - 1.0) < 1e-12);
    double prev = sim->dt(), minDt = prev;
    for (int step = 0; step < 3000 && !sim->stopped(); ++step) {
        sim->step();
        QVERIFY(sim->dt() <= 1.05 * prev * (1 + 1e-12));
        prev = sim->dt();
        minDt = std::min(minDt, prev);
    }
    // Behind the shock K'/K = 2.90 (docs/formulation.md 6.2 table): c' = c0 sqrt(2.9) at least.
    QVERIFY(minDt < expected0 / std::sqrt(2.9) * 1.01);
}

void tst_ChainPhysics::cappedBranchEnteredAndWarned() {
    const int n = 101;
    const double d = 0.5e-3, length = (n - 1) * d;
    const SceneDesc s = chainScene("steel", ResponseLaw::ShockAdiabat, 1000.0, n, d, 0.75 * length / 1000.0);
    std::string warning;
    RunOptions o;
    o.onWarning = [&](const std::string& w) { warning = w; };
    const RunReport r = runScene(s, o);
    QVERIFY2(r.status == RunReport::Status::Completed, r.message.c_str());
    QVERIFY(r.summary.at("capped_automata").get<long long>() > 0);
    QVERIFY2(warning.find("capped branch") != std::string::npos && warning.find("automaton") != std::string::npos,
             warning.c_str());
    // Below the cap nothing is counted.
    const SceneDesc mild = chainScene("steel", ResponseLaw::ShockAdiabat, 100.0, n, d, 2 * length / 4719.0);
    QCOMPARE(runScene(mild, {}).summary.at("capped_automata").get<long long>(), 0LL);
}

// docs/architecture.md: the stage list is composed from the scene; the chain has no shear,
// rotation, plasticity, fracture or contact stage.
void tst_ChainPhysics::stageListHasOnlyWhatTheChainNeeds() {
    const SceneDesc s = chainScene("steel", ResponseLaw::ShockAdiabat, 100.0, 10, 1e-3, 1e-5);
    const auto sim = buildSimulation(s);
    QStringList names;
    for (const auto& st : sim->stages) names << st.name;
    QCOMPARE(names, QStringList({"half_kick_drift", "pair_kinematics", "pair_response",
                                 "pair_forces", "half_kick_boundaries"}));
    for (const char* forbidden : {"shear", "rotation", "plastic", "fracture", "contact"})
        QVERIFY(!names.join(' ').contains(forbidden));
}

// A piston at 10 km/s into a linear chain inverts the first cell in one step: the run stops with
// the automaton, the time and the quantity named, and keeps what it computed.
void tst_ChainPhysics::volumeCollapseStopsCleanly() {
    const SceneDesc s = chainScene("steel", ResponseLaw::Linear, 10000.0, 50, 0.5e-3, 1e-4);
    const RunReport r = runScene(s, {});
    QVERIFY(r.status == RunReport::Status::Unstable);
    QCOMPARE(r.exitCode(), 3);
    QVERIFY2(r.message.find("automaton 0") != std::string::npos, r.message.c_str());
    QVERIFY(r.message.find("volume") != std::string::npos);
    QVERIFY(r.message.find("t = ") != std::string::npos);
    QCOMPARE(r.summary.at("status").get<std::string>(), std::string("unstable"));
    QVERIFY(r.summary.at("instability").at("time").get<double>() > 0.0);
}

// A time step past the Courant limit (forced through the API: a scene cannot ask for it) grows
// the energy exponentially; the run stops before any non-finite value reaches the state.
void tst_ChainPhysics::energyBlowUpStopsCleanly() {
    SceneDesc s = chainScene("steel", ResponseLaw::Linear, 10.0, 100, 0.5e-3, 1.0);
    s.solver.viscosity = {0.0, 0.0};
    auto sim = buildSimulation(s);
    sim->config.timeStepFactor = 1.1;
    sim->initialise();
    for (int step = 0; step < 100000 && !sim->stopped(); ++step) sim->step();
    QVERIFY(sim->stopped());
    const Instability& in = *sim->instability();
    QVERIFY2(in.kind == Instability::Kind::EnergyBlowUp, in.message().c_str());
    QVERIFY(in.message().find("energy") != std::string::npos);
    for (double v : sim->automata.vx) QVERIFY(std::isfinite(v));
}

QTEST_APPLESS_MAIN(tst_ChainPhysics)
#include "tst_ChainPhysics.moc"

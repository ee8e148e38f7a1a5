// tst_SolverRunner: the solver thread, its commands and its snapshots (SolverRunner.hpp).
//
// Runs the chain scenes of resources/scenes/ in a runner and checks what a reader sees: snapshots
// with increasing time, pause (time stops), resume, a single step (exactly one), stop, destruction
// in every state, instability reported with its message, and the time series delivered exactly
// once even when the reader takes only a few of the snapshots. fillSnapshot is checked against the
// Simulation it copies. Waits are bounded by generous timeouts that only catch hangs; no test
// asserts a speed.
#include "mca/Run.hpp"
#include "mca/SceneBuilder.hpp"
#include "mca/SceneIO.hpp"
#include "mca/Simulation.hpp"
#include "mca/SolverRunner.hpp"

#include <QTemporaryDir>
#include <QtTest>

#include <chrono>
#include <cmath>
#include <thread>

using namespace mca;
using namespace std::chrono_literals;

namespace {

constexpr auto kTimeout = 60s; // hang guard only (ThreadSanitizer builds are slow)

SceneDesc linearChain(std::vector<std::string> overrides = {}) {
    return loadScene(MCA_SOURCE_DIR "/resources/scenes/chain-linear.json", overrides);
}

// A chain that takes far longer than any test to finish: 2000 automata, 50 ms simulated.
SceneDesc longChain() {
    return linearChain({"chain.automata=2000", "solver.end_time=0.05"});
}

bool isRunning(const Snapshot& s) {
    return s.state == RunState::Running && s.step > 0;
}

} // namespace

class tst_SolverRunner : public QObject {
    Q_OBJECT

private slots:
    void fieldMetadata();
    void fillSnapshotCopiesTheChain();
    void fillSnapshotCopiesA2DScene();
    void snapshotsArriveWithIncreasingTime();
    void pauseResumeAndSingleStep();
    void stopEndsTheRunEarly();
    void destroyInEveryState();
    void finishedRunMatchesBatchRun();
    void seriesDeliveredOnceWithSlowReader();
    void fieldMaskSelectsFields();
    void pauseAtTime();
    void instabilityReportedNotCrashed();
    void tooLongSceneFails();
    void seriesColumnsMatchTheBatchHistory_data();
    void seriesColumnsMatchTheBatchHistory();
};

void tst_SolverRunner::fieldMetadata() {
    for (std::size_t k = 0; k < kFieldCount; ++k) {
        const auto f = static_cast<Field>(k);
        const auto back = fieldFromName(fieldInfo(f).name);
        QVERIFY2(back && *back == f, fieldInfo(f).name);
        QVERIFY(*fieldInfo(f).label);
    }
    QCOMPARE(QString(fieldInfo(Field::Pressure).unit), QString("Pa"));
    QCOMPARE(QString(fieldInfo(Field::VelocityX).unit), QString("m/s"));
    QVERIFY(!fieldFromName("temperature"));
    QVERIFY(QString::fromStdString(fieldNameList()).contains("von_mises"));
    const FieldMask m = FieldMask::none().with(Field::Pressure);
    QVERIFY(m.has(Field::Pressure) && !m.has(Field::Body));
    QVERIFY(FieldMask::all().has(Field::Damage));
}

// Pressure of automaton k is minus the mean sigma of its adjacent cells; velocity is vx; fields
// the chain does not have are zeros and flagged unavailable; unmasked fields are left empty.
void tst_SolverRunner::fillSnapshotCopiesTheChain() {
    const SceneDesc scene = linearChain();
    auto sim = buildSimulation(scene);
    for (int k = 0; k < 400; ++k) sim->step();
    Snapshot s;
    fillSnapshot(*sim, s, FieldMask::all().without(Field::Damage));
    const std::size_t n = sim->automata.size();
    QCOMPARE(s.automata(), n);
    QCOMPARE(s.step, sim->steps());
    QCOMPARE(s.time, sim->time());
    QVERIFY(!s.hasField(Field::Damage));
    QVERIFY(s.hasField(Field::VonMises) && !s.isAvailable(Field::VonMises));
    for (float v : s.field(Field::VonMises)) QCOMPARE(v, 0.0f);
    QVERIFY(s.isAvailable(Field::Pressure) && s.isAvailable(Field::VelocityX));
    const auto& sigma = sim->pairs.sigma;
    bool loaded = false;
    for (std::size_t k = 0; k < n; ++k) {
        double expected = 0.0;
        if (k == 0)
            expected = -sigma[0];
        else if (k == n - 1)
            expected = -sigma[k - 1];
        else
            expected = -0.5 * (sigma[k - 1] + sigma[k]);
        const double got = s.field(Field::Pressure)[k];
        QVERIFY2(std::abs(got - expected) <= 1e-6 * std::abs(expected) + 1.0,
                 qPrintable(QString("automaton %1: %2 vs %3").arg(k).arg(got).arg(expected)));
        loaded = loaded || expected > 1e6;
        QCOMPARE(s.field(Field::VelocityX)[k], static_cast<float>(sim->automata.vx[k]));
        QCOMPARE(s.x[k], static_cast<float>(sim->automata.x[k]));
        QCOMPARE(s.radius[k], static_cast<float>(0.25e-3));
    }
    QVERIFY2(loaded, "the wave has not compressed any automaton: the check above is vacuous");
    QCOMPARE(s.bodyNames, std::vector<std::string>{"chain"});
    QCOMPARE(s.materialNames, std::vector<std::string>{"steel"});
}

// A 2D scene: pressure is the automaton's own mean stress, von Mises and plastic strain come from
// the plasticity stage, damage from the broken pairs; all are flagged available.
void tst_SolverRunner::fillSnapshotCopiesA2DScene() {
    const SceneDesc scene = loadScene(MCA_SOURCE_DIR "/resources/scenes/compression.json");
    auto sim = buildSimulation(scene);
    for (int k = 0; k < 200; ++k) sim->step();
    QVERIFY(!sim->stopped());
    Snapshot s;
    fillSnapshot(*sim, s, FieldMask::all());
    for (std::size_t f = 0; f < kFieldCount; ++f)
        QVERIFY2(s.available[f], fieldInfo(static_cast<Field>(f)).name);
    // Von Mises as the pairs transmit it (not the return's own, which at the specimen's sides
    // leaves the geometric part out): what homogenising the pair stresses gives.
    sim->homogeniseStress();
    bool loaded = false;
    for (std::size_t k = 0; k < s.automata(); ++k) {
        QCOMPARE(s.field(Field::Pressure)[k], static_cast<float>(-sim->automata.sigmaM[k]));
        QCOMPARE(s.field(Field::VonMises)[k], static_cast<float>(sim->automata.vonMises[k]));
        QCOMPARE(s.y[k], static_cast<float>(sim->automata.y[k]));
        loaded = loaded || s.field(Field::Pressure)[k] > 1e8f;
    }
    QVERIFY(loaded);
    QCOMPARE(s.bodyNames.size(), sim->bodyNames.size());
}

void tst_SolverRunner::snapshotsArriveWithIncreasingTime() {
    SolverRunner runner(longChain());
    double lastTime = -1.0;
    std::int64_t lastSerial = 0;
    int received = 0;
    const auto until = std::chrono::steady_clock::now() + kTimeout;
    while (received < 5 && std::chrono::steady_clock::now() < until) {
        if (runner.takeNewest()) {
            const Snapshot& s = runner.snapshot();
            QVERIFY(s.serial > lastSerial);
            QCOMPARE(s.state, RunState::Running);
            QCOMPARE(s.automata(), std::size_t(2000));
            if (s.step > 0) {
                QVERIFY2(s.time > lastTime, qPrintable(QString::number(s.time)));
                ++received;
            }
            lastTime = s.time;
            lastSerial = s.serial;
        }
        std::this_thread::sleep_for(5ms);
    }
    QCOMPARE(received, 5);
}

void tst_SolverRunner::pauseResumeAndSingleStep() {
    SolverRunner runner(longChain());
    QVERIFY(runner.waitFor(isRunning, kTimeout));

    runner.pause();
    QVERIFY(
        runner.waitFor([](const Snapshot& s) { return s.state == RunState::Paused; }, kTimeout));
    const double pausedTime = runner.snapshot().time;
    const std::int64_t pausedStep = runner.snapshot().step;
    const std::int64_t publishedWhenPaused = runner.published();
    std::this_thread::sleep_for(150ms);
    runner.takeNewest();
    QCOMPARE(runner.snapshot().time, pausedTime);
    QCOMPARE(runner.snapshot().step, pausedStep);
    QCOMPARE(runner.published(), publishedWhenPaused); // a paused solver publishes nothing

    runner.stepOnce();
    QVERIFY(runner.waitFor([&](const Snapshot& s) { return s.step != pausedStep; }, kTimeout));
    QCOMPARE(runner.snapshot().step, pausedStep + 1);
    QCOMPARE(runner.snapshot().state, RunState::Paused);
    QVERIFY(runner.snapshot().time > pausedTime);
    std::this_thread::sleep_for(100ms);
    runner.takeNewest();
    QCOMPARE(runner.snapshot().step, pausedStep + 1); // exactly one step, then paused again

    runner.stepOnce();
    runner.stepOnce();
    runner.stepOnce();
    QVERIFY(runner.waitFor([&](const Snapshot& s) { return s.step == pausedStep + 4; }, kTimeout));
    std::this_thread::sleep_for(50ms);
    runner.takeNewest();
    QCOMPARE(runner.snapshot().step, pausedStep + 4);

    runner.resume();
    QVERIFY(runner.waitFor(
        [&](const Snapshot& s) { return s.state == RunState::Running && s.step > pausedStep + 50; },
        kTimeout));
    QVERIFY(runner.snapshot().time > pausedTime);
}

void tst_SolverRunner::stopEndsTheRunEarly() {
    SolverRunner runner(longChain());
    QVERIFY(runner.waitFor(isRunning, kTimeout));
    runner.stop();
    QVERIFY(runner.waitFor([](const Snapshot& s) { return isFinal(s.state); }, kTimeout));
    const Snapshot& s = runner.snapshot();
    QCOMPARE(s.state, RunState::Stopped);
    QVERIFY(s.time < s.endTime);
    QVERIFY(QString::fromStdString(s.message).contains("stopped at t ="));
    QVERIFY(runner.waitFor([&](const Snapshot&) { return runner.ended(); }, kTimeout));
    runner.pause(); // commands after the end are ignored
    runner.resume();
}

// The destructor must stop and join whatever the thread is doing.
void tst_SolverRunner::destroyInEveryState() {
    { SolverRunner starting(longChain()); } // probably still building
    {
        SolverRunner running(longChain());
        QVERIFY(running.waitFor(isRunning, kTimeout));
    }
    {
        SolverRunner paused(longChain(), RunnerOptions{.startPaused = true});
        QVERIFY(paused.waitFor([](const Snapshot& s) { return s.state == RunState::Paused; },
                               kTimeout));
        QCOMPARE(paused.snapshot().step, std::int64_t(0));
    }
    {
        SolverRunner finished(linearChain());
        QVERIFY(finished.waitFor([](const Snapshot& s) { return isFinal(s.state); }, kTimeout));
        QCOMPARE(finished.snapshot().state, RunState::Finished);
    }
}

// A whole run in the runner ends where the batch run ends, with the same final state.
void tst_SolverRunner::finishedRunMatchesBatchRun() {
    const SceneDesc scene = linearChain();
    SolverRunner runner(scene);
    SeriesHistory history;
    QVERIFY(runner.waitFor(
        [&](const Snapshot& s) {
            history.append(s.series);
            return isFinal(s.state);
        },
        kTimeout));
    const Snapshot& s = runner.snapshot();
    QCOMPARE(s.state, RunState::Finished);
    QVERIFY(std::abs(s.time - scene.solver.endTime) <= s.dt);

    RunOptions none;
    const RunReport batch = runScene(scene, none);
    QCOMPARE(s.step, batch.summary.at("steps").get<std::int64_t>());
    QCOMPARE(s.time, batch.summary.at("final_time").get<double>());

    QVERIFY(history.rowCount() > 100);
    const int t = history.column("time_s");
    const int def = history.column("deformation");
    QCOMPARE(t, 0);
    QVERIFY(def > 0 && history.column("driven_end_compressive_stress_Pa") > 0);
    QCOMPARE(history.at(0, 0), 0.0);
    for (std::size_t r = 1; r < history.rowCount(); ++r)
        QVERIFY(history.at(r, 0) > history.at(r - 1, 0));
    const std::size_t last = history.rowCount() - 1;
    QCOMPARE(history.at(last, 0), s.time);
    QVERIFY(std::abs(history.at(last, static_cast<std::size_t>(def)) -
                     batch.summary.at("final_deformation").get<double>()) < 1e-12);
}

// Publishing every step while the reader takes one snapshot in 20 ms drops almost every snapshot;
// the series must still arrive whole: one row per step, each once.
void tst_SolverRunner::seriesDeliveredOnceWithSlowReader() {
    RunnerOptions o;
    o.publishEverySteps = 1;
    o.seriesInterval = 0.0; // a row every step
    SolverRunner runner(linearChain({"solver.end_time=2e-5"}), o);
    SeriesHistory history;
    int taken = 0;
    QVERIFY(runner.waitFor(
        [&](const Snapshot& s) {
            if (history.append(s.series) > 0) ++taken;
            std::this_thread::sleep_for(20ms);
            return isFinal(s.state);
        },
        kTimeout));
    const Snapshot& s = runner.snapshot();
    QCOMPARE(s.state, RunState::Finished);
    QVERIFY(runner.published() > taken);
    QCOMPARE(history.rowCount(), static_cast<std::size_t>(s.step + 1));
    const int step = history.column("step");
    for (std::size_t r = 0; r < history.rowCount(); ++r)
        QCOMPARE(history.at(r, static_cast<std::size_t>(step)), static_cast<double>(r));
}

void tst_SolverRunner::fieldMaskSelectsFields() {
    SolverRunner runner(longChain(), RunnerOptions{.startPaused = true});
    QVERIFY(
        runner.waitFor([](const Snapshot& s) { return s.state == RunState::Paused; }, kTimeout));
    QVERIFY(runner.snapshot().hasField(Field::VelocityX)); // default: every field
    const std::int64_t serial = runner.snapshot().serial;
    runner.setFieldMask(FieldMask::none().with(Field::Pressure));
    QVERIFY(runner.waitFor([&](const Snapshot& s) { return s.serial > serial; }, kTimeout));
    const Snapshot& s = runner.snapshot();
    QVERIFY(s.hasField(Field::Pressure));
    QVERIFY(!s.hasField(Field::VelocityX));
    QVERIFY(!s.hasField(Field::Body));
    QCOMPARE(s.state, RunState::Paused);
    QCOMPARE(s.step, std::int64_t(0));
}

void tst_SolverRunner::pauseAtTime() {
    RunnerOptions o;
    o.pauseAtTime = 1e-5;
    SolverRunner runner(longChain(), o);
    QVERIFY(
        runner.waitFor([](const Snapshot& s) { return s.state == RunState::Paused; }, kTimeout));
    const Snapshot& s = runner.snapshot();
    QVERIFY(s.time >= 1e-5);
    QVERIFY(s.time < 1e-5 + 1.01 * s.dt);
    runner.pauseAt(2e-5);
    runner.resume();
    QVERIFY(runner.waitFor(
        [](const Snapshot& x) { return x.state == RunState::Paused && x.time >= 2e-5; }, kTimeout));
}

// chain-linear driven at 10 km/s inverts its first cell: the run ends Unstable with the message.
void tst_SolverRunner::instabilityReportedNotCrashed() {
    SolverRunner runner(linearChain({"chain.driven_velocity=10000"}));
    QVERIFY(runner.waitFor([](const Snapshot& s) { return isFinal(s.state); }, kTimeout));
    const Snapshot& s = runner.snapshot();
    QCOMPARE(s.state, RunState::Unstable);
    const QString msg = QString::fromStdString(s.message);
    QVERIFY2(msg.startsWith("unstable:") && msg.contains("automaton") && msg.contains("t = "),
             qPrintable(msg));
    QVERIFY(s.time < s.endTime);
    QCOMPARE(s.automata(), std::size_t(100)); // the state up to the stop is still shown
}

void tst_SolverRunner::tooLongSceneFails() {
    SolverRunner runner(linearChain({"solver.max_steps=10"}));
    QVERIFY(runner.waitFor([](const Snapshot& s) { return isFinal(s.state); }, kTimeout));
    QCOMPARE(runner.snapshot().state, RunState::Failed);
    QVERIFY(QString::fromStdString(runner.snapshot().message).contains("solver.max_steps"));
}

void tst_SolverRunner::seriesColumnsMatchTheBatchHistory_data() {
    QTest::addColumn<QString>("scene");
    for (const char* name : {"chain-linear", "chain-hugoniot", "compression", "penetration"})
        QTest::newRow(name) << QString(name);
}

// The GUI's series and the batch run's history.csv have the same columns, and the same first row.
void tst_SolverRunner::seriesColumnsMatchTheBatchHistory() {
    QFETCH(QString, scene);
    const SceneDesc desc =
        loadScene((MCA_SOURCE_DIR "/resources/scenes/" + scene + ".json").toStdString(),
                  {"solver.end_time=2e-7"});
    QTemporaryDir dir;
    RunOptions o;
    o.outDir = dir.path().toStdString();
    runScene(desc, o);
    QFile f(dir.filePath("history.csv"));
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QString header = QString::fromUtf8(f.readLine()).trimmed();
    const QStringList first = QString::fromUtf8(f.readLine()).trimmed().split(',');

    auto sim = buildSimulation(desc);
    SeriesSampler sampler(desc, *sim);
    QStringList columns;
    for (const std::string& c : sampler.columns()) columns << QString::fromStdString(c);
    QCOMPARE(columns.join(','), header);
    std::vector<double> row;
    BodyEnergies bodies;
    const EnergyBalance e = sim->energy(&bodies);
    sampler.sample(*sim, e, bodies, row);
    QCOMPARE(static_cast<qsizetype>(row.size()), first.size());
    for (std::size_t c = 0; c < row.size(); ++c) {
        const double batch = first[static_cast<qsizetype>(c)].toDouble();
        QVERIFY2(std::abs(batch - row[c]) <= 1e-6 * std::abs(row[c]) + 1e-30,
                 qPrintable(columns[static_cast<qsizetype>(c)] + ": " + QString::number(row[c]) +
                            " vs " + first[static_cast<qsizetype>(c)]));
    }
}

QTEST_APPLESS_MAIN(tst_SolverRunner)
#include "tst_SolverRunner.moc"

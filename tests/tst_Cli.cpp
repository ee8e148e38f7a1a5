// tst_Cli: the command-line solver `mca` (app/mca_main.cpp) against its contract
// (docs/architecture.md "Command-line contract"), run as a separate process the way a user or a
// script runs it.
//
// Covers: exit code 2 with the field named for every malformed scene of tests/data/bad-scenes/
// (validate and run, no crash, no summary left behind); the files of a run and what they hold
// (summary measures and cost, history.csv and profiles.csv shapes, no *.partial left); --set;
// refusing to overwrite earlier results without --overwrite; exit code 3 and valid files after an
// instability; plain progress lines when stderr is not a terminal; --profile-times and --threads;
// the threads' bounded spinning (GOMP_SPINCOUNT unless the user set one); and `mca bench`
// (work-precision, stream, the throughput scaling table, sensitivity). Outputs go to
// QTemporaryDir; the files are read with Qt, not with the code under test.
#include "Sanitized.hpp"

#include "mca/ThreadWait.hpp"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonValue>
#include <QProcess>
#include <QRegularExpression>
#include <QSet>
#include <QStringList>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>
#include <map>
#include <vector>

namespace {

const QString kCli = QStringLiteral(MCA_CLI_PATH);
const QString kSourceDir = QStringLiteral(MCA_SOURCE_DIR);
const QString kBadScenes = QStringLiteral(MCA_TEST_DATA_DIR) + QStringLiteral("/bad-scenes");
const QString kHugoniot = kSourceDir + QStringLiteral("/resources/scenes/chain-hugoniot.json");
const QString kLinear = kSourceDir + QStringLiteral("/resources/scenes/chain-linear.json");

struct Result {
    bool finished = false; // false: did not start or ran past the time limit
    QProcess::ExitStatus exitStatus = QProcess::CrashExit;
    int exitCode = -1;
    QString out, err;
    // For failure messages: how it ended and what it said on stderr.
    QString describe() const {
        return QStringLiteral("finished %1, %2, exit code %3; stderr:\n%4")
            .arg(finished ? "yes" : "no",
                 exitStatus == QProcess::NormalExit ? "normal exit" : "crashed")
            .arg(exitCode)
            .arg(err);
    }
    // Ended by itself (not by a signal) with this exit code.
    bool exited(int code) const {
        return finished && exitStatus == QProcess::NormalExit && exitCode == code;
    }
};

Result runMca(const QStringList& args, int timeoutMs = 180000,
              const QProcessEnvironment& env = QProcessEnvironment::systemEnvironment()) {
    QProcess p;
    p.setProgram(kCli);
    p.setProcessEnvironment(env);
    p.setArguments(args);
    p.setWorkingDirectory(kSourceDir);
    p.start();
    Result r;
    if (!p.waitForStarted(30000)) {
        r.err = QStringLiteral("cannot start ") + kCli + QStringLiteral(": ") + p.errorString();
        return r;
    }
    r.finished = p.waitForFinished(timeoutMs);
    if (!r.finished) {
        p.kill();
        p.waitForFinished(5000);
    }
    r.exitStatus = p.exitStatus();
    r.exitCode = p.exitCode();
    r.out = QString::fromUtf8(p.readAllStandardOutput());
    r.err = QString::fromUtf8(p.readAllStandardError());
    return r;
}

QByteArray readBytes(const QString& path) {
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) return {};
    return f.readAll();
}

QJsonObject readJsonObject(const QString& path, QString* error) {
    QJsonParseError pe{};
    const QJsonDocument doc = QJsonDocument::fromJson(readBytes(path), &pe);
    if (pe.error != QJsonParseError::NoError || !doc.isObject()) {
        *error = path + QStringLiteral(": not a JSON object: ") + pe.errorString();
        return {};
    }
    error->clear();
    return doc.object();
}

// A CSV file of a header row and numeric data rows.
struct Csv {
    QStringList header;
    QList<QList<double>> rows;
    QString error; // empty when every row has the header's column count and only finite numbers
};

// Reads a CSV file; `numericFrom` is the first column that must hold numbers (the columns before
// it may hold text).
Csv readCsv(const QString& path, int numericFrom = 0) {
    Csv csv;
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly | QIODevice::Text)) {
        csv.error = path + QStringLiteral(": cannot read");
        return csv;
    }
    const QStringList lines = QString::fromUtf8(f.readAll()).split('\n', Qt::SkipEmptyParts);
    if (lines.isEmpty()) {
        csv.error = path + QStringLiteral(": empty, no header row");
        return csv;
    }
    csv.header = lines.first().split(',');
    for (qsizetype i = 1; i < lines.size(); ++i) {
        const QStringList cells = lines[i].split(',');
        if (cells.size() != csv.header.size()) {
            csv.error = QStringLiteral("%1 line %2: %3 columns, the header has %4: %5")
                            .arg(path)
                            .arg(i + 1)
                            .arg(cells.size())
                            .arg(csv.header.size())
                            .arg(lines[i]);
            return csv;
        }
        QList<double> row;
        for (qsizetype c = 0; c < cells.size(); ++c) {
            if (c < numericFrom) {
                row.append(NAN);
                continue;
            }
            bool ok = false;
            const double v = cells[c].trimmed().toDouble(&ok);
            if (!ok || !std::isfinite(v)) {
                csv.error = QStringLiteral("%1 line %2, column %3 (%4): not a finite number: %5")
                                .arg(path)
                                .arg(i + 1)
                                .arg(c + 1)
                                .arg(csv.header[c], cells[c]);
                return csv;
            }
            row.append(v);
        }
        csv.rows.append(row);
    }
    return csv;
}

QStringList partialFiles(const QString& dir) {
    return QDir(dir).entryList({QStringLiteral("*.partial")}, QDir::Files | QDir::Hidden);
}

bool within(double value, double expected, double relTol) {
    return std::isfinite(value) && std::abs(value - expected) <= relTol * std::abs(expected);
}

} // namespace

class tst_Cli : public QObject {
    Q_OBJECT

private slots:
    void initTestCase();
    void badScenes_data();
    void badScenes();
    void runHugoniot();
    void setOverrides();
    void refusesToOverwrite();
    void instability();
    void plainProgress();
    void profileTimesAndThreads();
    void threadWait();
    void bench();
    void benchStream();
    void benchScaling();
    void benchPeerWithoutLammps();
    void benchSensitivity();
};

void tst_Cli::initTestCase() {
    QVERIFY2(QFileInfo(kCli).isExecutable(), qPrintable("no executable at " + kCli));
    QVERIFY2(QFileInfo::exists(kHugoniot), qPrintable(kHugoniot));
    QVERIFY2(QFileInfo::exists(kLinear), qPrintable(kLinear));
}

void tst_Cli::badScenes_data() {
    QTest::addColumn<QString>("file");
    QTest::addColumn<QString>("expected");
    QFile f(kBadScenes + "/expected.txt");
    QVERIFY2(f.open(QIODevice::ReadOnly | QIODevice::Text), "cannot read bad-scenes/expected.txt");
    const QStringList lines = QString::fromUtf8(f.readAll()).split('\n', Qt::SkipEmptyParts);
    QVERIFY2(!lines.isEmpty(), "bad-scenes/expected.txt lists nothing");
    for (const QString& line : lines) {
        const QStringList parts = line.split('\t');
        QVERIFY2(parts.size() == 2, qPrintable("expected.txt: not FILE<TAB>substring: " + line));
        QTest::newRow(qPrintable(parts[0])) << parts[0] << parts[1];
    }
}

void tst_Cli::badScenes() {
    QFETCH(QString, file);
    QFETCH(QString, expected);
    const QString path = kBadScenes + "/" + file;
    QVERIFY2(QFileInfo::exists(path), qPrintable("listed but missing: " + path));

    const Result v = runMca({"validate", path});
    QVERIFY2(v.exited(2), qPrintable("mca validate: " + v.describe()));
    QVERIFY2(v.err.contains(expected),
             qPrintable("mca validate: stderr lacks \"" + expected + "\": " + v.err));

    QTemporaryDir tmp;
    QVERIFY(tmp.isValid());
    const QString out = tmp.filePath("out");
    const Result r = runMca({"run", path, "--out", out});
    QVERIFY2(r.exited(2), qPrintable("mca run: " + r.describe()));
    QVERIFY2(r.err.contains(expected),
             qPrintable("mca run: stderr lacks \"" + expected + "\": " + r.err));
    QVERIFY2(!QFileInfo::exists(out + "/summary.json"), "mca run left a summary.json behind");
    QVERIFY2(partialFiles(out).isEmpty(), qPrintable(partialFiles(out).join(", ")));
}

void tst_Cli::runHugoniot() {
    QTemporaryDir tmp;
    QVERIFY(tmp.isValid());
    const QString dir = tmp.filePath("run");
    const Result r = runMca({"run", kHugoniot, "--out", dir});
    QVERIFY2(r.exited(0), qPrintable(r.describe()));

    for (const char* name : {"scene.json", "summary.json", "history.csv", "profiles.csv"})
        QVERIFY2(QFileInfo(dir + "/" + name).isFile(), qPrintable(QString("missing ") + name));
    QVERIFY2(partialFiles(dir).isEmpty(), qPrintable("left over: " + partialFiles(dir).join(", ")));

    // summary.json: the measures and the cost of the run.
    QString error;
    const QJsonObject s = readJsonObject(dir + "/summary.json", &error);
    QVERIFY2(error.isEmpty(), qPrintable(error));
    QCOMPARE(s.value("status").toString(), QString("completed"));
    for (const char* key : {"first_plateau_stress", "wave_speed", "stair_period", "steps",
                            "automata", "wall_seconds", "automaton_steps_per_second"})
        QVERIFY2(s.value(key).isDouble(),
                 qPrintable(QString("summary.json: ") + key + " is missing or not a number"));
    const double plateau = s.value("first_plateau_stress").toDouble();
    const double speed = s.value("wave_speed").toDouble();
    QVERIFY2(within(plateau, 20.86e9, 0.01), qPrintable(QString::number(plateau)));
    QVERIFY2(within(speed, 5315.0, 0.01), qPrintable(QString::number(speed)));
    QVERIFY2(s.value("stair_period").toDouble() > 0, "stair_period <= 0");
    QVERIFY(s.value("steps").toDouble() > 0);
    QCOMPARE(s.value("automata").toDouble(), 200.0);
    QVERIFY(s.value("wall_seconds").toDouble() >= 0);
    QVERIFY(s.value("automaton_steps_per_second").toDouble() > 0);

    // history.csv: a header with SI units in the names, rows of finite numbers.
    const Csv h = readCsv(dir + "/history.csv");
    QVERIFY2(h.error.isEmpty(), qPrintable(h.error));
    QVERIFY2(h.header.contains("time_s"), qPrintable(h.header.join(',')));
    QVERIFY2(h.header.contains("driven_end_compressive_stress_Pa"), qPrintable(h.header.join(',')));
    QVERIFY2(h.rows.size() >= 2, qPrintable(QString::number(h.rows.size())));

    // profiles.csv: the 200 automata at each of the scene's 3 profile times.
    const Csv p = readCsv(dir + "/profiles.csv");
    QVERIFY2(p.error.isEmpty(), qPrintable(p.error));
    const qsizetype timeCol = p.header.indexOf("time_s");
    QVERIFY2(timeCol >= 0, qPrintable(p.header.join(',')));
    QCOMPARE(p.rows.size(), qsizetype(3 * 200));
    QList<double> times;
    QMap<double, int> perTime;
    for (const auto& row : p.rows) {
        if (!times.contains(row[timeCol])) times.append(row[timeCol]);
        ++perTime[row[timeCol]];
    }
    QCOMPARE(times.size(), qsizetype(3));
    const double sceneTimes[] = {5.0e-6, 1.0e-5, 1.5e-5};
    for (int k = 0; k < 3; ++k) {
        // Written at the first step at or after the requested time (a step is about 31 ns).
        QVERIFY2(times[k] >= sceneTimes[k] && times[k] <= 1.02 * sceneTimes[k],
                 qPrintable(QString("profile %1 at t = %2 s").arg(k).arg(times[k])));
        QCOMPARE(perTime.value(times[k]), 200);
    }
}

void tst_Cli::setOverrides() {
    QTemporaryDir tmp;
    QVERIFY(tmp.isValid());
    const QString dir = tmp.filePath("set");
    const Result r = runMca({"run", kHugoniot, "--out", dir, "--set", "chain.automata=50", "--set",
                             "solver.end_time=2e-5"});
    QVERIFY2(r.exited(0), qPrintable(r.describe()));

    QString error;
    const QJsonObject scene = readJsonObject(dir + "/scene.json", &error);
    QVERIFY2(error.isEmpty(), qPrintable(error));
    QCOMPARE(scene.value("chain").toObject().value("automata").toDouble(), 50.0);
    QCOMPARE(scene.value("solver").toObject().value("end_time").toDouble(), 2e-5);
    const QJsonObject s = readJsonObject(dir + "/summary.json", &error);
    QVERIFY2(error.isEmpty(), qPrintable(error));
    QCOMPARE(s.value("automata").toDouble(), 50.0);
    QCOMPARE(s.value("end_time").toDouble(), 2e-5);

    const QString badDir = tmp.filePath("bad");
    const Result bad = runMca({"run", kHugoniot, "--out", badDir, "--set", "chain.automata=abc"});
    QVERIFY2(bad.exited(2), qPrintable(bad.describe()));
    QVERIFY2(bad.err.contains("chain.automata"), qPrintable(bad.err));
    QVERIFY(!QFileInfo::exists(badDir + "/summary.json"));
    const Result badValidate = runMca({"validate", kHugoniot, "--set", "chain.automata=abc"});
    QVERIFY2(badValidate.exited(2), qPrintable(badValidate.describe()));
    QVERIFY2(badValidate.err.contains("chain.automata"), qPrintable(badValidate.err));
}

void tst_Cli::refusesToOverwrite() {
    QTemporaryDir tmp;
    QVERIFY(tmp.isValid());
    const QString dir = tmp.filePath("again");
    const QStringList first = {"run", kLinear, "--out", dir, "--set", "solver.end_time=2e-5"};
    const Result r1 = runMca(first);
    QVERIFY2(r1.exited(0), qPrintable(r1.describe()));
    const QByteArray summary = readBytes(dir + "/summary.json");
    const QByteArray history = readBytes(dir + "/history.csv");
    QVERIFY(!summary.isEmpty());
    QVERIFY(!history.isEmpty());

    // Another scene, so that a run that did go ahead would leave other bytes.
    const QStringList second = {"run",   kLinear,
                                "--out", dir,
                                "--set", "solver.end_time=2e-5",
                                "--set", "chain.automata=60"};
    const Result r2 = runMca(second);
    QVERIFY2(r2.exited(2), qPrintable(r2.describe()));
    QVERIFY2(r2.err.contains("--overwrite"), qPrintable(r2.err));
    QVERIFY2(readBytes(dir + "/summary.json") == summary, "summary.json was touched");
    QVERIFY2(readBytes(dir + "/history.csv") == history, "history.csv was touched");
    QVERIFY(partialFiles(dir).isEmpty());

    const Result r3 = runMca(second + QStringList{"--overwrite"});
    QVERIFY2(r3.exited(0), qPrintable(r3.describe()));
    QString error;
    const QJsonObject s = readJsonObject(dir + "/summary.json", &error);
    QVERIFY2(error.isEmpty(), qPrintable(error));
    QCOMPARE(s.value("automata").toDouble(), 60.0);
    QVERIFY(partialFiles(dir).isEmpty());
}

void tst_Cli::instability() {
    QTemporaryDir tmp;
    QVERIFY(tmp.isValid());
    const QString dir = tmp.filePath("unstable");
    const Result r = runMca({"run", kLinear, "--out", dir, "--set", "chain.driven_velocity=10000"});
    QVERIFY2(r.exited(3), qPrintable(r.describe()));
    QVERIFY2(r.err.contains("automaton"), qPrintable(r.err));
    QVERIFY2(r.err.contains("t ="), qPrintable(r.err));

    QString error;
    const QJsonObject s = readJsonObject(dir + "/summary.json", &error);
    QVERIFY2(error.isEmpty(), qPrintable(error));
    QCOMPARE(s.value("status").toString(), QString("unstable"));

    const Csv h = readCsv(dir + "/history.csv");
    QVERIFY2(h.error.isEmpty(), qPrintable(h.error));
    QVERIFY2(h.header.contains("time_s"), qPrintable(h.header.join(',')));
    QVERIFY2(h.rows.size() >= 2, qPrintable(QString("%1 data rows").arg(h.rows.size())));
    QVERIFY2(partialFiles(dir).isEmpty(), qPrintable("left over: " + partialFiles(dir).join(", ")));
}

void tst_Cli::plainProgress() {
    QTemporaryDir tmp;
    QVERIFY(tmp.isValid());
    const Result r = runMca({"run", kHugoniot, "--out", tmp.filePath("progress")});
    QVERIFY2(r.exited(0), qPrintable(r.describe()));
    QVERIFY2(!r.err.contains('\r'), "stderr holds a carriage return although it is not a terminal");
    static const QRegularExpression progressLine(QStringLiteral("^progress\\s+(\\d+)%"));
    QStringList progress;
    for (const QString& line : r.err.split('\n'))
        if (line.startsWith("progress")) progress.append(line);
    QVERIFY2(!progress.isEmpty(), qPrintable("no progress lines in stderr:\n" + r.err));
    for (const QString& line : progress)
        QVERIFY2(progressLine.match(line).hasMatch(), qPrintable("not \"progress NN%\": " + line));
    // A completed run ends its progress at 100 %.
    QCOMPARE(progressLine.match(progress.last()).captured(1), QString("100"));
}

void tst_Cli::profileTimesAndThreads() {
    QTemporaryDir tmp;
    QVERIFY(tmp.isValid());
    const QString dir = tmp.filePath("profiles");
    const Result r = runMca({"run", kLinear, "--out", dir, "--profile-times", "1e-6,2e-6"});
    QVERIFY2(r.exited(0), qPrintable(r.describe()));
    const Csv p = readCsv(dir + "/profiles.csv");
    QVERIFY2(p.error.isEmpty(), qPrintable(p.error));
    const qsizetype timeCol = p.header.indexOf("time_s");
    QVERIFY2(timeCol >= 0, qPrintable(p.header.join(',')));
    QList<double> times;
    for (const auto& row : p.rows)
        if (!times.contains(row[timeCol])) times.append(row[timeCol]);
    QCOMPARE(times.size(), qsizetype(2));
    QVERIFY2(within(times[0], 1e-6, 0.05) && within(times[1], 2e-6, 0.05),
             qPrintable(QString("profile times %1, %2").arg(times[0]).arg(times[1])));
    QCOMPARE(p.rows.size(), qsizetype(2 * 100));

    const QString threadsDir = tmp.filePath("threads");
    const Result t = runMca({"run", kLinear, "--out", threadsDir, "--threads", "0"});
    QVERIFY2(t.exited(2), qPrintable(t.describe()));
    QVERIFY2(t.err.contains("--threads"), qPrintable(t.err));
    QVERIFY(!QFileInfo::exists(threadsDir + "/summary.json"));
}

// mca bounds the OpenMP threads' spinning at barriers (mca/ThreadWait.hpp) by executing itself
// again with GOMP_SPINCOUNT set, unless the user set OMP_WAIT_POLICY or GOMP_SPINCOUNT; the run's
// summary.json says what its threads did (read by the solver from its own environment).
void tst_Cli::threadWait() {
    QTemporaryDir tmp;
    QVERIFY(tmp.isValid());
    QProcessEnvironment bare = QProcessEnvironment::systemEnvironment();
    bare.remove("GOMP_SPINCOUNT");
    bare.remove("OMP_WAIT_POLICY");
    QProcessEnvironment user = bare;
    user.insert("OMP_WAIT_POLICY", "passive");
    const struct {
        const char* name;
        QProcessEnvironment env;
        QString expected;
    } cases[] = {{"bare", bare, QStringLiteral("GOMP_SPINCOUNT=") + mca::kDefaultSpinCount},
                 {"user", user, QStringLiteral("OMP_WAIT_POLICY=passive")}};
    for (const auto& c : cases) {
        const QString dir = tmp.filePath(c.name);
        const Result r = runMca({"run", kLinear, "--out", dir, "--threads", "2"}, 180000, c.env);
        QVERIFY2(r.exited(0), qPrintable(r.describe()));
        QString error;
        const QJsonObject s = readJsonObject(dir + "/summary.json", &error);
        QVERIFY2(error.isEmpty(), qPrintable(error));
        QCOMPARE(s.value("thread_wait").toString(), c.expected);
        QCOMPARE(s.value("threads").toInt(), 2);
    }
}

void tst_Cli::bench() {
    const Result bad = runMca({"bench", "nosuchsuite"});
    QVERIFY2(bad.exited(2), qPrintable(bad.describe()));
    QVERIFY2(bad.err.contains("nosuchsuite"), qPrintable(bad.err));

    QTemporaryDir tmp;
    QVERIFY(tmp.isValid());
    const QString csvPath = tmp.filePath("work-precision.csv");
    const QString out = tmp.filePath("wp");
    const Result r =
        runMca({"bench", "work-precision", "--quick", "--csv", csvPath, "--out", out}, 600000);
    QVERIFY2(r.exited(0), qPrintable(r.describe()));
    const Csv csv = readCsv(csvPath, 1); // column 1 is the case name
    QVERIFY2(csv.error.isEmpty(), qPrintable(csv.error));
    QVERIFY2(csv.header.size() >= 2, qPrintable(csv.header.join(',')));
    QVERIFY2(csv.rows.size() >= 8, qPrintable(QString("%1 rows").arg(csv.rows.size())));

    // The 2D rows: the plate impact at 4 sizes (3 measures each), the penetration at 2 (2 each).
    QFile f(out + "/work-precision-2d.csv");
    QVERIFY(f.open(QIODevice::ReadOnly | QIODevice::Text));
    QStringList lines = QString::fromUtf8(f.readAll()).split('\n', Qt::SkipEmptyParts);
    QVERIFY(!lines.isEmpty());
    const QStringList header = lines.takeFirst().split(',');
    QCOMPARE(lines.size(), 4 * 3 + 2 * 2);
    auto col = [&](const char* name) { return header.indexOf(QString::fromLatin1(name)); };
    const qsizetype cCase = col("case"), cMeasure = col("measure"), cD = col("automaton_size_m"),
                    cWall = col("wall_seconds"), cValue = col("value"),
                    cClosed = col("closed_form"), cFinest = col("finest_value"),
                    cErr = col("finest_rel_error");
    QVERIFY2(cCase == 0 && cMeasure == 1 && cD > 0 && cWall > 0 && cValue > 0 && cClosed > 0 &&
                 cFinest > 0 && cErr > 0,
             qPrintable(header.join(',')));
    // c_L = sqrt((K + 4G/3)/rho0), K = rho0 c0^2, of the 4340 preset (docs/validation.md 1: rho0
    // 7810, c0 4578, G 80 GPa).
    const double cL = std::sqrt((7810.0 * 4578.0 * 4578.0 + 4.0 * 80e9 / 3.0) / 7810.0);
    QSet<QString> measures;
    std::map<double, double> spall; // by d
    for (const QString& line : lines) {
        const QStringList c = line.split(',');
        QCOMPARE(c.size(), header.size());
        auto num = [&](qsizetype k) {
            bool ok = false;
            const double v = c[k].toDouble(&ok);
            return ok ? v : NAN;
        };
        const QString measure = c[cMeasure];
        measures.insert(c[cCase] + "/" + measure);
        const double d = num(cD), value = num(cValue), err = num(cErr);
        QVERIFY2(d > 0 && num(cWall) > 0 && std::isfinite(value) && std::isfinite(err) && err >= 0,
                 qPrintable(line));
        if (measure == "precursor_speed") {
            // The first arrival runs ahead of c_L by some d's worth (24 % at 0.5 mm, 10 % at
            // 0.15 mm); never slower, never twice as fast.
            QVERIFY2(within(num(cClosed), cL, 1e-6), qPrintable(line));
            QVERIFY2(value > cL && value < 1.5 * cL, qPrintable(line));
        } else if (measure == "hel" && d < 0.2e-3) { // resolved from 0.15 mm on
            QVERIFY2(within(value, 1.338e9, 0.15), qPrintable(line));
        } else if (measure == "spall_strength") {
            // The mean over 5 runs, the flyer moved by -2..+2 rows, with its standard error.
            QVERIFY2(value > 0.5e9 && value < 10e9, qPrintable(line));
            QVERIFY2(num(col("seeds")) == 5, qPrintable(line));
            QVERIFY2(num(col("value_se")) > 0 && num(col("value_se")) < 0.2 * value,
                     qPrintable(line));
            spall[d] = value;
        } else if (measure.endsWith("_ratio")) {
            QVERIFY2(value > 0 && value < 1, qPrintable(line));
        }
        // The finest size of each case is its own reference.
        if (d == (c[cCase] == "plate-impact" ? 0.15e-3 : 0.5e-3))
            QVERIFY2(err == 0 && num(cFinest) == value, qPrintable(line));
    }
    QCOMPARE(measures.size(), 5);
    // Issue 17: the spall strength converges, 0.5 against 0.25 mm within 10 % (5.8 % measured).
    QVERIFY2(spall.count(0.5e-3) && spall.count(0.25e-3), "no spall row at 0.5 or 0.25 mm");
    QVERIFY2(within(spall[0.5e-3], spall[0.25e-3], 0.10),
             qPrintable(QStringLiteral("spall %1 GPa at 0.5 mm, %2 GPa at 0.25 mm")
                            .arg(spall[0.5e-3] / 1e9)
                            .arg(spall[0.25e-3] / 1e9)));
}

// `mca bench stream --quick`: the triad's table (3 sizes x 1 and 2 threads) with a positive,
// finite bandwidth, 32/24 between its two conventions, (almost) no page fault inside the timed
// samples (the arrays are touched before), and the streaming model printed.
void tst_Cli::benchStream() {
    QTemporaryDir tmp;
    QVERIFY(tmp.isValid());
    const QString csvPath = tmp.filePath("stream.csv");
    const Result r = runMca({"bench", "stream", "--quick", "--csv", csvPath});
    QVERIFY2(r.exited(0), qPrintable(r.describe()));
    QVERIFY2(r.out.contains("streaming model") && r.out.contains("all stages") &&
                 r.out.contains("pair_kinematics"),
             qPrintable(r.out));
    const Csv csv = readCsv(csvPath);
    QVERIFY2(csv.error.isEmpty(), qPrintable(csv.error));
    const qsizetype mib = csv.header.indexOf("mib_per_array"), thr = csv.header.indexOf("threads"),
                    g24 = csv.header.indexOf("gb_per_s_24"),
                    g32 = csv.header.indexOf("gb_per_s_32"),
                    faults = csv.header.indexOf("timed_page_faults");
    QVERIFY2(mib >= 0 && thr >= 0 && g24 >= 0 && g32 >= 0 && faults >= 0,
             qPrintable(csv.header.join(',')));
    QCOMPARE(csv.rows.size(), 6);
    for (const QList<double>& row : csv.rows) {
        const QString what =
            QStringLiteral("%1 MiB, %2 threads: %3 GB/s").arg(row[mib]).arg(row[thr]).arg(row[g24]);
        QVERIFY2(row[thr] == 1 || row[thr] == 2, qPrintable(what));
        // Positive and below 100 TB/s (no lower bound: a loaded machine can starve a thread).
        QVERIFY2(row[g24] > 0.0 && row[g24] < 1e5, qPrintable(what));
        QVERIFY2(within(row[g32], row[g24] * 32.0 / 24.0, 1e-4), qPrintable(what)); // CSV: 6 digits
        // Arrays allocated or first touched inside the timed samples would fault 3 x 256 pages per
        // MiB and sample (960 over the 5 samples of the smallest); the OS adds one now and then.
        // Not under AddressSanitizer, whose shadow memory and allocator fault on their own (154 in
        // the smallest row, measured).
        QVERIFY2(
            MCA_TEST_SANITIZED || row[faults] <= 16,
            qPrintable(what +
                       QStringLiteral(", %1 page faults in the timed samples").arg(row[faults])));
    }
}

// `mca bench throughput --scaling --quick`: the scaling table, a compression specimen and a
// penetration plate near 1e4 and 3e4 automata, with the same bits on 1 and 2 threads, a positive
// throughput, and bytes per automaton in a plausible range (the state is some 1-2 kB per automaton
// with 3 pairs each; the model streams a few kB per automaton-step).
void tst_Cli::benchScaling() {
    QTemporaryDir tmp;
    QVERIFY(tmp.isValid());
    const QString csvPath = tmp.filePath("scaling.csv");
    const Result r = runMca({"bench", "throughput", "--scaling", "--quick", "--csv", csvPath});
    QVERIFY2(r.exited(0), qPrintable(r.describe()));
    QVERIFY2(r.out.contains("memory bandwidth") &&
                 r.out.contains("same bits on 1 and 2 threads: yes"),
             qPrintable(r.out));
    const Csv csv = readCsv(csvPath, 1); // column 0 is the case name
    QVERIFY2(csv.error.isEmpty(), qPrintable(csv.error));
    QCOMPARE(csv.rows.size(), 4);
    auto col = [&](const char* name) { return csv.header.indexOf(QString::fromLatin1(name)); };
    const qsizetype n = col("automata"), pairs = col("pairs"), m1 = col("mas_1"), m2 = col("mas_2"),
                    state = col("state_bytes_per_automaton"),
                    model = col("model_bytes_per_automaton_step"), s1 = col("roofline_share_1"),
                    same = col("same_hash");
    QVERIFY2(n > 0 && pairs > 0 && m1 > 0 && m2 > 0 && state > 0 && model > 0 && s1 > 0 && same > 0,
             qPrintable(csv.header.join(',')));
    for (const QList<double>& row : csv.rows) {
        const QString what = QStringLiteral("%1 automata, %2 pairs, %3 / %4 Mas/s, %5 B/automaton, "
                                            "model %6 B/automaton-step")
                                 .arg(row[n])
                                 .arg(row[pairs])
                                 .arg(row[m1])
                                 .arg(row[m2])
                                 .arg(row[state])
                                 .arg(row[model]);
        QVERIFY2(row[n] > 5e3 && row[n] < 6e4, qPrintable(what));
        QVERIFY2(row[pairs] > 2.5 * row[n] && row[pairs] < 3.5 * row[n], qPrintable(what));
        QVERIFY2(row[m1] > 0 && row[m2] > 0, qPrintable(what));
        QVERIFY2(row[state] > 500 && row[state] < 5000, qPrintable(what));
        QVERIFY2(row[model] > 1000 && row[model] < 20000, qPrintable(what));
        QVERIFY2(row[s1] > 0, qPrintable(what));
        QVERIFY2(row[same] == 1, qPrintable(what + QStringLiteral(": hashes differ")));
    }
}

// `mca bench peer` needs LAMMPS; where the executable is missing it says so and exits 4 before
// running anything (MCA_LAMMPS names the executable; here one that does not exist).
void tst_Cli::benchPeerWithoutLammps() {
    QProcess p;
    p.setProgram(kCli);
    p.setArguments({"bench", "peer", "--quick"});
    p.setWorkingDirectory(kSourceDir);
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("MCA_LAMMPS", "/nonexistent/lmp");
    p.setProcessEnvironment(env);
    p.start();
    QVERIFY2(p.waitForStarted(30000), qPrintable(p.errorString()));
    QVERIFY(p.waitForFinished(30000));
    const QString err = QString::fromUtf8(p.readAllStandardError());
    QCOMPARE(p.exitStatus(), QProcess::NormalExit);
    QVERIFY2(p.exitCode() == 4,
             qPrintable(QString("exit code %1; stderr:\n%2").arg(p.exitCode()).arg(err)));
    QVERIFY2(err.contains("LAMMPS not found") && err.contains("/nonexistent/lmp") &&
                 err.contains("apt-get install lammps"),
             qPrintable(err));
    QVERIFY2(p.readAllStandardOutput().isEmpty(), "nothing runs without LAMMPS");
}

// `mca bench sensitivity --quick`: the table has a row per variant (the baseline and 10 variants)
// and thickness (25, 40 mm), 2 seeds each, finite ratios in (0, 1), a zero change on the baseline
// rows and every other change equal to its mean minus the baseline's, energy balance within 1 %;
// the per-run CSV has a row per run. The baseline's 25 mm runs are recomputed by independent
// `mca run`s of the same scene and seeds (the smoke size of --quick set by hand): its mean and
// standard error must equal theirs.
void tst_Cli::benchSensitivity() {
    QTemporaryDir tmp;
    QVERIFY(tmp.isValid());
    const QString out = tmp.filePath("sens"), runsPath = tmp.filePath("runs.csv");
    const Result r =
        runMca({"bench", "sensitivity", "--quick", "--jobs", "2", "--out", out, "--csv", runsPath},
               600000);
    QVERIFY2(r.exited(0), qPrintable(r.describe() + r.out));
    const QStringList variants = {"baseline",        "edges-x0.5",    "edges-x2",
                                  "dt-x0.5",         "friction-0",    "friction-0.3",
                                  "hourglass-0.05",  "hourglass-0.2", "slip-dashpot-x0.5",
                                  "slip-dashpot-x2", "lattice-30deg"};
    const Csv table = readCsv(out + "/sensitivity.csv", 1); // column 0 is the variant
    QVERIFY2(table.error.isEmpty(), qPrintable(table.error));
    auto col = [](const Csv& c, const char* name) {
        return c.header.indexOf(QString::fromLatin1(name));
    };
    const qsizetype th = col(table, "thickness_m"), n = col(table, "seeds"),
                    mu = col(table, "velocity_drop_ratio_mean"),
                    su = col(table, "velocity_drop_ratio_se"),
                    cu = col(table, "velocity_drop_ratio_change"),
                    ml = col(table, "length_loss_ratio_mean"),
                    cl = col(table, "length_loss_ratio_change"),
                    bmin = col(table, "energy_balance_error_min"),
                    bmax = col(table, "energy_balance_error_max");
    QVERIFY2(th >= 0 && n >= 0 && mu >= 0 && su >= 0 && cu >= 0 && ml >= 0 && cl >= 0 &&
                 bmin >= 0 && bmax >= 0,
             qPrintable(table.header.join(',')));
    QCOMPARE(table.rows.size(), 2 * variants.size());
    // The variant names (column 0, text) in the order of the rows.
    QFile f(out + "/sensitivity.csv");
    QVERIFY(f.open(QIODevice::ReadOnly | QIODevice::Text));
    QStringList lines = QString::fromUtf8(f.readAll()).split('\n', Qt::SkipEmptyParts);
    lines.removeFirst();
    for (qsizetype k = 0; k < table.rows.size(); ++k) {
        const QList<double>& row = table.rows[k];
        const QString what = lines[k];
        QCOMPARE(lines[k].section(',', 0, 0), variants[k / 2]);
        QCOMPARE(row[th], k % 2 ? 0.040 : 0.025);
        QCOMPARE(row[n], 2.0);
        QVERIFY2(row[mu] > 0 && row[mu] < 1 && row[ml] > 0 && row[ml] < 1, qPrintable(what));
        QVERIFY2(row[su] >= 0, qPrintable(what));
        const QList<double>& base = table.rows[k % 2];
        QVERIFY2(std::abs(row[cu] - (row[mu] - base[mu])) <= 1e-12, qPrintable(what));
        QVERIFY2(std::abs(row[cl] - (row[ml] - base[ml])) <= 1e-12, qPrintable(what));
        QVERIFY2(row[bmin] <= row[bmax] && std::abs(row[bmin]) < 0.01 && std::abs(row[bmax]) < 0.01,
                 qPrintable(what));
    }
    const Csv runs = readCsv(runsPath, 1);
    QVERIFY2(runs.error.isEmpty(), qPrintable(runs.error));
    QCOMPARE(runs.rows.size(), 4 * variants.size());

    // The baseline at 25 mm, recomputed.
    std::vector<double> dU, dl;
    for (int seed : {1, 2}) {
        const QString dir = tmp.filePath(QStringLiteral("run-%1").arg(seed));
        const Result run = runMca(
            {"run", kSourceDir + "/resources/scenes/penetration.json", "--out", dir, "--threads",
             "1", "--set", "penetration.plates.0.thickness=0.025", "--set",
             "solver.automaton_size=1e-3", "--set", "solver.end_time=5e-6", "--set",
             "output.frame_interval=5e-6", "--set", QStringLiteral("solver.seed=%1").arg(seed)});
        QVERIFY2(run.exited(0), qPrintable(run.describe()));
        QString error;
        const QJsonObject s = readJsonObject(dir + "/summary.json", &error);
        QVERIFY2(error.isEmpty(), qPrintable(error));
        dU.push_back(s["velocity_drop_ratio"].toDouble(NAN));
        dl.push_back(s["length_loss_ratio"].toDouble(NAN));
    }
    QVERIFY2(dU[0] != dU[1], "two seeds, two results"); // the scatter reaches the ratio
    const double meanU = 0.5 * (dU[0] + dU[1]), meanL = 0.5 * (dl[0] + dl[1]);
    const double seU = std::abs(dU[0] - dU[1]) / 2.0; // sd / sqrt(2) for two values
    const QList<double>& base25 = table.rows[0];
    QVERIFY2(within(base25[mu], meanU, 1e-12),
             qPrintable(
                 QString("table %1, runs %2").arg(base25[mu], 0, 'g', 17).arg(meanU, 0, 'g', 17)));
    QVERIFY2(within(base25[ml], meanL, 1e-12),
             qPrintable(
                 QString("table %1, runs %2").arg(base25[ml], 0, 'g', 17).arg(meanL, 0, 'g', 17)));
    QVERIFY2(
        within(base25[su], seU, 1e-9),
        qPrintable(QString("table %1, runs %2").arg(base25[su], 0, 'g', 17).arg(seU, 0, 'g', 17)));
}

QTEST_APPLESS_MAIN(tst_Cli)
#include "tst_Cli.moc"

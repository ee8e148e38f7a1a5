// tst_Limits: `mca` at the edges of the machine (issue 20), run as a separate process the way a
// user runs it: a scene too large for the memory (or for --max-memory) is refused before it is
// built, with the estimate and what is available; the estimate is above the peak resident memory
// the kernel measures for the run (wait4's ru_maxrss) and not absurdly so; a file-size limit
// (ulimit -f, a full disk as far as the writes see) and the output directory removed mid-run end
// with exit 1, the file named, nothing left looking complete; SIGTERM and SIGINT mid-run stop
// after a step with exit 143/130, saying so, with a checkpoint of that step that --resume
// continues to the files of a run never stopped, byte for byte. The files are read with Qt and
// h5py (Debian's python3-h5py), not with the code under test.
#include "mca/Run.hpp"

#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QTest>
#include <QThread>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <string>
#include <vector>

extern char** environ;

namespace {

const QString kCli = QStringLiteral(MCA_CLI_PATH);
const QString kSourceDir = QStringLiteral(MCA_SOURCE_DIR);
const QString kPenetration = kSourceDir + QStringLiteral("/resources/scenes/penetration.json");
const QString kPython = QStringLiteral("/usr/bin/python3"); // Debian's, with h5py

// The coarse penetration of tst_Results (d = 1 mm, 40 us, a frame every microsecond).
QStringList coarse() {
    return {"--set",     "solver.automaton_size=1e-3",
            "--set",     "penetration.plates.0.width=0.06",
            "--set",     "penetration.plates.0.thickness=0.01",
            "--set",     "penetration.rod.length=0.04",
            "--set",     "solver.end_time=40e-6",
            "--set",     "output.frame_interval=1e-6",
            "--threads", "1"};
}

struct Result {
    bool finished = false; // ended by itself (not killed by a signal, not timed out)
    int exitCode = -1;
    QString out, err;
    QString describe() const {
        return QStringLiteral("finished %1, exit %2\nstdout:\n%3\nstderr:\n%4")
            .arg(finished ? "yes" : "no")
            .arg(exitCode)
            .arg(out, err);
    }
};

Result finish(QProcess& p, int timeoutMs = 240000) {
    Result r;
    r.finished = p.waitForFinished(timeoutMs) && p.exitStatus() == QProcess::NormalExit;
    if (p.state() != QProcess::NotRunning) {
        p.kill();
        p.waitForFinished(5000);
    }
    r.exitCode = p.exitCode();
    r.out = QString::fromUtf8(p.readAllStandardOutput());
    r.err = QString::fromUtf8(p.readAllStandardError());
    return r;
}

Result runProgram(const QString& program, const QStringList& args) {
    QProcess p;
    p.setProgram(program);
    p.setArguments(args);
    p.setWorkingDirectory(kSourceDir);
    p.start();
    if (!p.waitForStarted(30000)) {
        Result r;
        r.err = "cannot start " + program + ": " + p.errorString();
        return r;
    }
    return finish(p);
}

Result runMca(const QStringList& args) {
    return runProgram(kCli, args);
}

QByteArray readBytes(const QString& path) {
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) return {};
    return f.readAll();
}

QJsonObject readJson(const QString& path) {
    return QJsonDocument::fromJson(readBytes(path)).object();
}

// Runs `mca args...` to its end and returns its exit code and the peak resident memory the
// kernel measured for it (ru_maxrss of wait4, bytes); -1 when it did not start or exit.
std::pair<int, double> runMeasured(const QStringList& args) {
    std::vector<std::string> words{kCli.toStdString()};
    for (const QString& a : args) words.push_back(a.toStdString());
    std::vector<char*> argv;
    for (auto& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) return {-1, 0.0};
    int status = 0;
    rusage ru{};
    if (wait4(pid, &status, 0, &ru) != pid || !WIFEXITED(status)) return {-1, 0.0};
    return {WEXITSTATUS(status), static_cast<double>(ru.ru_maxrss) * 1024.0};
}

// "about 123 MiB of memory" in mca validate's line, in bytes.
double estimateOf(const QString& line) {
    const QRegularExpression re(QStringLiteral("about ([0-9.]+) (B|KiB|MiB|GiB|TiB) of memory"));
    const auto m = re.match(line);
    if (!m.hasMatch()) return -1.0;
    const QStringList units{"B", "KiB", "MiB", "GiB", "TiB"};
    double v = m.captured(1).toDouble();
    for (qsizetype k = 0; k < units.indexOf(m.captured(2)); ++k) v *= 1024.0;
    return v;
}

QStringList partialFiles(const QString& dir) {
    return QDir(dir).entryList({QStringLiteral("*.partial")}, QDir::Files);
}

// h5py: whether results.h5 in dir records a final state hash (a finished run's file).
Result finalHashOf(const QString& dir) {
    return runProgram(kPython, {"-c", QString("import h5py\nf = h5py.File('%1/results.h5', 'r', "
                                              "swmr=True)\nprint('final_state_hash' in "
                                              "f['provenance'].attrs)")
                                          .arg(dir)});
}

// Starts `mca run` on the coarse penetration (with a checkpoint every 0.2 s) into dir and waits
// until results.h5 holds its first frames.
bool startRun(QProcess& p, const QString& dir, const QStringList& extra = {}) {
    p.setProgram(kCli);
    p.setArguments(QStringList{"run", kPenetration, "--out", dir} + coarse() +
                   QStringList{"--set", "output.checkpoint_interval=0.2"} + extra);
    p.setWorkingDirectory(kSourceDir);
    p.start();
    if (!p.waitForStarted(30000)) return false;
    for (int k = 0; k < 12000 && !QFile::exists(dir + "/checkpoint-a.h5"); ++k) {
        if (p.state() == QProcess::NotRunning) return false;
        QThread::msleep(5);
    }
    return QFile::exists(dir + "/checkpoint-a.h5");
}

} // namespace

class TestLimits : public QObject {
    Q_OBJECT

private:
    QTemporaryDir tmp_;

private slots:
    void initTestCase() { QVERIFY(tmp_.isValid()); }

    // A scene of about 4e12 automata (d = 50 nm, which the schema allows): exit 2 at once, the
    // estimate and what is available named, nothing created; the same for mca validate.
    void tooLargeForTheMachine() {
        const QString out = tmp_.filePath("huge");
        for (const char* cmd : {"run", "validate"}) {
            QStringList args{cmd, kPenetration, "--set", "solver.automaton_size=5e-8"};
            if (QString(cmd) == "run") args += {"--out", out};
            const Result r = runMca(args);
            QVERIFY2(r.finished && r.exitCode == 2, qPrintable(r.describe()));
            QVERIFY2(r.err.contains("needs about") && r.err.contains("of memory") &&
                         r.err.contains("automata") && r.err.contains("available:") &&
                         r.err.contains("solver.automaton_size = 5e-08"),
                     qPrintable(r.err));
            // A figure in TiB for 4e12 automata (at >= 200 bytes each: >= 700 TiB).
            const QRegularExpression tib(QStringLiteral("needs about ([0-9.]+) (TiB|PiB)"));
            QVERIFY2(tib.match(r.err).hasMatch(), qPrintable(r.err));
        }
        QVERIFY2(!QFile::exists(out), "the refused run created its output directory");
    }

    // --max-memory: below the estimate, refused naming the limit; above it, the run goes ahead.
    // A size that is not one: exit 2 naming it.
    void maxMemory() {
        Result r = runMca(QStringList{"run", kPenetration, "--max-memory", "20M"} + coarse());
        QVERIFY2(r.finished && r.exitCode == 2, qPrintable(r.describe()));
        QVERIFY2(r.err.contains("--max-memory") && r.err.contains("available: 20 MiB"),
                 qPrintable(r.err));
        r = runMca(QStringList{"validate", kPenetration, "--max-memory", "20M"} +
                   coarse().mid(0, 8));
        QVERIFY2(r.finished && r.exitCode == 2, qPrintable(r.describe()));
        r = runMca(QStringList{"validate", kPenetration, "--max-memory", "8GiB"} +
                   coarse().mid(0, 8));
        QVERIFY2(r.finished && r.exitCode == 0, qPrintable(r.describe()));
        r = runMca({"validate", kPenetration, "--max-memory", "lots"});
        QVERIFY2(r.finished && r.exitCode == 2, qPrintable(r.describe()));
        QVERIFY2(r.err.contains("lots"), qPrintable(r.err));
    }

    // The estimate against the kernel's count: the peak resident memory of `mca run --out` (frames,
    // checkpoints, the writer's thread) is below it, and above a third of it, for the shipped
    // penetration at 0.5 mm (about 22 000 automata) and at 0.25 mm (about 88 000), and the chain.
    void estimateBoundsThePeak_data() {
        QTest::addColumn<QString>("scene");
        QTest::addColumn<QStringList>("sets");
        QTest::newRow("penetration 0.5 mm")
            << kPenetration
            << QStringList{"solver.end_time=0.4e-6", "output.frame_interval=0.1e-6"};
        QTest::newRow("penetration 0.25 mm")
            << kPenetration
            << QStringList{"solver.automaton_size=0.25e-3", "solver.end_time=0.2e-6",
                           "output.frame_interval=0.05e-6"};
        QTest::newRow("chain 200000")
            << kSourceDir + "/resources/scenes/chain-linear.json"
            << QStringList{"chain.automata=200000", "solver.end_time=1e-7"};
    }
    void estimateBoundsThePeak() {
#if defined(__SANITIZE_ADDRESS__)
        QSKIP("AddressSanitizer's shadow memory and redzones are in the peak; the estimate is of "
              "a release build");
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
        QSKIP("AddressSanitizer's shadow memory and redzones are in the peak; the estimate is of "
              "a release build");
#endif
#endif
        QFETCH(QString, scene);
        QFETCH(QStringList, sets);
        QStringList setArgs;
        for (const QString& s : sets) setArgs += {"--set", s};
        const Result v = runMca(QStringList{"validate", scene} + setArgs);
        QVERIFY2(v.finished && v.exitCode == 0, qPrintable(v.describe()));
        const double estimate = estimateOf(v.out);
        QVERIFY2(estimate > 0, qPrintable(v.out));
        const QString out =
            tmp_.filePath(QString("peak-%1").arg(QTest::currentDataTag())).replace(' ', '-');
        const auto [code, peak] =
            runMeasured(QStringList{"run", scene, "--out", out, "--threads", "2"} + setArgs);
        QCOMPARE(code, 0);
        qInfo("%s: estimate %.1f MiB, peak resident %.1f MiB (%.2f of the estimate)",
              QTest::currentDataTag(), estimate / 1048576.0, peak / 1048576.0, peak / estimate);
        QVERIFY2(peak < estimate,
                 qPrintable(QString("peak %1 B above the estimate %2 B").arg(peak).arg(estimate)));
        QVERIFY2(peak > estimate / 3, qPrintable(QString("peak %1 B below a third of the estimate "
                                                         "%2 B")
                                                     .arg(peak)
                                                     .arg(estimate)));
    }

    // ulimit -f 64 (64 KiB per file; writes beyond fail with EFBIG as on a full disk): exit 1,
    // the file and the reason named; no summary.json, no history.csv or automata.csv under their
    // final names, results.h5 without a final state hash, no results.xdmf.
    void fileSizeLimit() {
        const QString dir = tmp_.filePath("full");
        QStringList cmd{kCli, "run", kPenetration, "--out", dir};
        cmd += coarse();
        QString line = "ulimit -f 64 && exec";
        for (const QString& c : cmd) line += " '" + c + "'";
        const Result r = runProgram("/bin/bash", {"-c", line});
        QVERIFY2(r.finished && r.exitCode == 1, qPrintable(r.describe()));
        QVERIFY2(r.err.contains("File too large") && r.err.contains(dir), qPrintable(r.err));
        QVERIFY2(!r.err.contains("internal error"), qPrintable(r.err));
        for (const char* f : {"summary.json", "history.csv", "automata.csv", "results.xdmf"})
            QVERIFY2(!QFile::exists(dir + "/" + f), f);
        QVERIFY(QFile::exists(dir + "/scene.json")); // the input, whole, written first
        if (QFile::exists(dir + "/results.h5") && QFile::exists(kPython)) {
            const Result h = finalHashOf(dir);
            // h5py may not open a file cut off by the limit at all; if it does, no final hash.
            if (h.finished && h.exitCode == 0) QCOMPARE(h.out.trimmed(), QString("False"));
        }
    }

    // The output directory removed mid-run (root writes into a read-only directory, so CI's
    // root cannot test chmod): exit 1, naming the file that could not be written.
    void directoryRemovedMidRun() {
        const QString dir = tmp_.filePath("removed");
        QProcess p;
        QVERIFY2(startRun(p, dir), "the run did not start writing");
        QVERIFY(QDir(dir).removeRecursively());
        const Result r = finish(p);
        QVERIFY2(r.finished && r.exitCode == 1, qPrintable(r.describe()));
        QVERIFY2(r.err.contains(dir) && r.err.contains("No such file or directory"),
                 qPrintable(r.err));
        QVERIFY2(!r.err.contains("internal error"), qPrintable(r.err));
        QVERIFY(!QFile::exists(dir + "/summary.json"));
    }

    // Before the run: an --out below a regular file, exit 2 before anything is computed.
    void unwritableDirectory() {
        const QString file = tmp_.filePath("a-file");
        {
            QFile f(file);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write("x");
        }
        const Result r =
            runMca(QStringList{"run", kPenetration, "--out", file + "/out"} + coarse());
        QVERIFY2(r.finished && r.exitCode == 2, qPrintable(r.describe()));
        QVERIFY2(r.err.contains(file + "/out") && r.err.contains("cannot create"),
                 qPrintable(r.err));
    }

    // SIGTERM (and SIGINT) mid-run: exit 143 (130), saying so and how to continue; no summary.json,
    // history.csv still .partial, results.h5 without a final hash; --resume then ends with the
    // files of a run never stopped (summary aside its cost, history.csv byte for byte).
    void stopSignal_data() {
        QTest::addColumn<int>("sig");
        QTest::addColumn<int>("code");
        QTest::addColumn<QString>("name");
        QTest::newRow("SIGTERM") << int(SIGTERM) << 143 << "SIGTERM";
        QTest::newRow("SIGINT") << int(SIGINT) << 130 << "SIGINT";
    }
    void stopSignal() {
        QFETCH(int, sig);
        QFETCH(int, code);
        QFETCH(QString, name);
        const QString full = tmp_.filePath("never-stopped");
        if (!QFile::exists(full + "/summary.json")) {
            const Result f = runMca(QStringList{"run", kPenetration, "--out", full} + coarse());
            QVERIFY2(f.finished && f.exitCode == 0, qPrintable(f.describe()));
        }
        const QString dir = tmp_.filePath("stopped-" + name);
        QProcess p;
        QVERIFY2(startRun(p, dir), "the run did not start writing");
        QVERIFY(::kill(static_cast<pid_t>(p.processId()), sig) == 0);
        const Result r = finish(p, 60000);
        QVERIFY2(r.finished && r.exitCode == code, qPrintable(r.describe()));
        QVERIFY2(r.err.contains("stopped by " + name) && r.err.contains("--resume " + dir),
                 qPrintable(r.err));
        QVERIFY2(!QFile::exists(dir + "/summary.json"), "an interrupted run looks finished");
        QVERIFY(!QFile::exists(dir + "/history.csv"));
        QVERIFY(QFile::exists(dir + "/history.csv.partial"));
        if (QFile::exists(kPython)) {
            const Result h = finalHashOf(dir);
            QVERIFY2(h.finished && h.exitCode == 0, qPrintable(h.describe()));
            QCOMPARE(h.out.trimmed(), QString("False"));
        }
        const Result resumed = runMca({"run", "--resume", dir, "--threads", "1"});
        QVERIFY2(resumed.finished && resumed.exitCode == 0, qPrintable(resumed.describe()));
        QVERIFY(partialFiles(dir).isEmpty());
        QCOMPARE(readBytes(dir + "/history.csv"), readBytes(full + "/history.csv"));
        QCOMPARE(readBytes(dir + "/automata.csv"), readBytes(full + "/automata.csv"));
        const QJsonObject a = readJson(full + "/summary.json"), b = readJson(dir + "/summary.json");
        QVERIFY(!a.isEmpty());
        QCOMPARE(b.keys(), a.keys());
        for (const QString& key : a.keys())
            if (!mca::isMachineSummaryKey(key.toStdString()))
                QVERIFY2(a[key] == b[key], qPrintable("summary differs: " + key));
    }
};

QTEST_GUILESS_MAIN(TestLimits)
#include "tst_Limits.moc"

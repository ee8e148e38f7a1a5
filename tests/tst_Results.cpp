// tst_Results: results.h5, checkpoints, --resume and the export, through the CLI and read back by
// independent readers: h5py (Debian's python3-h5py under /usr/bin/python3), ParaView's own
// XDMFReader and VTK's vtkXMLPolyDataReader (pvpython, Debian's paraview/python3-paraview), and
// the run's own CSV files. The bit-exact restart: a run killed with SIGKILL after a checkpoint and
// resumed ends with the same state hash, the same summary (cost aside), the same history.csv and
// automata.csv, byte for byte, as a run that was never stopped.
#include "CoarseScenes.hpp"

#include "Results.hpp"
#include "mca/Measures.hpp"
#include "mca/Run.hpp"
#include "mca/SceneBuilder.hpp"
#include "mca/Simulation.hpp"

#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QThread>

namespace {

const QString kCli = QStringLiteral(MCA_CLI_PATH);
const QString kSourceDir = QStringLiteral(MCA_SOURCE_DIR);
const QString kScripts = kSourceDir + QStringLiteral("/tests/results/");
const QString kPenetration = kSourceDir + QStringLiteral("/resources/scenes/penetration.json");
const QString kPython = QStringLiteral("/usr/bin/python3"); // Debian's, with h5py

// The coarse penetration (CoarseScenes.hpp) on the command line, frames every microsecond, at a
// quarter of the shipped scene's time step (0.15 of the stable limit against 0.6): about a second
// of one core here, so that resumeIsBitExact's kill lands well inside the run whatever the
// machine's speed (at the shipped step it took 0.36 s, and the kill at 0.55 s came after the end).
QStringList coarse() {
    return {"--set",     "solver.automaton_size=1e-3",
            "--set",     "solver.time_step_factor=0.15",
            "--set",     "penetration.plates.0.width=0.06",
            "--set",     "penetration.plates.0.thickness=0.01",
            "--set",     "penetration.rod.length=0.04",
            "--set",     "solver.end_time=40e-6",
            "--set",     "output.frame_interval=1e-6",
            "--threads", "1"};
}

struct Result {
    bool finished = false;
    int exitCode = -1;
    QString out, err;
    QString describe() const {
        return QStringLiteral("finished %1, exit %2\nstdout:\n%3\nstderr:\n%4")
            .arg(finished ? "yes" : "no")
            .arg(exitCode)
            .arg(out, err);
    }
};

Result runProgram(const QString& program, const QStringList& args, int timeoutMs = 240000) {
    QProcess p;
    p.setProgram(program);
    p.setArguments(args);
    p.setWorkingDirectory(kSourceDir);
    p.start();
    Result r;
    if (!p.waitForStarted(30000)) {
        r.err = "cannot start " + program + ": " + p.errorString();
        return r;
    }
    r.finished = p.waitForFinished(timeoutMs) && p.exitStatus() == QProcess::NormalExit;
    if (!r.finished) {
        p.kill();
        p.waitForFinished(5000);
    }
    r.exitCode = p.exitCode();
    r.out = QString::fromUtf8(p.readAllStandardOutput());
    r.err = QString::fromUtf8(p.readAllStandardError());
    return r;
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

// What a resumed run may differ in: the cost of the run, measured in wall-clock time, and the
// threads it ran on (and what they did at a barrier).
bool isCost(const QString& key) {
    return mca::isMachineSummaryKey(key.toStdString());
}

} // namespace

class TestResults : public QObject {
    Q_OBJECT

private:
    QTemporaryDir tmp_;
    QString full_; // an uninterrupted run

private slots:
    void initTestCase() {
        QVERIFY(tmp_.isValid());
        full_ = tmp_.filePath("full");
        const Result r = runMca(QStringList{"run", kPenetration, "--out", full_} + coarse());
        QVERIFY2(r.finished && r.exitCode == 0, qPrintable(r.describe()));
    }

    // h5py reads the frames; the last equals automata.csv within float32 precision; the history
    // datasets equal history.csv, the broken pairs summary.json's count (check_frames.py).
    void h5pyReadsTheFrames() {
        QVERIFY2(QFile::exists(kPython), "Debian's /usr/bin/python3 (with python3-h5py) needed");
        const Result r = runProgram(kPython, {kScripts + "check_frames.py", full_});
        QVERIFY2(r.finished && r.exitCode == 0, qPrintable(r.describe()));
        QVERIFY(r.out.startsWith("ok: 41 frames"));
    }

    // Writing frames (which computes the von Mises stress where the step does not) leaves the
    // bits of the run alone: the same final state hash with results.h5 and without any file.
    void framesLeaveTheBitsAlone() {
        mca::SceneDesc scene = coarsePenetration();
        scene.solver.endTime = 8e-6;
        scene.output.frameInterval = 0.2e-6;
        // The same scene stepped bare, no recorder, no files.
        const auto sim = mca::buildSimulation(scene);
        while (!mca::reachedEndTime(*sim, scene.solver.endTime) && !sim->stopped()) sim->step();
        char bare[24];
        std::snprintf(bare, sizeof bare, "%016llx",
                      static_cast<unsigned long long>(sim->stateHash()));
        QTemporaryDir dir;
        mca::results::ResultsWriter writer(dir.path().toStdString());
        mca::RunOptions withFiles;
        withFiles.outDir = dir.path().toStdString();
        withFiles.overwrite = true;
        withFiles.output = &writer;
        const mca::RunReport b = mca::runScene(scene, withFiles);
        QVERIFY(writer.framesWritten() >= 40);
        QVERIFY(writer.failure().empty());
        QCOMPARE(b.summary["steps"].get<std::int64_t>(), sim->steps());
        const mca::results::ResultsReader r(dir.filePath("results.h5").toStdString());
        QCOMPARE(QString::fromStdString(r.finalStateHash()), QString(bare));
    }

    // SIGKILL after a checkpoint: the file opens (h5py, plain and SWMR; our reader); --resume
    // finishes the run with the same bits as the uninterrupted one.
    void resumeIsBitExact() {
        const QString dir = tmp_.filePath("killed");
        QProcess p;
        p.setProgram(kCli);
        p.setArguments(QStringList{"run", kPenetration, "--out", dir} + coarse() +
                       QStringList{"--set", "output.checkpoint_interval=0.2"});
        p.setWorkingDirectory(kSourceDir);
        p.start();
        QVERIFY(p.waitForStarted(30000));
        const QString slotA = dir + "/checkpoint-a.h5";
        for (int k = 0; k < 12000 && !QFile::exists(slotA); ++k) QThread::msleep(5);
        QVERIFY2(QFile::exists(slotA), "no checkpoint appeared");
        QThread::msleep(150); // a few frames past the checkpoint, cut back on resume
        p.kill();             // SIGKILL
        QVERIFY(p.waitForFinished(10000));
        QCOMPARE(p.exitStatus(), QProcess::CrashExit);
        QVERIFY2(!QFile::exists(dir + "/summary.json"), "the run ended before the kill");
        QVERIFY(QFile::exists(dir + "/history.csv.partial"));

        // The killed run's file opens (as a SWMR reader: its superblock still says a writer has
        // it open, which h5clear -s or --resume clears), with every frame written before the kill.
        {
            const Result o = runProgram(
                kPython, QStringList{kScripts + "open_swmr.py", dir + "/results.h5", "swmr"});
            QVERIFY2(o.finished && o.exitCode == 0, qPrintable(o.describe()));
            QVERIFY(o.out.trimmed().toInt() >= 1);
        }
        {
            const mca::results::ResultsReader killed((dir + "/results.h5").toStdString());
            QVERIFY(killed.frames() >= 1);
            QVERIFY(killed.frames() < 41);
        }

        const Result r = runMca({"run", "--resume", dir, "--threads", "1"});
        QVERIFY2(r.finished && r.exitCode == 0, qPrintable(r.describe()));
        QVERIFY2(r.err.contains("resuming"), qPrintable(r.err));

        const QJsonObject a = readJson(full_ + "/summary.json"),
                          b = readJson(dir + "/summary.json");
        QVERIFY(!a.isEmpty() && !b.isEmpty());
        QCOMPARE(b.keys(), a.keys());
        for (const QString& key : a.keys())
            if (!isCost(key)) QVERIFY2(a[key] == b[key], qPrintable("summary differs: " + key));
        QCOMPARE(readBytes(dir + "/history.csv"), readBytes(full_ + "/history.csv"));
        QCOMPARE(readBytes(dir + "/automata.csv"), readBytes(full_ + "/automata.csv"));
        QVERIFY(!readBytes(full_ + "/automata.csv").isEmpty());

        // The resumed results.h5 is the uninterrupted one's: same frames, same bits.
        const mca::results::ResultsReader ra((full_ + "/results.h5").toStdString());
        const mca::results::ResultsReader rb((dir + "/results.h5").toStdString());
        QCOMPARE(rb.frames(), ra.frames());
        QVERIFY(!ra.finalStateHash().empty());
        QCOMPARE(rb.finalStateHash(), ra.finalStateHash()); // the bits of the final state
        QVERIFY(rb.frameSteps() == ra.frameSteps());
        for (std::size_t k : {std::size_t{0}, ra.frames() / 2, ra.frames() - 1})
            for (const char* f : {"position", "pressure", "damage"})
                QVERIFY2(rb.read(f, k) == ra.read(f, k), f);
        QVERIFY(rb.brokenStep() == ra.brokenStep());
        QVERIFY(rb.history("rod_velocity_m_s") == ra.history("rod_velocity_m_s"));
        const Result check = runProgram(kPython, {kScripts + "check_frames.py", dir});
        QVERIFY2(check.finished && check.exitCode == 0, qPrintable(check.describe()));
    }

    // --resume without a checkpoint, with another scene's, with a damaged one; results files that
    // are not ours, of another version, truncated or missing a dataset: exit 2, saying so.
    void badInput() {
        const QString empty = tmp_.filePath("empty");
        QVERIFY(QDir().mkpath(empty));
        QFile::copy(full_ + "/scene.json", empty + "/scene.json");
        Result r = runMca({"run", "--resume", empty});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains("no usable checkpoint"), qPrintable(r.err));

        // Another scene: the shipped penetration at its own size is not the coarse one.
        r = runMca({"run", kPenetration, "--resume", full_});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains("of another scene"), qPrintable(r.err));

        const QString damaged = tmp_.filePath("damaged");
        QVERIFY(QDir().mkpath(damaged));
        QFile::copy(full_ + "/scene.json", damaged + "/scene.json");
        QByteArray ck = readBytes(full_ + "/checkpoint-a.h5");
        QVERIFY(ck.size() > 1000);
        {
            QFile f(damaged + "/checkpoint-a.h5");
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write(ck.left(ck.size() / 2));
        }
        r = runMca({"run", "--resume", damaged});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains("checkpoint-a.h5") && r.err.contains("no usable checkpoint"),
                 qPrintable(r.err));

        auto exportOf = [&](const QString& name, const QByteArray& bytes) {
            const QString d = tmp_.filePath(name);
            QDir().mkpath(d);
            QFile f(d + "/results.h5");
            f.open(QIODevice::WriteOnly);
            f.write(bytes);
            f.close();
            return runMca({"export", d, "--vtp", d + "/vtp"});
        };
        const QByteArray whole = readBytes(full_ + "/results.h5");
        r = exportOf("foreign", "time,x\n0,1\n");
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains("foreign/results.h5") && r.err.contains("not an HDF5 file"),
                 qPrintable(r.err));
        r = exportOf("truncated", whole.left(whole.size() * 6 / 10));
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains("truncated/results.h5"), qPrintable(r.err));
        QVERIFY(!QFile::exists(tmp_.filePath("truncated/vtp/results.pvd")));

        // Another schema version, and a missing dataset (edited by h5py).
        for (const auto& [name, edit, says] :
             {std::tuple{"version", "f.attrs['schema_version'] = 99", "schema version 99"},
              std::tuple{"missing", "del f['connectivity/lattice_pairs']",
                         "missing connectivity/lattice_pairs"},
              std::tuple{"other", "f.attrs['schema'] = 'somebody-else'", "somebody-else"}}) {
            exportOf(name, whole);
            const QString path = tmp_.filePath(QString(name) + "/results.h5");
            const Result e = runProgram(
                kPython,
                {"-c",
                 QString("import h5py\nf = h5py.File('%1', 'r+')\n%2\nf.close()").arg(path, edit)});
            QVERIFY2(e.finished && e.exitCode == 0, qPrintable(e.describe()));
            r = runMca({"export", tmp_.filePath(name), "--vtp", tmp_.filePath(name) + "/vtp"});
            QCOMPARE(r.exitCode, 2);
            QVERIFY2(r.err.contains(says) && r.err.contains(path), qPrintable(r.err));
        }
    }

    // VTK's XML PolyData reader (python3-vtk9) reads the exported .vtp files: the pressure's
    // range at two times is h5py's.
    void vtkReadsTheVtp() {
        const QString vtp = tmp_.filePath("vtp");
        Result r = runMca({"export", full_, "--vtp", vtp});
        QVERIFY2(r.finished && r.exitCode == 0, qPrintable(r.describe()));
        QVERIFY(r.out.contains("41 frames"));
        r = runMca({"export", full_, "--vtp", vtp});
        QCOMPARE(r.exitCode, 2); // never over an earlier export
        QVERIFY2(r.err.contains("already holds an export"), qPrintable(r.err));
        const QStringList v = pressureRanges();
        QCOMPARE(v.size(), 8);
        const Result check = runProgram(kPython, QStringList{kScripts + "check_vtp.py", vtp} +
                                                     v.mid(2) + v.mid(0, 2));
        QVERIFY2(check.finished && check.exitCode == 0, qPrintable(check.describe()));
        QVERIFY(check.out.contains("vtp ok"));
    }

    // ParaView's XDMFReader (pvpython) opens results.xdmf and reads the pressure's range at two
    // times as h5py reads it. Debian 12's python3-paraview cannot be installed beside
    // libvtk9-dev (they conflict): the CI job runs this function last, after installing it
    // (scripts/paraview-check.sh, MCA_REQUIRE_PVPYTHON=1); elsewhere it is skipped.
    void paraviewReadsTheXdmf() {
        const QString pvpython = QStandardPaths::findExecutable("pvpython");
        if (pvpython.isEmpty()) {
            QVERIFY2(qEnvironmentVariableIsEmpty("MCA_REQUIRE_PVPYTHON"),
                     "pvpython (python3-paraview) required but not found");
            QSKIP("no pvpython (python3-paraview conflicts with libvtk9-dev in Debian 12; "
                  "scripts/paraview-check.sh runs this)");
        }
        const QStringList v = pressureRanges();
        QCOMPARE(v.size(), 8);
        const Result pv = runProgram(pvpython, QStringList{"--force-offscreen-rendering",
                                                           kScripts + "check_xdmf.py", full_} +
                                                   v.mid(2) + v.mid(0, 2));
        QVERIFY2(pv.finished && pv.exitCode == 0, qPrintable(pv.describe()));
        QVERIFY(pv.out.contains("xdmf ok"));
    }

private:
    // h5py's "frames automata t1 lo1 hi1 t2 lo2 hi2" of the full run (frame 1 and the last).
    QStringList pressureRanges() {
        const Result range = runProgram(kPython, {kScripts + "pressure_range.py", full_});
        if (!range.finished || range.exitCode != 0) return {range.describe()};
        return range.out.trimmed().split(' ');
    }
};

QTEST_APPLESS_MAIN(TestResults)
#include "tst_Results.moc"

// LiveBench: the two phases and the table (see the header).
#include "LiveBench.hpp"

#include "GraphicsSetup.hpp"
#include "MainWindow.hpp"
#include "RunController.hpp"
#include "SceneDocument.hpp"
#include "ViewPanel.hpp"
#include "VtkView.hpp"

#include "mca/SceneIO.hpp"
#include "mca/SolverRunner.hpp"

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QSet>
#include <QThread>

#include <algorithm>
#include <map>
#include <numeric>

#include <unistd.h>

namespace mca::ui {

EventLoopProbe::EventLoopProbe(int intervalMs, QObject* parent)
    : QObject(parent), intervalMs_(intervalMs) {
    timer_.setTimerType(Qt::PreciseTimer);
    timer_.setInterval(intervalMs);
    connect(&timer_, &QTimer::timeout, this, [this] {
        const qint64 now = clock_.nsecsElapsed();
        if (lastNs_ > 0) lateMs_.push_back(std::max(0.0, (now - lastNs_) * 1e-6 - intervalMs_));
        lastNs_ = now;
    });
}

void EventLoopProbe::start() {
    lateMs_.clear();
    lastNs_ = 0;
    clock_.start();
    timer_.start();
}

void EventLoopProbe::stop() { timer_.stop(); }

double EventLoopProbe::meanMs() const {
    return lateMs_.empty() ? 0.0
                           : std::accumulate(lateMs_.begin(), lateMs_.end(), 0.0) / lateMs_.size();
}

double EventLoopProbe::maxMs() const {
    return lateMs_.empty() ? 0.0 : *std::max_element(lateMs_.begin(), lateMs_.end());
}

double EventLoopProbe::percentileMs(double p) const {
    if (lateMs_.empty()) return 0.0;
    std::vector<double> v = lateMs_;
    std::sort(v.begin(), v.end());
    const auto k = static_cast<std::size_t>(std::clamp(p / 100.0, 0.0, 1.0) * (v.size() - 1));
    return v[k];
}

namespace {

// CPU seconds (user + system) of each thread of this process, by thread id (Linux /proc).
std::map<int, double> threadCpuSeconds() {
    std::map<int, double> cpu;
    const double tick = static_cast<double>(sysconf(_SC_CLK_TCK));
    for (const QString& tid : QDir("/proc/self/task").entryList(QDir::Dirs | QDir::NoDotAndDotDot)) {
        QFile f("/proc/self/task/" + tid + "/stat");
        if (!f.open(QIODevice::ReadOnly)) continue;
        const QByteArray line = f.readAll();
        // Fields after the ")" that closes the thread's name: state is field 3, utime 14, stime 15.
        const QList<QByteArray> rest = line.mid(line.lastIndexOf(')') + 2).split(' ');
        if (rest.size() > 12) cpu[tid.toInt()] = (rest[11].toDouble() + rest[12].toDouble()) / tick;
    }
    return cpu;
}

// The CPU time a phase used: the solver's (the threads born during the phase: the solver thread
// and its OpenMP workers) and every other thread's (the GUI thread, llvmpipe's rasterisers, Qt's),
// s. Threads that ended during the phase are not counted.
struct CpuSplit {
    double solver = 0.0, others = 0.0;
};
CpuSplit cpuSince(const std::map<int, double>& before) {
    CpuSplit split;
    for (const auto& [tid, cpu] : threadCpuSeconds()) {
        const auto it = before.find(tid);
        if (it == before.end()) split.solver += cpu;
        else split.others += cpu - it->second;
    }
    return split;
}

QString loadAverage() {
    QFile f("/proc/loadavg");
    if (!f.open(QIODevice::ReadOnly)) return "?";
    return QString::fromLatin1(f.readAll()).section(' ', 0, 2);
}

void spin(double seconds) {
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < seconds * 1000.0) {
        QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
        QThread::msleep(1);
    }
}

} // namespace

int runLiveBench(const QString& scenePath, double seconds, QTextStream& out) {
    QString why;
    if (!haveXDisplay(&why)) {
        out << why << "\n";
        return 1;
    }
    Json doc;
    try {
        if (scenePath.isEmpty()) {
            doc = sceneTypeUi("chain").defaultDocument();
            doc["name"] = "bench-live chain";
            doc["chain"]["automata"] = 50000;
            doc["solver"]["end_time"] = 1.0;
        } else {
            doc = Json::parse(sceneToJson(loadScene(scenePath.toStdString())));
        }
    } catch (const std::exception& e) {
        out << e.what() << "\n";
        return 2;
    }
    const SceneDesc scene = parseScene(doc.dump(), "bench-live");

    // Phase 1: the solver with a 30 Hz reader and nothing else.
    // Besides the wall-clock throughput, the solver thread's CPU time is read (Linux /proc): the
    // automaton-steps per CPU second of the solver thread show what the live view costs the solver
    // itself (publishing the snapshots, caches), apart from the cores that other programs take on
    // a busy machine; the solver's share of a core and the CPU the rest of the program used (the
    // GUI thread, llvmpipe, Qt) show the competition for the cores.
    double aloneRate = 0.0, aloneEfficiency = 0.0, aloneShare = 0.0;
    const QString loadBefore = loadAverage();
    {
        const auto cpu0 = threadCpuSeconds();
        QElapsedTimer t;
        t.start();
        RunnerOptions alone;
        alone.threads = MainWindow::solverThreads(); // as in the window: the comparison is fair
        SolverRunner runner(scene, alone);
        while (t.elapsed() < seconds * 1000.0) {
            runner.takeNewest();
            QThread::msleep(33);
        }
        runner.takeNewest();
        const CpuSplit cpu = cpuSince(cpu0);
        const Snapshot& s = runner.snapshot();
        aloneRate = s.automatonStepsPerSecond;
        aloneEfficiency = cpu.solver > 0 ? static_cast<double>(s.automata()) * s.step / cpu.solver : 0.0;
        aloneShare = cpu.solver / (t.elapsed() * 1e-3);
    }

    // Phases 2 and 3: the main window with the live view and plots, the solver at normal
    // priority, then at a lower one (nice 5, the window's default).
    out << "bench-live: " << QString::fromStdString(scene.name) << ", " << seconds
        << " s per phase, " << QThread::idealThreadCount() << " cores, load average " << loadBefore
        << ", llvmpipe threads " << qEnvironmentVariable("LP_NUM_THREADS", "(default)") << "\n";
    out << QString("%1 %2\n").arg("solver alone (30 Hz reader), automaton-steps/s:", -50)
               .arg(aloneRate, 0, 'g', 4);
    out << QString("  %1 %2 (%3 cores)\n")
               .arg("per solver CPU second (its threads):", -48).arg(aloneEfficiency, 0, 'g', 4)
               .arg(aloneShare, 0, 'f', 2);
    constexpr int kLowerPriority = 5; // the window's default (kSolverNiceness), last
    for (const int nice : {0, kLowerPriority}) {
        MainWindow window;
        window.setSolverNiceness(nice);
        window.setAsker([](auto&&...) { return QMessageBox::Discard; });
        window.resize(1280, 820);
        window.show();
        window.document()->reset(doc);
        spin(0.5); // let the window map and the GL context initialise
        std::vector<double> frames;
        QObject::connect(window.viewPanel()->view(), &VtkView::framePainted,
                         [&frames](double s) { frames.push_back(s * 1e3); });
        EventLoopProbe probe;
        const auto cpu0 = threadCpuSeconds();
        QElapsedTimer wall;
        wall.start();
        window.startRun();
        probe.start();
        spin(seconds);
        probe.stop();
        const CpuSplit cpu = cpuSince(cpu0);
        const double wallSeconds = wall.elapsed() * 1e-3;
        const Snapshot* s = window.runController()->snapshot();
        const double liveRate = s ? s->automatonStepsPerSecond : 0.0;
        const double efficiency =
            s && cpu.solver > 0 ? static_cast<double>(s->automata()) * s->step / cpu.solver : 0.0;
        const std::size_t automata = s ? s->automata() : 0;
        window.runController()->stop();
        spin(0.2);
        const double frameMean = frames.empty() ? 0.0
                                                : std::accumulate(frames.begin(), frames.end(), 0.0) /
                                                      static_cast<double>(frames.size());
        const double frameMax = frames.empty() ? 0.0 : *std::max_element(frames.begin(), frames.end());
        VtkView* view = window.viewPanel()->view();
        out << QString("live view, solver nice %1%6: %2 automata, view %3x%4 px, OpenGL %5\n")
                   .arg(nice).arg(automata).arg(view->width()).arg(view->height())
                   .arg(view->glRenderer())
                   .arg(nice == MainWindow::kSolverNiceness ? " (the window's default)" : "");
        out << QString("  %1 %2 (%3 %4 than alone)\n").arg("solver automaton-steps/s:", -48)
                   .arg(liveRate, 0, 'g', 4)
                   .arg(std::abs(100.0 * (1.0 - liveRate / aloneRate)), 0, 'f', 1)
                   .arg(liveRate <= aloneRate ? "% fewer" : "% more");
        out << QString("  %1 %2 (%3 %4 than alone; %5 cores)\n")
                   .arg("per solver CPU second (its threads):", -48).arg(efficiency, 0, 'g', 4)
                   .arg(std::abs(100.0 * (1.0 - efficiency / aloneEfficiency)), 0, 'f', 1)
                   .arg(efficiency <= aloneEfficiency ? "% fewer" : "% more")
                   .arg(cpu.solver / wallSeconds, 0, 'f', 2);
        out << QString("  %1 %2 cores\n").arg("GUI, rendering and Qt threads' CPU:", -48)
                   .arg(cpu.others / wallSeconds, 0, 'f', 2);
        out << QString("  %1 %2 per second (interval now %3 ms)\n")
                   .arg("snapshots published:", -48)
                   .arg(s ? static_cast<double>(s->serial) / wallSeconds : 0.0, 0, 'f', 1)
                   .arg(window.runController()->publishInterval() * 1e3, 0, 'f', 0);
        out << QString("  %1 %2 (%3 per second)\n").arg("frames drawn:", -48).arg(frames.size())
                   .arg(static_cast<double>(frames.size()) / seconds, 0, 'f', 1);
        out << QString("  %1 %2 / %3\n").arg("frame time (render + blit), ms, mean / max:", -48)
                   .arg(frameMean, 0, 'f', 2).arg(frameMax, 0, 'f', 2);
        out << QString("  %1 %2 / %3 / %4 (%5 samples)\n")
                   .arg("event-loop latency, ms, mean / p99 / max:", -48)
                   .arg(probe.meanMs(), 0, 'f', 2).arg(probe.percentileMs(99), 0, 'f', 2)
                   .arg(probe.maxMs(), 0, 'f', 2).arg(probe.samples());
        if (nice == kLowerPriority) {
            // The render alone, the solver stopped: one frame after another (what a frame costs
            // without a solver competing for the cores).
            frames.clear();
            QElapsedTimer t;
            t.start();
            while (t.elapsed() < 2000) {
                const long before = view->framesPainted();
                window.viewPanel()->fitToAutomata();
                while (view->framesPainted() == before && t.elapsed() < 4000)
                    QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
            }
            const double mean = frames.empty() ? 0.0
                                               : std::accumulate(frames.begin(), frames.end(), 0.0) /
                                                     static_cast<double>(frames.size());
            out << QString("  %1 %2 ms (%3 frames)\n")
                       .arg("frame time with the solver stopped, mean:", -48)
                       .arg(mean, 0, 'f', 2).arg(frames.size());
        }
        out.flush();
        window.close();
    }
    return 0;
}

} // namespace mca::ui

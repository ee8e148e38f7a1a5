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
#include <QThread>

#include <algorithm>
#include <numeric>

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
    double aloneRate = 0.0;
    {
        SolverRunner runner(scene);
        QElapsedTimer t;
        t.start();
        while (t.elapsed() < seconds * 1000.0) {
            runner.takeNewest();
            QThread::msleep(33);
        }
        runner.takeNewest();
        aloneRate = runner.snapshot().automatonStepsPerSecond;
    }

    // Phases 2 and 3: the main window with the live view and plots, the solver at normal
    // priority, then at the window's own (lower) priority.
    out << "bench-live: " << QString::fromStdString(scene.name) << ", " << seconds
        << " s per phase, " << QThread::idealThreadCount() << " cores\n";
    out << QString("%1 %2\n").arg("solver alone (30 Hz reader), automaton-steps/s:", -50)
               .arg(aloneRate, 0, 'g', 4);
    for (const int nice : {0, MainWindow::kSolverNiceness}) {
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
        window.startRun();
        probe.start();
        spin(seconds);
        probe.stop();
        const Snapshot* s = window.runController()->snapshot();
        const double liveRate = s ? s->automatonStepsPerSecond : 0.0;
        const std::size_t automata = s ? s->automata() : 0;
        window.runController()->stop();
        spin(0.2);
        const double frameMean = frames.empty() ? 0.0
                                                : std::accumulate(frames.begin(), frames.end(), 0.0) /
                                                      static_cast<double>(frames.size());
        const double frameMax = frames.empty() ? 0.0 : *std::max_element(frames.begin(), frames.end());
        VtkView* view = window.viewPanel()->view();
        out << QString("live view, solver nice %1: %2 automata, view %3x%4 px, OpenGL %5\n")
                   .arg(nice).arg(automata).arg(view->width()).arg(view->height())
                   .arg(view->glRenderer());
        out << QString("  %1 %2\n").arg("solver automaton-steps/s:", -48).arg(liveRate, 0, 'g', 4);
        out << QString("  %1 %2 (%3 per second)\n").arg("frames drawn:", -48).arg(frames.size())
                   .arg(static_cast<double>(frames.size()) / seconds, 0, 'f', 1);
        out << QString("  %1 %2 / %3\n").arg("frame time (render + blit), ms, mean / max:", -48)
                   .arg(frameMean, 0, 'f', 2).arg(frameMax, 0, 'f', 2);
        out << QString("  %1 %2 / %3 / %4 (%5 samples)\n")
                   .arg("event-loop latency, ms, mean / p99 / max:", -48)
                   .arg(probe.meanMs(), 0, 'f', 2).arg(probe.percentileMs(99), 0, 'f', 2)
                   .arg(probe.maxMs(), 0, 'f', 2).arg(probe.samples());
        if (nice == MainWindow::kSolverNiceness) {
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

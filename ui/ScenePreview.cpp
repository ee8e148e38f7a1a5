// ScenePreview: the preview snapshot and its caption (moved out of MainWindow).
#include "ScenePreview.hpp"

#include "AutomataLayer.hpp"
#include "RunPanel.hpp"

#include "mca/Measures.hpp"
#include "mca/SceneBuilder.hpp"
#include "mca/SceneKind.hpp"
#include "mca/Simulation.hpp"

#include <QCoreApplication>
#include <QLocale>
#include <QSettings>

#include <cmath>

namespace mca::ui {

namespace {
QString tr(const char* text) {
    return QCoreApplication::translate("ScenePreview", text);
}
} // namespace

QString groupedNumber(double v) {
    return QLocale::c().toString(static_cast<qlonglong>(std::llround(v))).replace(',', ' ');
}

QString buildScenePreview(const SceneDesc* scene, double maxAutomata, Snapshot& out, bool* shown) {
    *shown = false;
    if (!scene) return tr("Scene preview: fix the scene first");
    const double estimate = sceneKind(scene->type).estimate(*scene).automata;
    if (estimate > maxAutomata)
        return tr("Scene preview: about %1 automata, too many to preview")
            .arg(groupedNumber(estimate));
    try {
        const auto sim = buildSimulation(*scene);
        fillSnapshot(*sim, out, FieldMask::all());
        out.endTime = scene->solver.endTime;
        out.state = RunState::Starting;
        const double steps = std::ceil(estimatedSteps(*scene, *sim));
        const double work = steps * static_cast<double>(sim->automata.size());
        const double rate = QSettings().value("run/automatonStepsPerSecond", 0.0).toDouble();
        *shown = true;
        return tr("Scene preview: %1 automata, dt = %2, about %3 steps (%4 automaton-steps%5)")
            .arg(groupedNumber(static_cast<double>(sim->automata.size())), formatTime(sim->dt()),
                 groupedNumber(steps), QString::number(work, 'g', 3),
                 rate > 0
                     ? tr(", about %1 at the last run's speed").arg(formatDuration(work / rate))
                     : QString());
    } catch (const std::exception& e) { // a valid scene the lattice cannot hold
        return tr("Scene preview: %1").arg(QString::fromStdString(e.what()));
    }
}

} // namespace mca::ui

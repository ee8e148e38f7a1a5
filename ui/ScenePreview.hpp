// ScenePreview: what the view shows while a scene is set up: the lattice the solver will build,
// as a snapshot at t = 0 (the scene built, never stepped), and its caption: the automata, the
// time step, the steps and automaton-steps of the run, and its duration at the last run's speed
// (QSettings "run/automatonStepsPerSecond"). A scene estimated above `maxAutomata` gets the
// caption only (building it would stall the window); a valid scene the lattice cannot hold gets
// the builder's reason.
#pragma once

#include "mca/SceneDesc.hpp"
#include "mca/Snapshot.hpp"

#include <QString>

namespace mca::ui {

// Fills `out` (when it returns with *shown true) and returns the caption. Null `scene`: the
// document is invalid.
QString buildScenePreview(const SceneDesc* scene, double maxAutomata, Snapshot& out, bool* shown);

// 12 345 678 (a count, grouped by thousands).
QString groupedNumber(double v);

} // namespace mca::ui

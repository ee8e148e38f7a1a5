// Measures: what every writer of results takes from a state the same way (the batch run's files,
// the GUI's snapshots and series, the CLI's validate), and the run rules both drivers apply (the
// batch run, Run.cpp, and the solver thread, SolverRunner.cpp): the step budget and the end test.
#pragma once

#include "mca/SceneDesc.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace mca {

class Simulation;
struct Automata;

// Damage of automaton k: the fraction of its initially linked pairs that are unlinked (2D; 0 for
// an automaton that had none).
double automatonDamage(const Automata& a, std::size_t k);

// Pressure from the pairs, per automaton: p_k = -(1/n_k) sum over the n_k pairs containing k of
// sigma (Pa, positive in compression); 0 for an automaton in no pair. The 1D chain's pressure (its
// automata have no mean stress of their own).
void pairPressure(const Simulation& sim, std::vector<double>& out);

// About how many steps the scene's end time takes at the current time step.
double estimatedSteps(const SceneDesc& scene, const Simulation& sim);
// Why the scene is refused before it runs (more steps than solver.max_steps), or nothing.
std::optional<std::string> stepBudgetProblem(const SceneDesc& scene, const Simulation& sim);
// The end of a run: the last step lands within dt/2 of the end time.
bool reachedEndTime(const Simulation& sim, double endTime);

} // namespace mca

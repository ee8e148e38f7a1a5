// SceneBuilder: turns a SceneDesc into a ready-to-step Simulation (docs/architecture.md "Build").
//
// It lays out the automata and the linked pairs of the scene's lattice, assigns materials and
// boundary groups, and composes the stage list from what the scene needs.
#pragma once

#include "mca/SceneDesc.hpp"
#include "mca/Simulation.hpp"

#include <memory>

namespace mca {

// Material model (density, response law, capped branch) of a resolved material.
MaterialModel makeMaterialModel(const MaterialDesc& m, const SolverDesc& solver);

std::unique_ptr<Simulation> buildSimulation(const SceneDesc& scene);

} // namespace mca

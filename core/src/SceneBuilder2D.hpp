// SceneBuilder2D: builders of the 2D scenes, used by buildSimulation (SceneBuilder.cpp).
#pragma once

#include "mca/SceneBuilder.hpp"

namespace mca::detail {

void buildCompression(const SceneDesc& scene, Simulation& sim);
void buildPenetration(const SceneDesc& scene, Simulation& sim);

} // namespace mca::detail

// SceneKinds: the kinds of core/src/scenes/, each defined in its own file, for the registry.
#pragma once

#include "Schema.hpp"
#include "mca/SceneKind.hpp"

namespace mca {

extern const SceneKind kChainKind;       // Chain.cpp
extern const SceneKind kCompressionKind; // Compression.cpp
extern const SceneKind kPenetrationKind; // Penetration.cpp
extern const SceneKind kPlateImpactKind; // PlateImpact.cpp

} // namespace mca

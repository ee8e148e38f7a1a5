// The coarse penetration scene the fast tests share (tst_Penetration, tst_Stability): the
// penetration scene at d = 1 mm, a 40 mm rod into a 10 mm plate 60 mm wide, 40 us.
#pragma once

#include "mca/SceneIO.hpp"

#include <string>

inline mca::SceneDesc coarsePenetration() {
    mca::SceneDesc s = mca::loadScene(std::string(MCA_SOURCE_DIR) + "/resources/scenes/penetration.json");
    s.solver.automatonSize = 1e-3;
    s.penetration.plates.front().width = 0.06;
    s.penetration.plates.front().thickness = 0.01;
    s.penetration.rod.length = 0.04;
    s.solver.endTime = 40e-6;
    return s;
}

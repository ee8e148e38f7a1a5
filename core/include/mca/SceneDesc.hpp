// SceneDesc: the whole input of a run, as plain structs with defaults, in SI units.
//
// A SceneDesc comes from a JSON scene file (SceneIO.hpp) or from an editor, and is handed to the
// SceneBuilder whole. Nothing here knows about files, Qt or the solver state. Every field is
// documented, with its unit, default and allowed range, in docs/scene-format.md; keep the two in
// step (tst_SceneIO checks that every key the parser accepts appears in that document).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace mca {

inline constexpr int kSchemaVersion = 1;

// Pair response law (PHYSICS.md 2.3).
enum class ResponseLaw {
    Linear,       // seed eq 2: mean stress = K * eps
    ShockAdiabat  // seed eqs 6-7: K eps / (1 + b eps)^2 in compression, linear in tension
};

// A material, resolved: every field has its value (a preset's, or the scene's override).
struct MaterialDesc {
    std::string name;           // key in the scene's "materials" object, or the preset's name
    std::string preset;         // preset it started from ("" when fully specified in the scene)
    std::string description;    // free text for people (the preset's unless the scene gives one)
    double density = 7850.0;    // rho0, kg/m^3
    double c0 = 4570.0;         // bulk sound speed (shock-adiabat intercept), m/s
    double b = 1.49;            // slope of the D-U shock adiabat, dimensionless
    double shearModulus = 81e9; // G, Pa
    double yieldStress = 1e9;   // sigma_Y0, Pa (used from the 2D plasticity stage on)

    double bulkModulus() const { return density * c0 * c0; } // K = rho0 c0^2, Pa
};

// The 1D chain of PHYSICS.md 6.1: automaton 0 is driven at constant velocity towards +x, the last
// automaton is fixed (or free). Automata are spaced by solver.automatonSize.
struct ChainDesc {
    int automata = 100;              // N >= 2, counting the driven and the fixed end automata
    std::string material = "steel";  // a key of SceneDesc::materials
    double drivenVelocity = 100.0;   // u, m/s, positive compresses the chain
    double crossSection = 1.0;       // A, m^2 (the chain's S = A and Omega0 = A d)
    enum class RightEnd { Fixed, Free } rightEnd = RightEnd::Fixed;
};

struct ViscosityDesc {
    double quadratic = 1.5; // C_Q of PHYSICS.md 4.1 (entered squared), dimensionless
    double linear = 0.06;   // C_L of PHYSICS.md 4.1, dimensionless
};

struct SolverDesc {
    double automatonSize = 0.5e-3;   // d, m
    double timeStepFactor = 0.3;     // C in dt = C * (stable limit), PHYSICS.md 5
    double endTime = 0.0;            // s, required (> 0)
    ResponseLaw response = ResponseLaw::ShockAdiabat;
    ViscosityDesc viscosity;
    int timeStepUpdateInterval = 10; // steps between recomputations of the stable dt
    double cappedTangentRatio = 30.0; // K'_max / K where the shock-adiabat branch is capped (2.3)
    double maxStepsGuard = 5e8;      // refuse scenes that would take more steps than this
};

struct OutputDesc {
    double historyInterval = 0.0;     // s between history.csv rows; 0 writes every step
    std::vector<double> profileTimes; // s; the chain's velocity profile is written at these times
};

enum class SceneType { Chain };

struct SceneDesc {
    int schemaVersion = kSchemaVersion;
    std::string name;
    std::string description;
    SceneType type = SceneType::Chain;
    std::map<std::string, MaterialDesc> materials; // resolved, keyed by scene name
    ChainDesc chain;
    SolverDesc solver;
    OutputDesc output;

    const MaterialDesc& material(const std::string& key) const { return materials.at(key); }
};

const char* toString(ResponseLaw law);
const char* toString(SceneType type);

} // namespace mca

// SceneBuilder: the chain of PHYSICS.md 6.1 (1D mode: S = A, Omega0 = A d, no shear).
#include "mca/SceneBuilder.hpp"

#include "SceneBuilder2D.hpp"

#include <stdexcept>

namespace mca {

MaterialModel makeMaterialModel(const MaterialDesc& m, const SolverDesc& solver) {
    MaterialModel model;
    model.name = m.name;
    model.density = m.density;
    model.c0 = m.c0;
    model.shearModulus = m.shearModulus;
    model.yieldStress = m.yieldStress;
    model.hardeningModulus = m.hardeningModulus;
    model.tensileStrength = m.tensileStrength;
    model.failureStrain = m.failureStrain;
    model.compressiveStrength = m.compressiveStrength;
    const double K = m.bulkModulus();
    model.response = solver.response == ResponseLaw::Linear
                         ? VolumeResponse::linear(K)
                         : VolumeResponse::shockAdiabat(K, m.b, solver.cappedTangentRatio);
    return model;
}

namespace {

void buildChain(const SceneDesc& scene, Simulation& sim) {
    const ChainDesc& c = scene.chain;
    const double d = scene.solver.automatonSize;
    const auto n = static_cast<std::size_t>(c.automata);
    sim.materials = {makeMaterialModel(scene.material(c.material), scene.solver)};
    sim.bodyNames = {"chain"};
    const MaterialModel& mat = sim.materials.front();

    Automata& a = sim.automata;
    a.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        a.x[k] = a.x0[k] = static_cast<double>(k) * d;
        a.volume0[k] = c.crossSection * d;
        a.mass[k] = mat.density * a.volume0[k];
        a.invMassX[k] = a.invMassY[k] = 1.0 / a.mass[k];
    }
    // Automaton 0 is the piston, driven at u towards +x; the last one is fixed (or free).
    a.boundary[0] = Boundary::Driven;
    a.vx[0] = c.drivenVelocity;
    a.invMassX[0] = a.invMassY[0] = 0.0;
    if (c.rightEnd == ChainDesc::RightEnd::Fixed) {
        a.boundary[n - 1] = Boundary::Fixed;
        a.invMassX[n - 1] = a.invMassY[n - 1] = 0.0;
    }

    Pairs& p = sim.pairs;
    p.resize(n - 1);
    for (std::size_t k = 0; k + 1 < n; ++k) {
        p.i[k] = static_cast<std::int32_t>(k);
        p.j[k] = static_cast<std::int32_t>(k + 1);
        p.r0[k] = d;
        p.area[k] = c.crossSection;
    }

    sim.stages = {
        {"half_kick_drift", &Simulation::stageHalfKickDrift},
        {"pair_kinematics", &Simulation::stagePairKinematics1D},
        {"pair_response", &Simulation::stagePairResponse1D},
        {"pair_forces", &Simulation::stagePairForces1D},
        {"half_kick_boundaries", &Simulation::stageHalfKickBoundaries},
    };
}

} // namespace

std::unique_ptr<Simulation> buildSimulation(const SceneDesc& scene) {
    auto sim = std::make_unique<Simulation>();
    sim->config.referenceSize = scene.solver.automatonSize;
    sim->config.timeStepFactor = scene.solver.timeStepFactor;
    sim->config.dtUpdateInterval = scene.solver.timeStepUpdateInterval;
    sim->config.viscosity = scene.solver.viscosity;
    sim->config.oneDimensional = scene.type == SceneType::Chain;
    switch (scene.type) {
    case SceneType::Chain: buildChain(scene, *sim); break;
    case SceneType::Compression: detail::buildCompression(scene, *sim); break;
    case SceneType::Penetration: detail::buildPenetration(scene, *sim); break;
    }
    sim->initialise();
    return sim;
}

} // namespace mca

// Chain: the 1D chain of docs/formulation.md 6.1 as a scene kind: its section of the scene file,
// its builder (1D mode: S = A, Omega0 = A d, no shear), its history columns, summary and velocity
// profiles (ChainProbe measures the staircase and the wave speed).
#include "SceneKinds.hpp"

#include "mca/ChainProbe.hpp"
#include "mca/Measures.hpp"
#include "mca/SceneBuilder.hpp"
#include "mca/Simulation.hpp"

#include <array>

namespace mca {

namespace schema {
MCA_ENUM_NAMES(ChainDesc::RightEnd, {ChainDesc::RightEnd::Fixed, "fixed"},
               {ChainDesc::RightEnd::Free, "free"});
} // namespace schema

namespace {

using namespace schema;
using C = ChainDesc;

constexpr std::array<Field<C>, 5> kChainFields{{
    integer<&C::automata>("automata", {2.0, 1e7, false, false, ""}, Presence::Required,
                          "Number of automata N, the driven and the end one included; the chain "
                          "is (N - 1) d long."),
    material<&C::material>("material",
                           "Material of every automaton: a preset or a material of the scene."),
    number<&C::drivenVelocity>("driven_velocity", {-1e4, 1e4, false, false, "m/s"},
                               Presence::Required,
                               "Velocity imposed on automaton 0; positive compresses the chain."),
    number<&C::crossSection>("cross_section", {0.0, 1e6, true, false, "m^2"}, Presence::Optional,
                             "Cross-section A of the chain (S = A, Omega0 = A d)."),
    choice<&C::rightEnd>("right_end", Presence::Optional,
                         "The last automaton is held (the wave reflects as compression) or free "
                         "(as tension)."),
}};

void read(const Reader& r, const Json& section, SceneDesc& s) {
    r.readObject<C>(section, "chain", kChainFields, s.chain, s);
}

void check(const Reader&, const SceneDesc&) {} // 1D: chain.automata >= 2 is checked with the field

Json write(const SceneDesc& s) {
    return writeObject<C>(kChainFields, s.chain);
}

void build(const SceneDesc& scene, Simulation& sim) {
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

// Automaton volumetric strain of the chain (seed eq 3 with S = A, Omega0 = A d): the mean of the
// half-cell strains around it; an end automaton has one half-cell.
double automatonStrain(const Simulation& sim, std::size_t k) {
    const auto& p = sim.pairs;
    double sum = 0.0;
    if (k > 0) sum += 0.5 * p.eps[k - 1] * p.r0[k - 1] * p.area[k - 1];
    if (k < p.size()) sum += 0.5 * p.eps[k] * p.r0[k] * p.area[k];
    return sum / sim.automata.volume0[k];
}

nlohmann::json toJsonArray(const std::vector<double>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (double x : v) a.push_back(x);
    return a;
}

// The stress at the driven end (positive in compression), the deformation and the length.
class Recorder : public SceneRecorder {
public:
    Recorder(const SceneDesc& scene, const Simulation& sim, std::int64_t expectedSteps)
        : length0_(static_cast<double>(scene.chain.automata - 1) * scene.solver.automatonSize),
          probe_(sim, scene.chain.drivenVelocity, scene.solver.automatonSize, expectedSteps) {}
    std::vector<SeriesColumn> columns() const override {
        return {{"driven_end_compressive_stress_Pa"}, {"deformation"}, {"chain_length_m"}};
    }
    void sample(const Simulation& sim, const BodyEnergies&, std::vector<double>& v) override {
        const double length = sim.automata.x.back() - sim.automata.x.front();
        v.insert(v.end(),
                 {ChainProbe::drivenEndStress(sim), (length0_ - length) / length0_, length});
    }
    void everyStep(const Simulation& sim) override { probe_.record(sim); }
    void summarize(nlohmann::json& s, const Simulation& sim) override {
        const ChainMeasures m = probe_.analyse();
        // Unmeasurable values are NaN, which nlohmann writes as null.
        s["first_plateau_stress"] = m.firstPlateauStress;
        s["wave_speed"] = m.waveSpeed;
        s["stair_period"] = m.stairPeriod;
        s["stair_levels"] = toJsonArray(m.stairLevels);
        s["stair_jump_times"] = toJsonArray(m.jumpTimes);
        s["stair_durations"] = toJsonArray(m.stairDurations);
        const double length = sim.automata.x.back() - sim.automata.x.front();
        s["final_deformation"] = (length0_ - length) / length0_;
    }
    const char* profileHeader() const override {
        return "time_s,automaton,x0_m,x_m,velocity_m_s,volumetric_strain,compressive_stress_Pa";
    }
    void writeProfile(std::FILE* f, const Simulation& sim) override {
        pairPressure(sim, pressure_);
        for (std::size_t k = 0; k < sim.automata.size(); ++k)
            std::fprintf(f, "%.9g,%zu,%.9g,%.9g,%.9g,%.9g,%.9g\n", sim.time(), k,
                         sim.automata.x0[k], sim.automata.x[k], sim.automata.vx[k],
                         automatonStrain(sim, k), pressure_[k]);
    }
    void visitState(StateArchive& ar) override { probe_.visitState(ar); }

private:
    double length0_;
    ChainProbe probe_;
    std::vector<double> pressure_;
};

std::unique_ptr<SceneRecorder> makeRecorder(const SceneDesc& scene, const Simulation& sim,
                                            std::int64_t expectedSteps) {
    return std::make_unique<Recorder>(scene, sim, expectedSteps);
}

SceneCost estimate(const SceneDesc& s) {
    return {static_cast<double>(s.chain.automata), static_cast<double>(s.chain.automata - 1)};
}

void describeChain(std::vector<SchemaField>& out) {
    describe<C>(kChainFields, "chain", out);
}

} // namespace

const SceneKind kChainKind{SceneType::Chain, "chain",  false,        read, check, write, build,
                           makeRecorder,     estimate, describeChain};

} // namespace mca

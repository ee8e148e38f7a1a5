// SceneTypes: the chain's table today; the 2D scene family adds its rows here.
#include "SceneTypes.hpp"

#include <cmath>

namespace mca::ui {

namespace {

// The chain of resources/scenes/chain-linear.json: 100 steel automata driven at 100 m/s, the
// linear response, 120 us (a few reflections of the elastic wave).
constexpr const char* kDefaultChain = R"({
  "schema_version": 1,
  "type": "chain",
  "name": "chain",
  "description": "A steel chain driven against a fixed end (PHYSICS.md 6.1).",
  "chain": {
    "automata": 100,
    "material": "steel",
    "driven_velocity": 100.0,
    "cross_section": 1.0,
    "right_end": "fixed"
  },
  "solver": {
    "automaton_size": 0.0005,
    "time_step_factor": 0.3,
    "end_time": 0.00012,
    "response": "linear"
  }
})";

QList<SceneTypeUi> makeTypes() {
    using K = FieldSpec::Kind;
    SceneTypeUi chain;
    chain.type = "chain";
    chain.title = "1D chain";
    chain.defaultDocumentText = kDefaultChain;
    chain.fields = {
        {"chain.automata", "Automata", K::Integer, "", 1.0, {},
         "Number of automata N, the driven and the end one included; the chain is (N - 1) d long."},
        {"chain.material", "Material", K::Material, "", 1.0, {},
         "Material of every automaton: a preset or a material of the scene."},
        {"chain.driven_velocity", "Driven velocity", K::Number, "m/s", 1.0, {},
         "Velocity imposed on automaton 0; positive compresses the chain."},
        {"chain.right_end", "Right end", K::Choice, "", 1.0, {"fixed", "free"},
         "The last automaton is held (the wave reflects as compression) or free (as tension)."},
        {"solver.automaton_size", "Automaton size", K::Number, "mm", 1e3, {},
         "Automaton size d, the initial spacing of the chain."},
        {"solver.end_time", "End time", K::Number, "\u00b5s", 1e6, {},
         "Simulated time at which the run stops."},
        {"solver.response", "Response law", K::Choice, "", 1.0, {"linear", "shock_adiabat"},
         "Pair response: linear (K eps) or the shock adiabat (K eps / (1 + b eps)^2)."},
    };
    chain.plots = {
        {"Driven-end stress vs deformation", "deformation", {"driven_end_compressive_stress_Pa"},
         "Deformation (%)", "Driven-end compressive stress (MPa)", 100.0, 1e-6},
        {"Energies", "time_s",
         {"kinetic_energy_J", "elastic_energy_J", "viscous_dissipation_J", "boundary_work_J"},
         "Time (\u00b5s)", "Energy (J)", 1e6, 1.0},
    };
    return {chain};
}

QList<FieldSpec> makeMaterialFields() {
    using K = FieldSpec::Kind;
    return {
        {"density", "Density", K::Number, "kg/m\u00b3", 1.0, {}, "Initial density rho0."},
        {"c0", "Sound speed c0", K::Number, "m/s", 1.0, {},
         "Bulk sound speed: the intercept of the shock adiabat D = c0 + b U; K = rho0 c0^2."},
        {"b", "Slope b", K::Number, "", 1.0, {}, "Slope of the D-U shock adiabat."},
        {"shear_modulus", "Shear modulus G", K::Number, "GPa", 1e-9, {}, "Shear modulus G."},
        {"yield_stress", "Yield stress", K::Number, "MPa", 1e-6, {},
         "Initial yield stress (used from the 2D plasticity stage on)."},
    };
}

} // namespace

const QList<SceneTypeUi>& sceneTypes() {
    static const QList<SceneTypeUi> types = makeTypes();
    return types;
}

const SceneTypeUi& sceneTypeUi(const QString& type) {
    for (const SceneTypeUi& t : sceneTypes())
        if (t.type == type) return t;
    return sceneTypes().front();
}

const QList<FieldSpec>& materialFieldSpecs() {
    static const QList<FieldSpec> fields = makeMaterialFields();
    return fields;
}

Json parseFieldText(const FieldSpec& spec, const QString& text) {
    const QString t = text.trimmed();
    if (t.isEmpty()) return nullptr;
    if (spec.kind == FieldSpec::Kind::Choice || spec.kind == FieldSpec::Kind::Material)
        return t.toStdString();
    bool ok = false;
    const double shown = t.toDouble(&ok); // C locale: the scene format's decimal point
    if (!ok || !std::isfinite(shown)) return t.toStdString();
    const double si = shown / spec.perSi;
    if (spec.kind == FieldSpec::Kind::Integer && si == std::floor(si) && std::abs(si) < 9e15)
        return static_cast<long long>(si);
    return si;
}

QString fieldText(const FieldSpec& spec, const Json& value) {
    if (value.is_null()) return {};
    if (value.is_string()) return QString::fromStdString(value.get<std::string>());
    if (value.is_number_integer() || value.is_number_unsigned()) {
        if (spec.perSi == 1.0) return QString::number(value.get<long long>());
        return QString::number(value.get<double>() * spec.perSi, 'g', 10);
    }
    if (value.is_number()) return QString::number(value.get<double>() * spec.perSi, 'g', 10);
    return QString::fromStdString(value.dump());
}

} // namespace mca::ui

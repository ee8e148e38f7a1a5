// SceneTypes: the chain's rows and the 2D scene family's (compression specimen, rod and plates).
// The penetration form edits every plate (a list: add, remove, each plate's fields).
#include "SceneTypes.hpp"

#include <cmath>

namespace mca::ui {

namespace {

QList<SceneTypeUi> makeTypes() {
    using K = FieldSpec::Kind;
    const PlotSpec energies{"Energies", "time_s",
                            {"kinetic_energy_J", "elastic_energy_J", "dissipated_energy_J",
                             "boundary_work_J"},
                            "Time (\u00b5s)", "Energy (J)", 1e6, 1.0};
    const FieldSpec size{"solver.automaton_size", "Automaton size", K::Number, "mm", 1e3, {},
                         "Automaton size d: the chain's spacing, the 2D lattice's disc diameter."};
    const FieldSpec endTime{"solver.end_time", "End time", K::Number, "\u00b5s", 1e6, {},
                            "Simulated time at which the run stops."};
    const FieldSpec response{"solver.response", "Response law", K::Choice, "", 1.0,
                             {"linear", "shock_adiabat"},
                             "Pair response: linear (K eps) or the shock adiabat "
                             "(K eps / (1 + b eps)^2)."};

    SceneTypeUi chain;
    chain.type = "chain";
    chain.title = "1D chain";
    chain.defaultScene = "chain-linear.json";
    chain.fields = {
        {"chain.automata", "Automata", K::Integer, "", 1.0, {},
         "Number of automata N, the driven and the end one included; the chain is (N - 1) d long."},
        {"chain.material", "Material", K::Material, "", 1.0, {},
         "Material of every automaton: a preset or a material of the scene."},
        {"chain.driven_velocity", "Driven velocity", K::Number, "m/s", 1.0, {},
         "Velocity imposed on automaton 0; positive compresses the chain."},
        {"chain.right_end", "Right end", K::Choice, "", 1.0, {"fixed", "free"},
         "The last automaton is held (the wave reflects as compression) or free (as tension)."},
        size, endTime, response,
    };
    chain.plots = {
        {"Driven-end stress vs deformation", "deformation", {"driven_end_compressive_stress_Pa"},
         "Deformation (%)", "Stress (MPa)", 100.0, 1e-6},
        energies,
    };

    SceneTypeUi compression;
    compression.type = "compression";
    compression.title = "2D compression specimen";
    compression.defaultScene = "compression.json";
    compression.fields = {
        {"compression.width", "Width", K::Number, "mm", 1e3, {}, "Width of the specimen (x)."},
        {"compression.height", "Height", K::Number, "mm", 1e3, {}, "Height of the specimen (y)."},
        {"compression.material", "Material", K::Material, "", 1.0, {}, "Material of the specimen."},
        {"compression.velocity", "Velocity", K::Number, "m/s", 1.0, {},
         "Velocity imposed on the top layer."},
        {"compression.loading", "Loading", K::Choice, "", 1.0, {"normal", "shear"},
         "Direction of the driven top layer."},
        {"compression.sides", "Sides", K::Choice, "", 1.0, {"periodic", "constrained"},
         "Left and right sides: periodic, or constrained (V_x = 0)."},
        size, endTime, response,
        {"solver.plasticity", "Plasticity", K::Boolean, "", 1.0, {}, "Radial-return plasticity."},
        {"solver.fracture", "Fracture", K::Boolean, "", 1.0, {}, "Pairs may become unlinked."},
    };
    compression.plots = {
        {"Driven-end stress vs deformation", "deformation", {"driven_end_compressive_stress_Pa",
         "driven_end_shear_stress_Pa"}, "Deformation (%)", "Stress (MPa)", 100.0, 1e-6},
        energies,
    };

    SceneTypeUi penetration;
    penetration.type = "penetration";
    penetration.title = "2D rod penetrating plates";
    penetration.defaultScene = "penetration.json";
    penetration.list.arrayPath = "penetration.plates";
    penetration.list.itemTitle = "Plate %1";
    penetration.list.addLabel = "Add plate";
    penetration.list.fields = {
        {"thickness", "Thickness", K::Number, "mm", 1e3, {}, "Thickness of the plate (along y)."},
        {"width", "Width", K::Number, "mm", 1e3, {},
         "Width of the plate (along x, centred on the rod's axis)."},
        {"gap", "Gap above", K::Number, "mm", 1e3, {},
         "Free space between this plate and the one above it."},
        {"material", "Material", K::Material, "", 1.0, {}, "Material of the plate."},
        {"orientation", "Lattice orientation", K::Number, "\u00b0", 1.0, {},
         "Rotation of the plate's lattice: 0 puts close-packed rows along x, 30 along y."},
    };
    penetration.list.notOnFirst = {"gap"};
    penetration.fields = {
        {"penetration.rod.velocity", "Rod velocity", K::Number, "m/s", 1.0, {}, "Impact speed."},
        {"penetration.rod.length", "Rod length", K::Number, "mm", 1e3, {}, "Length of the rod."},
        {"penetration.rod.width", "Rod width", K::Number, "mm", 1e3, {}, "Width of the rod."},
        {"penetration.rod.standoff", "Rod stand-off", K::Number, "mm", 1e3, {},
         "Gap between the rod's nose and the first plate at t = 0 (drag the rod in the view)."},
        {"penetration.rod.obliquity", "Obliquity", K::Number, "\u00b0", 1.0, {},
         "Angle between the rod's axis and the plate normal."},
        {"penetration.rod.material", "Rod material", K::Material, "", 1.0, {},
         "Material of the rod."},
        size, endTime, response,
    };
    penetration.plots = {
        {"Rod velocity", "time_s", {"rod_velocity_m_s"}, "Time (\u00b5s)", "Velocity (m/s)", 1e6, 1.0},
        {"Rod length and depth", "time_s", {"rod_length_m", "penetration_depth_m"},
         "Time (\u00b5s)", "Length (mm)", 1e6, 1e3},
        energies,
    };
    return {chain, compression, penetration};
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
        {"hardening_modulus", "Hardening modulus H", K::Number, "GPa", 1e-9, {},
         "Linear hardening: sigma_Y = xi sigma_Y0 + H eps_p; 0 is perfectly plastic."},
        {"tensile_strength", "Tensile strength", K::Number, "GPa", 1e-9, {},
         "Fracture: a linked pair unlinks when its central stress in tension reaches it (times the "
         "weaker automaton's xi); 0 switches this criterion off."},
        {"failure_strain", "Failure strain", K::Number, "", 1.0, {},
         "Fracture: a linked pair unlinks when its automata's mean plastic strain reaches it; 0: off."},
        {"compressive_strength", "Compressive strength", K::Number, "GPa", 1e-9, {},
         "Fracture: the Drucker-Prager pair criterion's sigma_c; 0: off."},
        {"scatter.distribution", "Scatter", K::Choice, "", 1.0, {"none", "uniform", "normal", "weibull"},
         "Strength scatter: each automaton draws a multiplier xi of its yield stress and fracture "
         "thresholds (none, uniform on 1 +- w, normal with CV w, Weibull of modulus w, mean 1); "
         "drawn from the scene's solver.seed."},
        {"scatter.width", "Scatter width w", K::Number, "", 1.0, {},
         "Uniform: half-width; normal: coefficient of variation; Weibull: the modulus m."},
    };
}

} // namespace

Json SceneTypeUi::defaultDocument() const {
    const auto& scenes = embeddedScenes();
    const auto it = scenes.find(defaultScene.toStdString());
    // Every name in the table is a file of resources/scenes/ (tst_Gui opens each).
    return it != scenes.end() ? Json::parse(it->second) : Json::object();
}

int SceneTypeUi::listCount(const Json& doc) const {
    if (list.arrayPath.isEmpty()) return 0;
    const Json* node = &doc;
    for (const QString& seg : list.arrayPath.split('.')) {
        if (!node->is_object()) return 0;
        const auto it = node->find(seg.toStdString());
        if (it == node->end()) return 0;
        node = &*it;
    }
    return node->is_array() ? static_cast<int>(node->size()) : 0;
}

QList<FieldSpec> SceneTypeUi::expandFields(const Json& doc) const {
    QList<FieldSpec> out;
    const int n = listCount(doc);
    for (int k = 0; k < n; ++k)
        for (FieldSpec f : list.fields) {
            if (k == 0 && list.notOnFirst.contains(f.path)) continue;
            f.path = QString("%1.%2.%3").arg(list.arrayPath).arg(k).arg(f.path);
            f.item = k;
            out << f;
        }
    out << fields;
    return out;
}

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
    if (spec.kind == FieldSpec::Kind::Boolean && (t == "true" || t == "false")) return t == "true";
    if (spec.kind == FieldSpec::Kind::Choice || spec.kind == FieldSpec::Kind::Material ||
        spec.kind == FieldSpec::Kind::Boolean)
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
    if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
    if (value.is_number_integer() || value.is_number_unsigned()) {
        if (spec.perSi == 1.0) return QString::number(value.get<long long>());
        return QString::number(value.get<double>() * spec.perSi, 'g', 10);
    }
    if (value.is_number()) return QString::number(value.get<double>() * spec.perSi, 'g', 10);
    return QString::fromStdString(value.dump());
}

} // namespace mca::ui

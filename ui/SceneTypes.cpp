// SceneTypes: the chain's rows and the 2D scene family's (compression specimen, rod and plates).
// The penetration form edits every plate (a list: add, remove, each plate's fields). A row's help
// text, when it gives none, is the field's help in the core's schema table.
#include "SceneTypes.hpp"

#include "mca/SceneKind.hpp"

#include <QRegularExpression>

#include <cmath>

namespace mca::ui {

namespace {

QList<SceneTypeUi> makeTypes() {
    using K = FieldSpec::Kind;
    // The 2D scenes are plane strain: their energies are per metre of depth.
    const QStringList energyColumns{"kinetic_energy_J", "elastic_energy_J", "dissipated_energy_J",
                                    "boundary_work_J"};
    const QStringList energyNames{"Kinetic", "Elastic", "Dissipated", "Work done by the boundary"};
    const PlotSpec chainEnergies{"Energies",    "time_s", energyColumns, "Time (\u00b5s)",
                                 "Energy (MJ)", 1e6,      1e-6,          energyNames};
    // "(MJ/m)": per metre of depth; a longer title is cut off at the plot dock's default height.
    const PlotSpec energies{"Energies",      "time_s", energyColumns, "Time (\u00b5s)",
                            "Energy (MJ/m)", 1e6,      1e-6,          energyNames};
    const FieldSpec size{"solver.automaton_size", "Automaton size", K::Number, "mm", 1e3, {}};
    const FieldSpec endTime{"solver.end_time", "End time", K::Number, "\u00b5s", 1e6, {}};
    const FieldSpec plasticity{"solver.plasticity", "Plasticity", K::Boolean, "", 1.0, {}};
    const FieldSpec fracture{"solver.fracture", "Fracture", K::Boolean, "", 1.0, {}};
    const FieldSpec response{"solver.response", "Response law", K::Choice, "", 1.0, {}};
    // Every scene's name and description (a saved scene says what it is, not what it was).
    const FieldSpec name{
        "name", "Name", K::Text, "", 1.0, {}, "The scene's name (summary.json's \"scene\")."};
    const FieldSpec description{"description",
                                "Description",
                                K::Text,
                                "",
                                1.0,
                                {},
                                "What the scene is, in a sentence or two (kept in the file)."};

    SceneTypeUi chain;
    chain.type = "chain";
    chain.title = "1D chain";
    chain.defaultScene = "chain-linear.json";
    chain.fields = {
        {"chain.automata", "Automata", K::Integer, "", 1.0, {}},
        {"chain.material", "Material", K::Material, "", 1.0, {}},
        {"chain.driven_velocity", "Driven velocity", K::Number, "m/s", 1.0, {}},
        {"chain.right_end", "Right end", K::Choice, "", 1.0, {}},
        size,
        endTime,
        response,
        name,
        description,
    };
    chain.plots = {
        {"Driven-end stress vs deformation",
         "deformation",
         {"driven_end_compressive_stress_Pa"},
         "Deformation (%)",
         "Stress (MPa)",
         100.0,
         1e-6,
         {"Compressive stress at the driven end"}},
        chainEnergies,
    };

    SceneTypeUi compression;
    compression.type = "compression";
    compression.title = "2D compression specimen";
    compression.defaultScene = "compression.json";
    compression.fields = {
        {"compression.width", "Width", K::Number, "mm", 1e3, {}},
        {"compression.height", "Height", K::Number, "mm", 1e3, {}},
        {"compression.material", "Material", K::Material, "", 1.0, {}},
        {"compression.velocity", "Velocity", K::Number, "m/s", 1.0, {}},
        {"compression.loading", "Loading", K::Choice, "", 1.0, {}},
        {"compression.sides", "Sides", K::Choice, "", 1.0, {}},
        size,
        endTime,
        response,
        plasticity,
        fracture,
        name,
        description,
    };
    compression.plots = {
        {"Driven-end stress vs deformation",
         "deformation",
         {"driven_end_compressive_stress_Pa", "driven_end_shear_stress_Pa"},
         "Deformation (%)",
         "Stress (MPa)",
         100.0,
         1e-6,
         {"Compressive stress", "Shear stress"}},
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
        {"thickness", "Thickness", K::Number, "mm", 1e3, {}},
        {"width", "Width", K::Number, "mm", 1e3, {}},
        {"gap", "Gap above", K::Number, "mm", 1e3, {}},
        {"material", "Material", K::Material, "", 1.0, {}},
        {"orientation", "Lattice orientation", K::Number, "\u00b0", 1.0, {}},
    };
    penetration.list.notOnFirst = {"gap"};
    penetration.fields = {
        {"penetration.rod.velocity", "Rod velocity", K::Number, "m/s", 1.0, {}},
        {"penetration.rod.length", "Rod length", K::Number, "mm", 1e3, {}},
        {"penetration.rod.width", "Rod width", K::Number, "mm", 1e3, {}},
        {"penetration.rod.standoff",
         "Rod stand-off",
         K::Number,
         "mm",
         1e3,
         {},
         "Gap between the rod's nose and the first plate at t = 0 (drag the rod in the view)."},
        {"penetration.rod.obliquity", "Obliquity", K::Number, "\u00b0", 1.0, {}},
        {"penetration.rod.material", "Rod material", K::Material, "", 1.0, {}},
        {"penetration.stop_when_decided", "End when decided", K::Boolean, "", 1.0, {}},
        size,
        endTime,
        response,
        name,
        description,
    };
    penetration.plots = {
        {"Rod velocity",
         "time_s",
         {"rod_velocity_m_s"},
         "Time (\u00b5s)",
         "Velocity (m/s)",
         1e6,
         1.0,
         {"Rod velocity"}},
        {"Rod length and depth",
         "time_s",
         {"rod_length_m", "penetration_depth_m"},
         "Time (\u00b5s)",
         "Length (mm)",
         1e6,
         1e3,
         {"Rod length", "Penetration depth"}},
        energies,
    };
    SceneTypeUi plateImpact;
    plateImpact.type = "plate_impact";
    plateImpact.title = "2D plate impact (spall)";
    plateImpact.defaultScene = "plate-impact.json";
    plateImpact.fields = {
        {"plate_impact.velocity", "Impact velocity", K::Number, "m/s", 1.0, {}},
        {"plate_impact.flyer.thickness", "Flyer thickness", K::Number, "mm", 1e3, {}},
        {"plate_impact.flyer.material", "Flyer material", K::Material, "", 1.0, {}},
        {"plate_impact.target.thickness", "Target thickness", K::Number, "mm", 1e3, {}},
        {"plate_impact.target.material", "Target material", K::Material, "", 1.0, {}},
        {"plate_impact.width", "Strip width", K::Number, "mm", 1e3, {}},
        size,
        endTime,
        response,
        plasticity,
        fracture,
        name,
        description,
    };
    plateImpact.plots = {
        {"Free-surface velocity",
         "time_s",
         {"free_surface_velocity_m_s"},
         "Time (\u00b5s)",
         "Velocity (m/s)",
         1e6,
         1.0,
         {"Target's free surface"}},
        energies,
    };
    return {chain, compression, penetration, plateImpact};
}

// The help texts and the choices a row leaves empty come from the core's schema tables
// (SceneKind.hpp), which also read and write the scene files.
void fillHelp(SceneType type, const QString& prefix, QList<FieldSpec>& fields) {
    for (FieldSpec& f : fields) {
        const auto field = findSceneField(type, (prefix + f.path).toStdString());
        if (!field) continue;
        if (f.help.isEmpty()) f.help = QString::fromUtf8(field->help);
        if (f.kind == FieldSpec::Kind::Choice && f.choices.isEmpty())
            for (const std::string& c : field->choices) f.choices << QString::fromStdString(c);
    }
}

QList<SceneTypeUi> withCoreHelp(QList<SceneTypeUi> types) {
    for (SceneTypeUi& t : types) {
        const SceneKind* kind = findSceneKind(t.type.toStdString());
        if (!kind) continue;
        fillHelp(kind->type, "", t.fields);
        fillHelp(kind->type, t.list.arrayPath + ".0.", t.list.fields);
    }
    return types;
}

QList<FieldSpec> makeMaterialFields() {
    using K = FieldSpec::Kind;
    return {
        {"density", "Density", K::Number, "kg/m\u00b3", 1.0, {}},
        {"c0", "Sound speed c0", K::Number, "m/s", 1.0, {}},
        {"b", "Slope b", K::Number, "", 1.0, {}},
        {"shear_modulus", "Shear modulus G", K::Number, "GPa", 1e-9, {}},
        {"yield_stress", "Yield stress", K::Number, "MPa", 1e-6, {}},
        {"hardening_modulus", "Hardening modulus H", K::Number, "GPa", 1e-9, {}},
        {"tensile_strength", "Tensile strength", K::Number, "GPa", 1e-9, {}},
        {"failure_strain", "Failure strain", K::Number, "", 1.0, {}},
        {"compressive_strength", "Compressive strength", K::Number, "GPa", 1e-9, {}},
        {"scatter.distribution",
         "Scatter",
         K::Choice,
         "",
         1.0,
         {"none", "uniform", "normal", "weibull"},
         "Strength scatter: each automaton draws a multiplier xi of its yield stress and fracture "
         "thresholds (none, uniform on 1 +- w, normal with CV w, Weibull of modulus w, mean 1); "
         "drawn from the scene's solver.seed."},
        {"scatter.width",
         "Scatter width w",
         K::Number,
         "",
         1.0,
         {},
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
    static const QList<SceneTypeUi> types = withCoreHelp(makeTypes());
    return types;
}

const SceneTypeUi& sceneTypeUi(const QString& type) {
    for (const SceneTypeUi& t : sceneTypes())
        if (t.type == type) return t;
    return sceneTypes().front();
}

const QList<FieldSpec>& materialFieldSpecs() {
    static const QList<FieldSpec> fields = [] {
        QList<FieldSpec> f = makeMaterialFields();
        fillHelp(SceneType::Chain, "materials.m.", f); // the same material table for every type
        return f;
    }();
    return fields;
}

Json parseFieldText(const FieldSpec& spec, const QString& text) {
    const QString t = text.trimmed();
    if (t.isEmpty()) return nullptr;
    if (spec.kind == FieldSpec::Kind::Boolean && (t == "true" || t == "false")) return t == "true";
    if (spec.kind == FieldSpec::Kind::Choice || spec.kind == FieldSpec::Kind::Material ||
        spec.kind == FieldSpec::Kind::Boolean || spec.kind == FieldSpec::Kind::Text)
        return t.toStdString();
    bool ok = false;
    const double shown = t.toDouble(&ok); // C locale: the scene format's decimal point
    if (!ok || !std::isfinite(shown)) return t.toStdString();
    const double si = shown / spec.perSi;
    if (spec.kind == FieldSpec::Kind::Integer && si == std::floor(si) && std::abs(si) < 9e15)
        return static_cast<long long>(si);
    return si;
}

QString displayMessage(const FieldSpec& spec, const QString& message) {
    if (spec.perSi == 1.0 || spec.unit.isEmpty() || message.isEmpty()) return message;
    const auto shown = [&spec](const QString& si) {
        bool ok = false;
        const double v = si.toDouble(&ok);
        return ok ? QString::number(v * spec.perSi, 'g', 10) : si;
    };
    static const QRegularExpression number(
        R"((?<![\w.])-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?(?![\w.]))");
    QString text = message;
    const QString head = spec.path + " = ";
    bool named = false;
    // "[file: ]path = value: ..." -> "[file: ]Label = value unit: ..."
    const qsizetype at = text.indexOf(head);
    if (at == 0 || (at > 1 && text.mid(at - 2, 2) == ": ")) {
        const qsizetype from = at + head.size();
        const qsizetype colon = text.indexOf(':', from);
        if (colon > 0) {
            const QString value = text.mid(from, colon - from);
            const auto n = number.match(value);
            if (n.hasMatch() && n.capturedLength() == value.size()) {
                text = text.left(at) + spec.label + " = " + shown(value) + " " + spec.unit +
                       text.mid(colon);
                named = true;
            }
        }
    }
    // "allowed A <= name <= B m": the bounds in the display unit.
    static const QRegularExpression allowed(R"(allowed ([^;]*?) (m|s|Pa|m/s)(?=$|[;,. ]))");
    const auto m = allowed.match(text);
    if (m.hasMatch()) {
        QString range = m.captured(1);
        QString converted;
        qsizetype last = 0;
        for (auto it = number.globalMatch(range); it.hasNext();) {
            const auto n = it.next();
            converted += range.mid(last, n.capturedStart() - last) + shown(n.captured());
            last = n.capturedEnd();
        }
        converted += range.mid(last);
        text.replace(m.capturedStart(), m.capturedLength(),
                     "allowed " + converted + " " + spec.unit);
    }
    if (named) text += " (" + spec.path + ")";
    return text;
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

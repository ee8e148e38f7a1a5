// MaterialLibrary: the built-in material presets, read once from resources/materials.json.
//
// The JSON text is embedded in the library at build time (EmbeddedResources.cpp.in), so the solver
// needs no resource path at run time. It is parsed on first use into a function-local static,
// which C++ initialises exactly once even when several threads ask at the same time.
//
// The presets are part of the build, not user input: a malformed entry is a defect of the source
// tree and is reported as std::logic_error, not SceneError. Their values are checked against the
// scene ranges by tst_SceneIO (a scene naming every preset must round-trip through sceneToJson).
#include "mca/SceneIO.hpp"

#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>

namespace mca {
namespace detail {
extern const char* const kMaterialsJson;
} // namespace detail

namespace {

[[noreturn]] void presetDefect(const std::string& what) {
    throw std::logic_error("embedded resources/materials.json: " + what);
}

double presetNumber(const nlohmann::json& entry, const std::string& name, const char* key) {
    const auto it = entry.find(key);
    if (it == entry.end() || !it->is_number())
        presetDefect("materials." + name + "." + key + " is missing or not a number");
    return it->get<double>();
}

std::map<std::string, MaterialDesc> parsePresets() {
    nlohmann::json doc;
    try {
        doc = nlohmann::json::parse(detail::kMaterialsJson);
    } catch (const nlohmann::json::exception& e) {
        presetDefect(e.what());
    }
    const auto materials = doc.find("materials");
    if (materials == doc.end() || !materials->is_object()) presetDefect("no \"materials\" object");

    std::map<std::string, MaterialDesc> presets;
    for (const auto& [name, entry] : materials->items()) {
        if (name.starts_with('_')) continue; // comment keys, as in scene files
        if (!entry.is_object()) presetDefect("materials." + name + " is not an object");
        MaterialDesc m;
        m.name = name;
        m.preset = name;
        m.density = presetNumber(entry, name, "density");            // kg/m^3
        m.c0 = presetNumber(entry, name, "c0");                      // m/s
        m.b = presetNumber(entry, name, "b");                        // dimensionless
        m.shearModulus = presetNumber(entry, name, "shear_modulus"); // Pa
        m.yieldStress = presetNumber(entry, name, "yield_stress");   // Pa
        if (const auto d = entry.find("description"); d != entry.end() && d->is_string())
            m.description = d->get<std::string>();
        presets.emplace(name, std::move(m));
    }
    if (presets.empty()) presetDefect("no presets");
    return presets;
}

} // namespace

const std::map<std::string, MaterialDesc>& materialPresets() {
    static const std::map<std::string, MaterialDesc> presets = parsePresets();
    return presets;
}

} // namespace mca

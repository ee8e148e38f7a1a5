// MaterialLibrary: the built-in material presets, read once from resources/materials.json.
//
// The JSON text is embedded in the library at build time (EmbeddedResources.cpp.in), so the solver
// needs no resource path at run time. It is parsed on first use into a function-local static,
// which C++ initialises exactly once even when several threads ask at the same time.
//
// The presets are part of the build, not user input: a malformed entry is a defect of the source
// tree and is reported as std::logic_error, not SceneError. Their values are checked against the
// scene ranges by tst_SceneIO (a scene naming every preset must round-trip through sceneToJson).
//
// The five fields of the pair response are required in a preset; the hardening, fracture and
// scatter fields are optional, with the MaterialDesc defaults (0 = off, no scatter), as in a scene.
// The numeric fields are those of the scene's material table (scenes/Materials.cpp).
#include "mca/SceneIO.hpp"
#include "scenes/Schema.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>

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

double optionalNumber(const nlohmann::json& entry, const std::string& name, const char* key,
                      double fallback) {
    return entry.contains(key) ? presetNumber(entry, name, key) : fallback;
}

// "scatter": {"distribution": "none" | "uniform" | "normal" | "weibull", "width": w}, with the
// scene-file meaning (docs/scene-format.md); the range of `width` is checked by tst_SceneIO.
void presetScatter(const nlohmann::json& entry, const std::string& name, MaterialDesc& m) {
    const auto it = entry.find("scatter");
    if (it == entry.end()) return;
    const std::string path = "materials." + name + ".scatter";
    if (!it->is_object()) presetDefect(path + " is not an object");
    std::string distribution = "none";
    if (const auto d = it->find("distribution"); d != it->end()) {
        if (!d->is_string()) presetDefect(path + ".distribution is not a string");
        distribution = d->get<std::string>();
    }
    using S = MaterialDesc::Scatter;
    constexpr std::pair<const char*, S> kNames[] = {
        {"none", S::None}, {"uniform", S::Uniform}, {"normal", S::Normal}, {"weibull", S::Weibull}};
    const auto known = std::find_if(std::begin(kNames), std::end(kNames),
                                    [&](const auto& n) { return distribution == n.first; });
    if (known == std::end(kNames))
        presetDefect(path + ".distribution \"" + distribution + "\" is not a distribution");
    m.scatter = known->second;
    m.scatterWidth = optionalNumber(*it, name + ".scatter", "width", MaterialDesc{}.scatterWidth);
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
        // The numeric fields, by the scene's material table: those a scene without a preset
        // must give are required here, the others keep the MaterialDesc default.
        for (const auto& f : schema::materialFields()) {
            const double value = f.presence == schema::Presence::Preset
                                     ? presetNumber(entry, name, f.key)
                                     : optionalNumber(entry, name, f.key, f.get(m).get<double>());
            f.put(m, value);
        }
        presetScatter(entry, name, m);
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

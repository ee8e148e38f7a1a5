// SceneKinds: the registry of scene kinds (SceneKind.hpp). A new kind is one line here.
#include "SceneKinds.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace mca {

namespace {
// In the order of SceneType.
const std::array<const SceneKind*, 4> kKinds{&kChainKind, &kCompressionKind, &kPenetrationKind,
                                             &kPlateImpactKind};
} // namespace

std::span<const SceneKind* const> sceneKinds() {
    return kKinds;
}

const SceneKind& sceneKind(SceneType type) {
    for (const SceneKind* k : kKinds)
        if (k->type == type) return *k;
    throw std::logic_error("no scene kind for this SceneType");
}

const SceneKind* findSceneKind(std::string_view name) {
    for (const SceneKind* k : kKinds)
        if (name == k->name) return k;
    return nullptr;
}

std::vector<SchemaField> sceneSchema(SceneType type) {
    std::vector<SchemaField> fields;
    schema::describe(schema::materialFields(), "materials.*", fields);
    sceneKind(type).describe(fields);
    schema::describeCommon(fields);
    return fields;
}

std::optional<SchemaField> findSceneField(SceneType type, std::string_view path) {
    // Indices of list items and material names become "*".
    std::string pattern;
    std::size_t start = 0;
    for (int segment = 0; start <= path.size(); ++segment) {
        const std::size_t dot = std::min(path.find('.', start), path.size());
        std::string_view seg = path.substr(start, dot - start);
        const bool index = !seg.empty() && seg.find_first_not_of("0123456789") == std::string::npos;
        const bool materialName = segment == 1 && path.starts_with("materials.");
        pattern +=
            std::string(segment ? "." : "") + (index || materialName ? "*" : std::string(seg));
        start = dot + 1;
    }
    for (SchemaField& f : sceneSchema(type))
        if (f.path == pattern) return std::move(f);
    return std::nullopt;
}

const char* toString(SceneType type) {
    for (const SceneKind* k : kKinds)
        if (k->type == type) return k->name;
    return "unknown";
}

} // namespace mca

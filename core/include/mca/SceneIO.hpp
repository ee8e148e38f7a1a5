// SceneIO: JSON scene files <-> SceneDesc, with validation of every field.
//
// A scene file is a JSON object with a schema version (docs/scene-format.md documents every key).
// Every problem is reported as a SceneError whose message names the field's dotted path, the value
// found and what is allowed, e.g.
//   scene.json: materials.steel.b = -1: out of range; allowed 0 <= b <= 10
// Overrides ("--set chain.automata=400") are applied to the JSON document before validation, so they
// are checked exactly like the file's own values.
#pragma once

#include "mca/SceneDesc.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace mca {

class SceneError : public std::runtime_error {
public:
    // `path` is the dotted path of the offending field ("" for the whole document).
    SceneError(std::string path, const std::string& message)
        : std::runtime_error(message), path_(std::move(path)) {}
    const std::string& path() const { return path_; }

private:
    std::string path_;
};

// Parses and validates scene text. `origin` (a file name, or "<string>") starts every message.
// `overrides` are "dotted.path=value" assignments applied before validation; a value is read as
// JSON when it parses as JSON (numbers, true/false, arrays, "quoted strings"), else as a string.
SceneDesc parseScene(const std::string& text, const std::string& origin,
                     const std::vector<std::string>& overrides = {});

// Reads a file and parses it. A missing or unreadable file, an empty file and malformed JSON are
// SceneErrors too.
SceneDesc loadScene(const std::string& path, const std::vector<std::string>& overrides = {});

// The resolved scene: every field written with its value, defaults included, materials fully
// expanded. parseScene(sceneToJson(s)) gives back s.
std::string sceneToJson(const SceneDesc& scene);

// The built-in material presets (resources/materials.json, embedded at build time), by name.
const std::map<std::string, MaterialDesc>& materialPresets();

} // namespace mca

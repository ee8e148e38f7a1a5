// SceneIO: reads a JSON scene (schema version 1) into a SceneDesc, checking every field, and writes
// a resolved SceneDesc back as JSON.
//
// The order of work is fixed: read the text, reject empty or malformed JSON and duplicate keys,
// apply the "--set" overrides to the raw document, then validate. Validation stops at the first
// problem and throws a SceneError whose message names the dotted path of the field, the value found
// (as JSON) and what is allowed; the same ranges are documented in docs/scene-format.md, which is
// the reference for every key (keep the two in step: tst_SceneIO checks the keys).
//
// Within an object, unknown keys are reported first (a misspelt key is a better message than the
// "required field is missing" it would otherwise cause), then the fields in schema order. At the
// top level an invalid schema_version comes first of all, since it says how to read the rest.
// Keys starting with '_' are comments everywhere and are dropped. A scene has exactly the section
// of its type ("chain", "compression" or "penetration"); a section of another type is an error.
// After every field has passed its own check, the cross-field checks run (each kind's check: every
// 2D body at least 2 automata across), naming the field that fails.
//
// Each object is read by its schema table (scenes/Schema.hpp); each scene type's section by its
// kind (scenes/<Kind>.cpp, SceneKind.hpp). What is left here is the document: the JSON text, the
// overrides, the top level and the order in which the objects are read.
#include "mca/SceneIO.hpp"

#include "mca/SceneKind.hpp"
#include "scenes/Schema.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string_view>
#include <system_error>

namespace mca {

namespace {

using namespace schema;

constexpr std::size_t kMaxFileBytes = 64u << 20; // a scene is a few kB; refuse /dev/zero & co.

// First pass over the text: finds the first syntax error with its byte position (the DOM parser
// throws some errors, such as number overflow, without one) and the first duplicate key, which
// the DOM parser would silently resolve to the last value.
class PreParse : public nlohmann::json_sax<Json> {
public:
    bool null() override { return value(); }
    bool boolean(bool) override { return value(); }
    bool number_integer(number_integer_t) override { return value(); }
    bool number_unsigned(number_unsigned_t) override { return value(); }
    bool number_float(number_float_t, const string_t&) override { return value(); }
    bool string(string_t&) override { return value(); }
    bool binary(binary_t&) override { return value(); }
    bool start_object(std::size_t) override {
        frames_.push_back({true, {}, {}, 0});
        return true;
    }
    bool key(string_t& k) override {
        Frame& f = frames_.back();
        f.key = k;
        if (!f.keys.insert(k).second) {
            duplicatePath = currentPath();
            return false;
        }
        return true;
    }
    bool end_object() override { return end(); }
    bool start_array(std::size_t) override {
        frames_.push_back({false, {}, {}, 0});
        return true;
    }
    bool end_array() override { return end(); }
    bool parse_error(std::size_t position, const std::string&,
                     const nlohmann::detail::exception& ex) override {
        errorPosition = position;
        errorWhat = ex.what();
        return false;
    }

    std::optional<std::string> duplicatePath;
    std::optional<std::size_t> errorPosition; // nlohmann's chars_read_total, 1-based
    std::string errorWhat;

private:
    struct Frame {
        bool object;
        std::set<std::string> keys; // seen so far in this object
        std::string key;            // current key (objects)
        std::size_t index;          // current element (arrays)
    };
    std::vector<Frame> frames_;

    bool value() {
        if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
        return true;
    }
    bool end() {
        frames_.pop_back();
        return value();
    }
    std::string currentPath() const {
        std::string path;
        for (const Frame& f : frames_)
            path = join(path, f.object ? f.key : std::to_string(f.index));
        return path;
    }
};

// "line L, column C" of a 1-based byte position, counted as nlohmann does (the column of the last
// character read; past the end for "unexpected end of input").
std::string lineColumn(const std::string& text, std::size_t position) {
    const std::size_t at = std::min(position > 0 ? position - 1 : 0, text.size());
    std::size_t line = 1;
    std::size_t lineStart = 0;
    for (std::size_t i = 0; i < at; ++i) {
        if (text[i] == '\n') {
            ++line;
            lineStart = i + 1;
        }
    }
    return "line " + std::to_string(line) + ", column " + std::to_string(at - lineStart + 1);
}

// nlohmann's message without its "[json.exception.parse_error.101] parse error at line 3,
// column 5: " prefix, plus a hint for the commonest mistake.
std::string shortReason(std::string what) {
    if (what.starts_with('[')) {
        const auto close = what.find("] ");
        if (close != std::string::npos) what.erase(0, close + 2);
    }
    if (what.starts_with("parse error at line ")) {
        const auto colon = what.find(": ");
        if (colon != std::string::npos) what.erase(0, colon + 2);
    }
    const bool missingComma = what.find("unexpected") != std::string::npos &&
                              what.find("end of input") == std::string::npos &&
                              (what.find("expected '}'") != std::string::npos ||
                               what.find("expected ']'") != std::string::npos);
    if (missingComma) what += " (is a comma missing before it?)";
    return what;
}

std::string readFile(const std::string& path) {
    const auto cannotRead = [&](int err) {
        throw SceneError("", path + ": cannot read the file: " +
                                 std::generic_category().message(err ? err : EIO));
    };
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) cannotRead(EISDIR);
    struct Closer {
        void operator()(std::FILE* f) const { std::fclose(f); }
    };
    errno = 0;
    const std::unique_ptr<std::FILE, Closer> file(std::fopen(path.c_str(), "rb"));
    if (!file) cannotRead(errno);
    std::string text;
    char buf[1 << 16];
    for (;;) {
        const std::size_t n = std::fread(buf, 1, sizeof buf, file.get());
        text.append(buf, n);
        if (text.size() > kMaxFileBytes)
            throw SceneError("", path + ": the file is too large for a scene (over 64 MiB)");
        if (n < sizeof buf) {
            if (std::ferror(file.get())) cannotRead(errno);
            break;
        }
    }
    return text;
}

Json parseDocument(const Reader& r, const std::string& text) {
    if (text.find_first_not_of(" \t\r\n") == std::string::npos)
        r.fail("", "the file is empty; a scene is a JSON object with \"schema_version\" and "
                 "\"type\"");
    PreParse pre;
    Json::sax_parse(text, &pre);
    if (pre.errorPosition)
        r.fail("", lineColumn(text, *pre.errorPosition) +
                     ": malformed JSON: " + shortReason(pre.errorWhat));
    if (pre.duplicatePath)
        r.fail(*pre.duplicatePath,
             *pre.duplicatePath + ": duplicate key; a key may appear only once in an object");
    Json doc;
    try {
        doc = Json::parse(text);
    } catch (const Json::exception& e) { // not expected after the first pass
        r.fail("", "malformed JSON: " + shortReason(e.what()));
    }
    if (!doc.is_object()) r.fail("", "the document is not a JSON object");
    return doc;
}

// "a.b.c=value" (see SceneIO.hpp): sets one field of the raw document.
void applyOverride(const Reader& r, Json& doc, const std::string& assignment) {
    const std::string what = "override \"" + assignment + "\"";
    const auto eq = assignment.find('=');
    if (eq == std::string::npos)
        r.fail("", what + ": expected path=value, e.g. chain.automata=400");
    const std::string path = assignment.substr(0, eq);
    if (path.empty())
        r.fail("", what + ": the path before '=' is empty; expected path=value, e.g. "
                        "chain.automata=400");
    std::vector<std::string> segments;
    for (std::size_t start = 0;;) {
        const auto dot = path.find('.', start);
        segments.push_back(path.substr(start, dot - start));
        if (segments.back().empty())
            r.fail(path, what + ": empty segment in the path \"" + path + "\"");
        if (dot == std::string::npos) break;
        start = dot + 1;
    }

    Json* node = &doc;
    std::string at; // dotted path of *node
    for (const std::string& seg : segments) {
        const std::string next = join(at, seg);
        if (node->is_null()) *node = Json::object(); // create missing intermediate objects
        if (node->is_array()) {
            const bool digits = seg.find_first_not_of("0123456789") == std::string::npos;
            if (!digits)
                r.fail(next, what + ": " + at + " is an array; \"" + seg +
                               "\" is not an element index");
            const std::size_t size = node->size();
            // Indices longer than 9 digits cannot be in range; avoid stoul overflow.
            const std::size_t index = seg.size() > 9 ? size : std::stoul(seg);
            if (index >= size)
                r.fail(next, what + ": " + next + ": index out of range; " + at + " has " +
                               std::to_string(size) + " element" + (size == 1 ? "" : "s"));
            node = &(*node)[index];
        } else if (node->is_object()) {
            node = &(*node)[seg];
        } else {
            r.fail(at,
                 what + ": " + at + " is a " + typeName(*node) + ", not an object or an array");
        }
        at = next;
    }
    const std::string valueText = assignment.substr(eq + 1);
    Json value = Json::parse(valueText, nullptr, false);
    *node = value.is_discarded() ? Json(valueText) : std::move(value);
}

int schemaVersion(const Reader& r, const Json& v) {
    const std::string p = "schema_version";
    if (!v.is_number()) r.wrongType(p, v, "an integer");
    if (v.get<double>() != kSchemaVersion)
        r.notAllowed(p, v, std::to_string(kSchemaVersion) + " (the schema version this build reads)");
    return kSchemaVersion;
}

// The scene's type, and that no section of another type is there.
const SceneKind& readType(const Reader& r, const Json& doc) {
    std::vector<std::string> names;
    for (const SceneKind* k : sceneKinds()) names.emplace_back(k->name);
    const SceneKind& kind = *findSceneKind(r.choice(doc, "", "type", names, std::nullopt));
    // A section of another type would be silently ignored: most likely the type is wrong, or a
    // section was pasted from another scene. Reported before the fields, as a structural problem
    // of the document.
    const std::string type = kind.name;
    for (const SceneKind* k : sceneKinds())
        if (k != &kind && Reader::field(doc, k->name))
            r.fail(k->name, std::string(k->name) + ": not allowed for type '" + type +
                                "'; a scene has only the section of its type (\"" + type + "\")");
    return kind;
}

SceneDesc read(const Reader& r, const Json& doc) {
    SceneDesc s;
    // schema_version first: a file of another version is not worth reading further.
    if (doc.contains("schema_version")) s.schemaVersion = schemaVersion(r, doc.at("schema_version"));
    std::vector<std::string> keys{"schema_version", "type", "name", "description", "materials"};
    for (const SceneKind* k : sceneKinds()) keys.emplace_back(k->name);
    keys.insert(keys.end(), {"solver", "output"});
    r.checkKeys(doc, "", keys);
    if (!doc.contains("schema_version"))
        r.missing("schema_version", "the integer " + std::to_string(kSchemaVersion));
    const SceneKind& kind = readType(r, doc);
    s.type = kind.type;
    const std::string type = kind.name;
    s.name = r.stringField(doc, "", "name", "");
    s.description = r.stringField(doc, "", "description", "");
    readMaterials(r, doc, s);
    kind.read(r, *r.object(doc, "", type, "an object; required when type is \"" + type + "\""), s);
    const Json* solver = r.object(doc, "", "solver", "an object with at least \"end_time\"");
    r.checkKeys(*solver, "solver", solverKeyOrder());
    r.readFields(*solver, "solver", solverFields(), s.solver, s);
    if (const Json* out = r.object(doc, "", "output"))
        r.readObject(*out, "output", outputFields(), s.output, s);
    kind.check(r, s);
    return s;
}

} // namespace

SceneDesc parseScene(const std::string& text, const std::string& origin,
                     const std::vector<std::string>& overrides) {
    const Reader reader(origin);
    Json doc = parseDocument(reader, text);
    for (const auto& assignment : overrides) applyOverride(reader, doc, assignment);
    return read(reader, doc);
}

SceneDesc loadScene(const std::string& path, const std::vector<std::string>& overrides) {
    return parseScene(readFile(path), path, overrides);
}

std::string sceneToJson(const SceneDesc& scene) {
    const SceneKind& kind = sceneKind(scene.type);
    Json j;
    // Always the version this code writes, whatever the struct says: the text below is in it.
    j["schema_version"] = kSchemaVersion;
    j["type"] = kind.name;
    j["name"] = scene.name;
    j["description"] = scene.description;
    Json materials = Json::object();
    for (const auto& [key, m] : scene.materials) materials[key] = writeMaterial(m);
    j["materials"] = std::move(materials);
    // Only the section of the scene's type: a section of another type is an error when read.
    j[kind.name] = kind.write(scene);
    j["solver"] = writeObject(solverFields(), scene.solver);
    j["output"] = writeObject(outputFields(), scene.output);
    return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

} // namespace mca

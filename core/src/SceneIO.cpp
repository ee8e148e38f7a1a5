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
// After every field has passed its own check, the cross-field checks run (checkResolution: each
// 2D body at least 2 automata across), naming the field that fails.
#include "mca/SceneIO.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <set>
#include <string_view>
#include <system_error>
#include <type_traits>

namespace mca {

const char* toString(ResponseLaw law) {
    switch (law) {
    case ResponseLaw::Linear:
        return "linear";
    case ResponseLaw::ShockAdiabat:
        return "shock_adiabat";
    }
    return "unknown";
}

const char* toString(SceneType type) {
    switch (type) {
    case SceneType::Chain:
        return "chain";
    case SceneType::Compression:
        return "compression";
    case SceneType::Penetration:
        return "penetration";
    }
    return "unknown";
}

namespace {

// ordered_json keeps the document's key order, so "the first error" is the first in the file.
using Json = nlohmann::ordered_json;

constexpr std::size_t kMaxShownValue = 60;       // characters of a value quoted in a message
constexpr std::size_t kMaxFileBytes = 64u << 20; // a scene is a few kB; refuse /dev/zero & co.

// An allowed interval lo <= x <= hi; loOpen / hiOpen exclude a bound. `unit` is shown after it.
struct Range {
    double lo;
    double hi;
    bool loOpen;
    bool hiOpen;
    const char* unit;
};

// The allowed ranges of schema version 1; docs/scene-format.md states the same numbers.
constexpr Range kDensity{1.0, 1e5, false, false, "kg/m^3"};
constexpr Range kSoundSpeed{1.0, 3e4, false, false, "m/s"};
constexpr Range kSlope{0.0, 10.0, false, false, ""};
constexpr Range kShearModulus{0.0, 2e12, false, false, "Pa"};
constexpr Range kYieldStress{0.0, 1e12, true, false, "Pa"};
constexpr Range kHardening{0.0, 1e12, false, false, "Pa"};
constexpr Range kStrength{0.0, 1e12, false, false, "Pa"}; // tensile and compressive; 0 = off
constexpr Range kFailureStrain{0.0, 100.0, false, false, ""};
constexpr Range kAutomata{2.0, 1e7, false, false, ""};
constexpr Range kVelocity{-1e4, 1e4, false, false, "m/s"};
constexpr Range kCrossSection{0.0, 1e6, true, false, "m^2"};
constexpr Range kAutomatonSize{1e-9, 10.0, false, false, "m"};
constexpr Range kTimeStepFactor{0.0, 1.0, true, false, ""};
constexpr Range kEndTime{0.0, 1e3, true, false, "s"};
constexpr Range kViscosity{0.0, 10.0, false, false, ""};
constexpr Range kUpdateInterval{1.0, 1e6, false, false, ""};
constexpr Range kFriction{0.0, 2.0, false, false, ""};
constexpr Range kContactSkin{0.01, 2.0, false, false, ""}; // in automaton diameters
constexpr Range kHourglass{0.0, 1.0, false, false, ""};       // fraction of K'
constexpr Range kTangentRatio{2.0, 1e4, false, false, ""};
constexpr Range kMaxSteps{1.0, 1e12, false, false, ""};
constexpr Range kTime{0.0, 1e3, false, false, "s"};
// 2D bodies. The lower bounds only keep the numbers sane; the real minimum, 2 automata across,
// depends on solver.automaton_size and is checked once the whole scene is read.
constexpr Range kSpecimenSize{1e-6, 10.0, false, false, "m"}; // compression width and height
constexpr Range kPlateWidth{1e-6, 100.0, false, false, "m"};
constexpr Range kThickness{1e-6, 10.0, false, false, "m"};
constexpr Range kRodSize{1e-6, 100.0, false, false, "m"}; // rod width and length
constexpr Range kGap{0.0, 10.0, false, false, "m"};       // plate gap and rod standoff
constexpr Range kOrientation{-180.0, 180.0, false, false, "degrees"};
constexpr Range kObliquity{-89.0, 89.0, false, false, "degrees"};
constexpr Range kRodVelocity{0.0, 2e4, false, false, "m/s"};
constexpr Range kEdgeCoefficient{0.0, 1.0, false, false, ""};
constexpr Range kEdgeLayers{1.0, 100.0, false, false, ""};
constexpr std::size_t kMaxPlates = 20;
// solver.seed: any non-negative int64, so that it survives tools that read JSON integers as
// signed 64-bit numbers.
constexpr std::uint64_t kMaxSeed = 9223372036854775807u; // 2^63 - 1

// An enumerated field: the value and its name in the file.
template <class E> struct EnumName {
    E value;
    const char* name;
};

constexpr EnumName<SceneType> kSceneTypes[] = {{SceneType::Chain, "chain"},
                                               {SceneType::Compression, "compression"},
                                               {SceneType::Penetration, "penetration"}};
constexpr EnumName<CompressionDesc::Loading> kLoadings[] = {
    {CompressionDesc::Loading::Normal, "normal"}, {CompressionDesc::Loading::Shear, "shear"}};
constexpr EnumName<CompressionDesc::Sides> kSides[] = {
    {CompressionDesc::Sides::Periodic, "periodic"},
    {CompressionDesc::Sides::Constrained, "constrained"}};
constexpr EnumName<EdgeDesc::Kind> kEdgeKinds[] = {{EdgeDesc::Kind::Free, "free"},
                                                   {EdgeDesc::Kind::Damped, "damped"},
                                                   {EdgeDesc::Kind::Absorbing, "absorbing"}};

// Strength scatter: the meaning and the allowed range of `width` depend on the distribution.
struct ScatterKind {
    MaterialDesc::Scatter value;
    const char* name;
    Range width;
    const char* widthMeaning; // shown in messages, after the range
};
constexpr ScatterKind kScatterKinds[] = {
    // "none" ignores the width; any value another distribution allows is kept, so that switching
    // the distribution off and on again (in an editor, or with --set) loses nothing.
    {MaterialDesc::Scatter::None, "none", {0.0, 200.0, false, false, ""}, "which ignores it"},
    {MaterialDesc::Scatter::Uniform,
     "uniform",
     {0.0, 1.0, false, true, ""},
     "width is its half-width delta"},
    {MaterialDesc::Scatter::Normal,
     "normal",
     {0.0, 0.5, false, false, ""},
     "width is its coefficient of variation"},
    {MaterialDesc::Scatter::Weibull,
     "weibull",
     {1.0, 200.0, false, false, ""},
     "width is its Weibull modulus m"},
};

template <class E, std::size_t N> const char* nameOf(const EnumName<E> (&names)[N], E value) {
    for (const auto& n : names)
        if (n.value == value) return n.name;
    return "unknown";
}

template <class E, std::size_t N> std::vector<std::string> namesOf(const EnumName<E> (&names)[N]) {
    std::vector<std::string> list;
    for (const auto& n : names) list.emplace_back(n.name);
    return list;
}

const ScatterKind& scatterKind(MaterialDesc::Scatter value) {
    for (const auto& k : kScatterKinds)
        if (k.value == value) return k;
    return kScatterKinds[0];
}

bool inRange(double x, const Range& r) {
    // Written so that NaN is out of range.
    return (r.loOpen ? x > r.lo : x >= r.lo) && (r.hiOpen ? x < r.hi : x <= r.hi);
}

// A number as people write it, and as short as still reads back to the same double: 100000,
// 0.06, 2e12, 1e-9, -2700. Used for bounds and for the values quoted in messages (nlohmann would
// write 3e12 as 3000000000000.0).
std::string formatNumber(double x) {
    if (x == std::floor(x) && std::fabs(x) <= 1e7) return std::to_string(static_cast<long long>(x));
    char buf[40];
    for (int precision = 1; precision <= 17; ++precision) {
        std::snprintf(buf, sizeof buf, "%.*g", precision, x);
        if (std::strtod(buf, nullptr) == x) break;
    }
    std::string s(buf);
    const auto e = s.find('e');
    if (e == std::string::npos) return s;
    // "%g" gives "1e+12" and "1e-09"; write "1e12" and "1e-9".
    const bool negative = s[e + 1] == '-';
    std::string digits = s.substr(e + 2);
    digits.erase(0, std::min(digits.find_first_not_of('0'), digits.size() - 1));
    return s.substr(0, e) + "e" + (negative ? "-" : "") + digits;
}

std::string rangeText(std::string_view name, const Range& r) {
    std::string s = formatNumber(r.lo) + (r.loOpen ? " < " : " <= ") + std::string(name) +
                    (r.hiOpen ? " < " : " <= ") + formatNumber(r.hi);
    if (*r.unit) s += std::string(" ") + r.unit;
    return s;
}

// The value as JSON, cut to kMaxShownValue characters (never inside a UTF-8 sequence).
std::string shown(const Json& v) {
    if (v.is_number_float()) return formatNumber(v.get<double>()); // JSON can hold no NaN/inf
    std::string s = v.dump(-1, ' ', false, Json::error_handler_t::replace);
    if (s.size() <= kMaxShownValue) return s;
    std::size_t cut = kMaxShownValue - 3;
    while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
    return s.substr(0, cut) + "...";
}

const char* typeName(const Json& v) {
    switch (v.type()) {
    case Json::value_t::null:
        return "null";
    case Json::value_t::boolean:
        return "boolean";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float:
        return "number";
    case Json::value_t::string:
        return "string";
    case Json::value_t::array:
        return "array";
    case Json::value_t::object:
        return "object";
    default:
        return "value";
    }
}

std::string join(const std::string& path, std::string_view key) {
    return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string quotedList(const std::vector<std::string>& values) {
    std::string s;
    for (const auto& v : values) s += (s.empty() ? "\"" : ", \"") + v + "\"";
    return s;
}

std::vector<std::string> presetNames() {
    std::vector<std::string> names;
    for (const auto& [name, m] : materialPresets()) names.push_back(name);
    return names;
}

std::string presetList() {
    std::string s;
    for (const auto& name : presetNames()) s += (s.empty() ? "" : ", ") + name;
    return s;
}

bool isComment(std::string_view key) {
    return key.starts_with('_');
}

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

// Everything that needs the origin for its messages.
class SceneReader {
public:
    explicit SceneReader(std::string origin) : origin_(std::move(origin)) {}

    [[noreturn]] void fail(const std::string& path, const std::string& message) const {
        throw SceneError(path, origin_ + ": " + message);
    }

    Json parseDocument(const std::string& text) const {
        if (text.find_first_not_of(" \t\r\n") == std::string::npos)
            fail("", "the file is empty; a scene is a JSON object with \"schema_version\" and "
                     "\"type\"");
        PreParse pre;
        Json::sax_parse(text, &pre);
        if (pre.errorPosition)
            fail("", lineColumn(text, *pre.errorPosition) +
                         ": malformed JSON: " + shortReason(pre.errorWhat));
        if (pre.duplicatePath)
            fail(*pre.duplicatePath,
                 *pre.duplicatePath + ": duplicate key; a key may appear only once in an object");
        Json doc;
        try {
            doc = Json::parse(text);
        } catch (const Json::exception& e) { // not expected after the first pass
            fail("", "malformed JSON: " + shortReason(e.what()));
        }
        if (!doc.is_object()) fail("", "the document is not a JSON object");
        return doc;
    }

    // "a.b.c=value" (see SceneIO.hpp): sets one field of the raw document.
    void applyOverride(Json& doc, const std::string& assignment) const {
        const std::string what = "override \"" + assignment + "\"";
        const auto eq = assignment.find('=');
        if (eq == std::string::npos)
            fail("", what + ": expected path=value, e.g. chain.automata=400");
        const std::string path = assignment.substr(0, eq);
        if (path.empty())
            fail("", what + ": the path before '=' is empty; expected path=value, e.g. "
                            "chain.automata=400");
        std::vector<std::string> segments;
        for (std::size_t start = 0;;) {
            const auto dot = path.find('.', start);
            segments.push_back(path.substr(start, dot - start));
            if (segments.back().empty())
                fail(path, what + ": empty segment in the path \"" + path + "\"");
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
                    fail(next, what + ": " + at + " is an array; \"" + seg +
                                   "\" is not an element index");
                const std::size_t size = node->size();
                // Indices longer than 9 digits cannot be in range; avoid stoul overflow.
                const std::size_t index = seg.size() > 9 ? size : std::stoul(seg);
                if (index >= size)
                    fail(next, what + ": " + next + ": index out of range; " + at + " has " +
                                   std::to_string(size) + " element" + (size == 1 ? "" : "s"));
                node = &(*node)[index];
            } else if (node->is_object()) {
                node = &(*node)[seg];
            } else {
                fail(at,
                     what + ": " + at + " is a " + typeName(*node) + ", not an object or an array");
            }
            at = next;
        }
        const std::string valueText = assignment.substr(eq + 1);
        Json value = Json::parse(valueText, nullptr, false);
        *node = value.is_discarded() ? Json(valueText) : std::move(value);
    }

    SceneDesc read(const Json& doc) const {
        SceneDesc s;
        // schema_version first: a file of another version is not worth reading further.
        if (doc.contains("schema_version"))
            s.schemaVersion = schemaVersion(doc.at("schema_version"));
        checkKeys(doc, "",
                  {"schema_version", "type", "name", "description", "materials", "chain",
                   "compression", "penetration", "solver", "output"});
        if (!doc.contains("schema_version"))
            missing("schema_version", "the integer " + std::to_string(kSchemaVersion));
        s.type = enumField(doc, "", "type", kSceneTypes, std::nullopt);
        // A section of another type would be silently ignored: most likely the type is wrong, or
        // a section was pasted from another scene. Reported before the fields, as a structural
        // problem of the document.
        const std::string type = toString(s.type);
        for (const auto& t : kSceneTypes)
            if (t.value != s.type && field(doc, t.name))
                fail(t.name, std::string(t.name) + ": not allowed for type '" + type +
                                 "'; a scene has only the section of its type (\"" + type + "\")");
        s.name = stringField(doc, "", "name", "");
        s.description = stringField(doc, "", "description", "");
        readMaterials(doc, s);
        const std::string sectionWhat = "an object; required when type is \"" + type + "\"";
        const Json* section = object(doc, "", type, sectionWhat);
        switch (s.type) {
        case SceneType::Chain:
            readChain(*section, s);
            break;
        case SceneType::Compression:
            readCompression(*section, s);
            break;
        case SceneType::Penetration:
            readPenetration(*section, s);
            break;
        }
        readSolver(object(doc, "", "solver", "an object with at least \"end_time\""), s.solver);
        if (const Json* out = object(doc, "", "output")) readOutput(*out, s.output);
        checkResolution(s);
        return s;
    }

private:
    std::string origin_;

    [[noreturn]] void missing(const std::string& path, const std::string& allowed) const {
        fail(path, path + ": required field is missing (" + allowed + ")");
    }
    [[noreturn]] void wrongType(const std::string& path, const Json& v,
                                const std::string& expected) const {
        fail(path,
             path + " = " + shown(v) + ": wrong type (" + typeName(v) + "); expected " + expected);
    }
    [[noreturn]] void notAllowed(const std::string& path, const Json& v,
                                 const std::string& allowed) const {
        fail(path, path + " = " + shown(v) + ": not allowed; allowed values: " + allowed);
    }

    void checkKeys(const Json& obj, const std::string& path,
                   std::initializer_list<std::string_view> allowed) const {
        for (const auto& item : obj.items()) {
            const std::string& key = item.key();
            if (isComment(key)) continue;
            bool known = false;
            for (const auto a : allowed) known = known || key == a;
            if (known) continue;
            std::string list;
            for (const auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
            fail(join(path, key), join(path, key) + ": unknown key; allowed keys: " + list);
        }
    }

    static const Json* field(const Json& obj, const std::string& key) {
        const auto it = obj.find(key);
        return it == obj.end() ? nullptr : &*it;
    }

    // `note` follows the range in the message (when the range depends on another field).
    double numberValue(const Json& v, const std::string& path, std::string_view name,
                       const Range& r, const std::string& note = "") const {
        if (!v.is_number()) wrongType(path, v, "a number"); // booleans are not numbers
        const double x = v.get<double>();
        if (!inRange(x, r))
            fail(path,
                 path + " = " + shown(v) + ": out of range; allowed " + rangeText(name, r) + note);
        return x;
    }

    // `hint` is appended to the "required field is missing" explanation.
    double number(const Json& obj, const std::string& path, const std::string& key, const Range& r,
                  std::optional<double> fallback, const std::string& hint = "",
                  const std::string& note = "") const {
        const Json* v = field(obj, key);
        if (!v) {
            if (!fallback) missing(join(path, key), "a number, " + rangeText(key, r) + note + hint);
            return *fallback;
        }
        return numberValue(*v, join(path, key), key, r, note);
    }

    bool boolean(const Json& obj, const std::string& path, const std::string& key,
                 bool fallback) const {
        const Json* v = field(obj, key);
        if (!v) return fallback;
        if (!v->is_boolean()) wrongType(join(path, key), *v, "a boolean (true or false)");
        return v->get<bool>();
    }

    // A 64-bit unsigned integer field (solver.seed). The generic integer() goes through a double,
    // which holds integers exactly only up to 2^53; here the JSON integer is taken as it is.
    std::uint64_t unsignedInteger(const Json& obj, const std::string& path, const std::string& key,
                                  std::uint64_t max, std::uint64_t fallback) const {
        const std::string p = join(path, key);
        const Json* v = field(obj, key);
        if (!v) return fallback;
        if (!v->is_number()) wrongType(p, *v, "an integer");
        const std::string allowed = "allowed 0 <= " + key + " <= " + std::to_string(max);
        const auto outOfRange = [&] {
            fail(p, p + " = " + shown(*v) + ": out of range; " + allowed);
        };
        if (v->is_number_unsigned()) { // nlohmann reads every non-negative integer as unsigned
            const auto u = v->get<std::uint64_t>();
            if (u > max) outOfRange();
            return u;
        }
        if (v->is_number_integer()) outOfRange(); // a negative integer
        const double x = v->get<double>();
        if (x != std::floor(x)) fail(p, p + " = " + shown(*v) + ": must be an integer; " + allowed);
        // 2^63 is a double exactly; every integral double below it converts exactly.
        if (!(x >= 0 && x < 9223372036854775808.0) || static_cast<std::uint64_t>(x) > max)
            outOfRange();
        return static_cast<std::uint64_t>(x);
    }

    // An integer field accepts 100 and 100.0 but not 100.5. Ranges stay far below 2^53, so the
    // double holds every allowed value exactly.
    int integer(const Json& obj, const std::string& path, const std::string& key, const Range& r,
                std::optional<int> fallback) const {
        const std::string p = join(path, key);
        const Json* v = field(obj, key);
        if (!v) {
            if (!fallback) missing(p, "an integer, " + rangeText(key, r));
            return *fallback;
        }
        if (!v->is_number()) wrongType(p, *v, "an integer");
        const double x = v->get<double>();
        if (v->is_number_float() && std::isfinite(x) && x != std::floor(x))
            fail(p, p + " = " + shown(*v) + ": must be an integer; allowed " + rangeText(key, r));
        if (!inRange(x, r))
            fail(p, p + " = " + shown(*v) + ": out of range; allowed " + rangeText(key, r));
        return static_cast<int>(x);
    }

    int schemaVersion(const Json& v) const {
        const std::string p = "schema_version";
        if (!v.is_number()) wrongType(p, v, "an integer");
        if (v.get<double>() != kSchemaVersion)
            notAllowed(p, v,
                       std::to_string(kSchemaVersion) + " (the schema version this build reads)");
        return kSchemaVersion;
    }

    std::string stringField(const Json& obj, const std::string& path, const std::string& key,
                            const std::string& fallback) const {
        const Json* v = field(obj, key);
        if (!v) return fallback;
        if (!v->is_string()) wrongType(join(path, key), *v, "a string");
        return v->get<std::string>();
    }

    // A string that must be one of `allowed`.
    std::string choice(const Json& obj, const std::string& path, const std::string& key,
                       const std::vector<std::string>& allowed,
                       const std::optional<std::string>& fallback) const {
        const std::string p = join(path, key);
        const Json* v = field(obj, key);
        if (!v) {
            if (!fallback) missing(p, "allowed values: " + quotedList(allowed));
            return *fallback;
        }
        if (!v->is_string()) wrongType(p, *v, "a string");
        const auto s = v->get<std::string>();
        for (const auto& a : allowed)
            if (s == a) return s;
        notAllowed(p, *v, quotedList(allowed));
    }

    // choice() for an enumerated field, by its table of names.
    template <class E, std::size_t N>
    E enumField(const Json& obj, const std::string& path, const std::string& key,
                const EnumName<E> (&names)[N],
                std::optional<std::type_identity_t<E>> fallback) const {
        const std::string s =
            choice(obj, path, key, namesOf(names),
                   fallback ? std::optional<std::string>(nameOf(names, *fallback)) : std::nullopt);
        for (const auto& n : names)
            if (s == n.name) return n.value;
        return names[0].value; // not reached: choice() accepts only these names
    }

    // An object field: nullptr when absent and optional (`requiredWhat` empty).
    const Json* object(const Json& obj, const std::string& path, const std::string& key,
                       const std::string& requiredWhat = "") const {
        const Json* v = field(obj, key);
        if (!v) {
            if (!requiredWhat.empty()) missing(join(path, key), requiredWhat);
            return nullptr;
        }
        if (!v->is_object()) wrongType(join(path, key), *v, "an object");
        return v;
    }

    void readMaterials(const Json& doc, SceneDesc& s) const {
        const Json* materials = object(doc, "", "materials");
        if (!materials) return;
        for (const auto& item : materials->items()) {
            const std::string& key = item.key();
            if (isComment(key)) continue;
            const std::string path = "materials." + key;
            // The name is a segment of dotted paths (materials.NAME.density, --set).
            if (key.empty() || key.find('.') != std::string::npos)
                fail(path, "materials: \"" + key +
                               "\": a material name must be non-empty and "
                               "contain no '.'");
            if (!item.value().is_object()) wrongType(path, item.value(), "an object");
            s.materials[key] = readMaterial(item.value(), key, path);
        }
    }

    // The override rule: fields given replace the preset's; the preset is "preset", else the key
    // itself when it names one (so that --set materials.steel.density=8000 works on a scene that
    // only names "steel"), else none and the five fields of the pair response are required. The
    // hardening, fracture and scatter fields are always optional: 0 (or no scatter) switches
    // each off, which is what a material that does not mention them means.
    MaterialDesc readMaterial(const Json& obj, const std::string& key,
                              const std::string& path) const {
        checkKeys(obj, path,
                  {"preset", "description", "density", "c0", "b", "shear_modulus", "yield_stress",
                   "hardening_modulus", "tensile_strength", "failure_strain",
                   "compressive_strength", "scatter"});
        const auto& presets = materialPresets();
        std::string preset;
        if (field(obj, "preset"))
            preset = choice(obj, path, "preset", presetNames(), std::nullopt);
        else if (presets.count(key))
            preset = key;

        MaterialDesc m;
        if (!preset.empty()) m = presets.at(preset);
        m.name = key;
        m.preset = preset;
        const auto base = [&](double presetValue) {
            return preset.empty() ? std::nullopt : std::optional<double>(presetValue);
        };
        const std::string hint =
            preset.empty() ? "; \"" + key +
                                 "\" is not a preset, so without \"preset\" all of density, c0, "
                                 "b, shear_modulus and yield_stress are required"
                           : "";
        m.density = number(obj, path, "density", kDensity, base(m.density), hint);
        m.c0 = number(obj, path, "c0", kSoundSpeed, base(m.c0), hint);
        m.b = number(obj, path, "b", kSlope, base(m.b), hint);
        m.shearModulus =
            number(obj, path, "shear_modulus", kShearModulus, base(m.shearModulus), hint);
        m.yieldStress = number(obj, path, "yield_stress", kYieldStress, base(m.yieldStress), hint);
        m.hardeningModulus = number(obj, path, "hardening_modulus", kHardening, m.hardeningModulus);
        m.tensileStrength = number(obj, path, "tensile_strength", kStrength, m.tensileStrength);
        m.failureStrain = number(obj, path, "failure_strain", kFailureStrain, m.failureStrain);
        m.compressiveStrength =
            number(obj, path, "compressive_strength", kStrength, m.compressiveStrength);
        if (const Json* scatter = object(obj, path, "scatter"))
            readScatter(*scatter, join(path, "scatter"), m);
        m.description = stringField(obj, path, "description", m.description);
        return m;
    }

    // A "scatter" object replaces the preset's scatter as a whole (its absent fields take their
    // defaults, not the preset's): a distribution and its width only make sense together.
    void readScatter(const Json& obj, const std::string& path, MaterialDesc& m) const {
        checkKeys(obj, path, {"distribution", "width"});
        std::vector<std::string> names;
        for (const auto& k : kScatterKinds) names.emplace_back(k.name);
        const std::string name = choice(obj, path, "distribution", names, "none");
        const ScatterKind* kind = &kScatterKinds[0];
        for (const auto& k : kScatterKinds)
            if (name == k.name) kind = &k;
        m.scatter = kind->value;
        const std::string note =
            std::string(" for distribution \"") + kind->name + "\" (" + kind->widthMeaning + ")";
        // The default 0.1 suits uniform and normal; no Weibull modulus is a sensible default.
        const bool needsWidth = kind->value == MaterialDesc::Scatter::Weibull;
        const std::optional<double> fallback =
            needsWidth ? std::nullopt : std::optional<double>(MaterialDesc{}.scatterWidth);
        m.scatterWidth = number(obj, path, "width", kind->width, fallback, "", note);
    }

    // The "material" field of a body: a key of "materials", or a preset, which is then added to
    // the resolved materials as if the scene had "<preset>": {} (so SceneDesc::material() finds
    // every material a body names).
    std::string bodyMaterial(const Json& obj, const std::string& path, SceneDesc& s) const {
        const std::string p = join(path, "material");
        const std::string allowedMaterials =
            "a key of \"materials\" or a preset (" + presetList() + ")";
        const Json* material = field(obj, "material");
        if (!material) missing(p, allowedMaterials);
        if (!material->is_string()) wrongType(p, *material, "a string");
        const std::string key = material->get<std::string>();
        if (!s.materials.count(key)) {
            const auto preset = materialPresets().find(key);
            if (preset == materialPresets().end())
                fail(p, p + " = " + shown(*material) +
                            ": unknown material; allowed: " + allowedMaterials);
            s.materials[key] = preset->second; // name == preset == the key
        }
        return key;
    }

    void readChain(const Json& chain, SceneDesc& s) const {
        const std::string path = "chain";
        checkKeys(chain, path,
                  {"automata", "material", "driven_velocity", "cross_section", "right_end"});
        ChainDesc& c = s.chain;
        c.automata = integer(chain, path, "automata", kAutomata, std::nullopt);
        c.material = bodyMaterial(chain, path, s);
        c.drivenVelocity = number(chain, path, "driven_velocity", kVelocity, std::nullopt);
        c.crossSection = number(chain, path, "cross_section", kCrossSection, 1.0);
        c.rightEnd = choice(chain, path, "right_end", {"fixed", "free"}, "fixed") == "free"
                         ? ChainDesc::RightEnd::Free
                         : ChainDesc::RightEnd::Fixed;
    }

    void readCompression(const Json& obj, SceneDesc& s) const {
        const std::string path = "compression";
        checkKeys(obj, path,
                  {"width", "height", "material", "velocity", "loading", "sides", "orientation"});
        const CompressionDesc defaults;
        CompressionDesc& c = s.compression;
        c.width = number(obj, path, "width", kSpecimenSize, std::nullopt);
        c.height = number(obj, path, "height", kSpecimenSize, std::nullopt);
        c.material = bodyMaterial(obj, path, s);
        c.velocity = number(obj, path, "velocity", kVelocity, std::nullopt);
        c.loading = enumField(obj, path, "loading", kLoadings, defaults.loading);
        c.sides = enumField(obj, path, "sides", kSides, defaults.sides);
        c.orientation = number(obj, path, "orientation", kOrientation, defaults.orientation);
        // Periodic sides join the left column to the right one: only the two orientations whose
        // lattice repeats along x (close-packed rows along x or along y) can be made periodic.
        if (c.sides == CompressionDesc::Sides::Periodic && c.orientation != 0.0 &&
            c.orientation != 30.0)
            fail("compression.orientation",
                 "compression.orientation = " + shown(obj.at("orientation")) +
                     ": not allowed with compression.sides = \"periodic\"; allowed values: 0, 30 "
                     "(any -180 <= orientation <= 180 degrees with sides \"constrained\")");
    }

    void readPenetration(const Json& obj, SceneDesc& s) const {
        const std::string path = "penetration";
        checkKeys(obj, path, {"plates", "rod", "edges"});
        PenetrationDesc& p = s.penetration;

        const std::string platesPath = "penetration.plates";
        const std::string platesWhat =
            "an array of 1 to " + std::to_string(kMaxPlates) + " plate objects";
        const Json* plates = field(obj, "plates");
        if (!plates) missing(platesPath, platesWhat);
        if (!plates->is_array()) wrongType(platesPath, *plates, platesWhat);
        if (plates->empty() || plates->size() > kMaxPlates)
            fail(platesPath, platesPath + " = " + shown(*plates) + ": has " +
                                 std::to_string(plates->size()) + " plates; allowed 1 to " +
                                 std::to_string(kMaxPlates));
        p.plates.clear();
        for (std::size_t i = 0; i < plates->size(); ++i) {
            const std::string ppath = platesPath + "." + std::to_string(i);
            const Json& pj = (*plates)[i];
            if (!pj.is_object()) wrongType(ppath, pj, "an object");
            checkKeys(pj, ppath, {"width", "thickness", "gap", "material", "orientation"});
            const PlateDesc defaults;
            PlateDesc plate;
            plate.width = number(pj, ppath, "width", kPlateWidth, std::nullopt);
            plate.thickness = number(pj, ppath, "thickness", kThickness, std::nullopt);
            plate.gap = number(pj, ppath, "gap", kGap, defaults.gap);
            plate.material = bodyMaterial(pj, ppath, s);
            plate.orientation =
                number(pj, ppath, "orientation", kOrientation, defaults.orientation);
            p.plates.push_back(std::move(plate));
        }

        const std::string rpath = "penetration.rod";
        const Json& rod =
            *object(obj, path, "rod", "an object with width, length, velocity and material");
        checkKeys(
            rod, rpath,
            {"width", "length", "velocity", "obliquity", "standoff", "material", "orientation"});
        const RodDesc rodDefaults;
        RodDesc& r = p.rod;
        r.width = number(rod, rpath, "width", kRodSize, std::nullopt);
        r.length = number(rod, rpath, "length", kRodSize, std::nullopt);
        r.velocity = number(rod, rpath, "velocity", kRodVelocity, std::nullopt);
        r.obliquity = number(rod, rpath, "obliquity", kObliquity, rodDefaults.obliquity);
        r.standoff = number(rod, rpath, "standoff", kGap, rodDefaults.standoff);
        r.material = bodyMaterial(rod, rpath, s);
        r.orientation = number(rod, rpath, "orientation", kOrientation, rodDefaults.orientation);

        p.edges = EdgeDesc{};
        if (const Json* edges = object(obj, path, "edges")) {
            const std::string epath = "penetration.edges";
            checkKeys(*edges, epath, {"kind", "coefficient", "layers"});
            const EdgeDesc defaults;
            p.edges.kind = enumField(*edges, epath, "kind", kEdgeKinds, defaults.kind);
            p.edges.coefficient =
                number(*edges, epath, "coefficient", kEdgeCoefficient, defaults.coefficient);
            p.edges.layers = integer(*edges, epath, "layers", kEdgeLayers, defaults.layers);
        }
    }

    void readSolver(const Json* solver, SolverDesc& d) const {
        const std::string path = "solver";
        checkKeys(*solver, path,
                  {"automaton_size", "time_step_factor", "end_time", "response", "viscosity",
                   "time_step_update_interval", "many_body", "plasticity", "fracture", "friction",
                   "contact_skin", "hourglass", "seed", "capped_tangent_ratio", "max_steps",
                   "exact_reference"});
        const SolverDesc defaults;
        d.automatonSize =
            number(*solver, path, "automaton_size", kAutomatonSize, defaults.automatonSize);
        d.timeStepFactor =
            number(*solver, path, "time_step_factor", kTimeStepFactor, defaults.timeStepFactor);
        d.endTime = number(*solver, path, "end_time", kEndTime, std::nullopt);
        d.response = choice(*solver, path, "response", {"linear", "shock_adiabat"},
                            "shock_adiabat") == "linear"
                         ? ResponseLaw::Linear
                         : ResponseLaw::ShockAdiabat;
        if (const Json* v = object(*solver, path, "viscosity")) {
            const std::string vpath = "solver.viscosity";
            checkKeys(*v, vpath, {"quadratic", "linear", "shear"});
            d.viscosity.quadratic =
                number(*v, vpath, "quadratic", kViscosity, defaults.viscosity.quadratic);
            d.viscosity.linear = number(*v, vpath, "linear", kViscosity, defaults.viscosity.linear);
            d.viscosity.shear = number(*v, vpath, "shear", kViscosity, defaults.viscosity.shear);
        }
        d.timeStepUpdateInterval = integer(*solver, path, "time_step_update_interval",
                                           kUpdateInterval, defaults.timeStepUpdateInterval);
        d.manyBody = boolean(*solver, path, "many_body", defaults.manyBody);
        d.exactReference = boolean(*solver, path, "exact_reference", defaults.exactReference);
        d.plasticity = boolean(*solver, path, "plasticity", defaults.plasticity);
        d.fracture = boolean(*solver, path, "fracture", defaults.fracture);
        d.friction = number(*solver, path, "friction", kFriction, defaults.friction);
        d.contactSkin = number(*solver, path, "contact_skin", kContactSkin, defaults.contactSkin);
        d.hourglass = number(*solver, path, "hourglass", kHourglass, defaults.hourglass);
        d.seed = unsignedInteger(*solver, path, "seed", kMaxSeed, defaults.seed);
        d.cappedTangentRatio = number(*solver, path, "capped_tangent_ratio", kTangentRatio,
                                      defaults.cappedTangentRatio);
        d.maxStepsGuard = number(*solver, path, "max_steps", kMaxSteps, defaults.maxStepsGuard);
    }

    // The cross-field check of 2D scenes, once every field is known: a body must be at least 2
    // automata across in each direction, or the lattice fill gives it no interior pair to load
    // (and a body thinner than one automaton would silently vanish).
    void checkResolution(const SceneDesc& s) const {
        const double d = s.solver.automatonSize;
        // Doubling is exact in binary, so a size written as exactly 2 d passes without a
        // tolerance.
        const auto atLeastTwo = [&](const std::string& path, double size) {
            if (size >= 2 * d) return;
            const std::string name = path.substr(path.rfind('.') + 1);
            fail(path,
                 path + " = " + formatNumber(size) +
                     ": smaller than 2 automata of solver.automaton_size = " + formatNumber(d) +
                     "; allowed " + name + " >= " + formatNumber(2 * d) + " m");
        };
        switch (s.type) {
        case SceneType::Chain:
            return; // 1D: chain.automata >= 2 is checked with the field
        case SceneType::Compression:
            atLeastTwo("compression.width", s.compression.width);
            atLeastTwo("compression.height", s.compression.height);
            return;
        case SceneType::Penetration:
            for (std::size_t i = 0; i < s.penetration.plates.size(); ++i) {
                const std::string p = "penetration.plates." + std::to_string(i);
                atLeastTwo(p + ".width", s.penetration.plates[i].width);
                atLeastTwo(p + ".thickness", s.penetration.plates[i].thickness);
            }
            atLeastTwo("penetration.rod.width", s.penetration.rod.width);
            atLeastTwo("penetration.rod.length", s.penetration.rod.length);
            return;
        }
    }

    void readOutput(const Json& out, OutputDesc& o) const {
        const std::string path = "output";
        checkKeys(out, path, {"history_interval", "profile_times"});
        o.historyInterval = number(out, path, "history_interval", kTime, 0.0);
        if (const Json* times = field(out, "profile_times")) {
            if (!times->is_array()) wrongType("output.profile_times", *times, "an array");
            for (std::size_t i = 0; i < times->size(); ++i)
                o.profileTimes.push_back(numberValue(
                    (*times)[i], "output.profile_times." + std::to_string(i), "t", kTime));
        }
    }
};

} // namespace

SceneDesc parseScene(const std::string& text, const std::string& origin,
                     const std::vector<std::string>& overrides) {
    const SceneReader reader(origin);
    Json doc = reader.parseDocument(text);
    for (const auto& assignment : overrides) reader.applyOverride(doc, assignment);
    return reader.read(doc);
}

SceneDesc loadScene(const std::string& path, const std::vector<std::string>& overrides) {
    return parseScene(readFile(path), path, overrides);
}

std::string sceneToJson(const SceneDesc& scene) {
    Json j;
    // Always the version this code writes, whatever the struct says: the text below is in it.
    j["schema_version"] = kSchemaVersion;
    j["type"] = toString(scene.type);
    j["name"] = scene.name;
    j["description"] = scene.description;

    Json materials = Json::object();
    for (const auto& [key, m] : scene.materials) {
        Json mj;
        if (!m.preset.empty()) mj["preset"] = m.preset;
        if (!m.description.empty()) mj["description"] = m.description;
        mj["density"] = m.density;
        mj["c0"] = m.c0;
        mj["b"] = m.b;
        mj["shear_modulus"] = m.shearModulus;
        mj["yield_stress"] = m.yieldStress;
        mj["hardening_modulus"] = m.hardeningModulus;
        mj["tensile_strength"] = m.tensileStrength;
        mj["failure_strain"] = m.failureStrain;
        mj["compressive_strength"] = m.compressiveStrength;
        mj["scatter"] = {{"distribution", scatterKind(m.scatter).name}, {"width", m.scatterWidth}};
        materials[key] = std::move(mj);
    }
    j["materials"] = std::move(materials);

    // Only the section of the scene's type: a section of another type is an error when read.
    switch (scene.type) {
    case SceneType::Chain: {
        const ChainDesc& c = scene.chain;
        j["chain"] = {{"automata", c.automata},
                      {"material", c.material},
                      {"driven_velocity", c.drivenVelocity},
                      {"cross_section", c.crossSection},
                      {"right_end", c.rightEnd == ChainDesc::RightEnd::Free ? "free" : "fixed"}};
        break;
    }
    case SceneType::Compression: {
        const CompressionDesc& c = scene.compression;
        j["compression"] = {{"width", c.width},
                            {"height", c.height},
                            {"material", c.material},
                            {"velocity", c.velocity},
                            {"loading", nameOf(kLoadings, c.loading)},
                            {"sides", nameOf(kSides, c.sides)},
                            {"orientation", c.orientation}};
        break;
    }
    case SceneType::Penetration: {
        const PenetrationDesc& p = scene.penetration;
        Json plates = Json::array();
        for (const PlateDesc& plate : p.plates)
            plates.push_back({{"width", plate.width},
                              {"thickness", plate.thickness},
                              {"gap", plate.gap},
                              {"material", plate.material},
                              {"orientation", plate.orientation}});
        const RodDesc& r = p.rod;
        j["penetration"] = {{"plates", std::move(plates)},
                            {"rod",
                             {{"width", r.width},
                              {"length", r.length},
                              {"velocity", r.velocity},
                              {"obliquity", r.obliquity},
                              {"standoff", r.standoff},
                              {"material", r.material},
                              {"orientation", r.orientation}}},
                            {"edges",
                             {{"kind", nameOf(kEdgeKinds, p.edges.kind)},
                              {"coefficient", p.edges.coefficient},
                              {"layers", p.edges.layers}}}};
        break;
    }
    }

    const SolverDesc& d = scene.solver;
    j["solver"] = {{"automaton_size", d.automatonSize},
                   {"time_step_factor", d.timeStepFactor},
                   {"end_time", d.endTime},
                   {"response", toString(d.response)},
                   {"viscosity",
                    {{"quadratic", d.viscosity.quadratic},
                     {"linear", d.viscosity.linear},
                     {"shear", d.viscosity.shear}}},
                   {"time_step_update_interval", d.timeStepUpdateInterval},
                   {"many_body", d.manyBody},
                   {"exact_reference", d.exactReference},
                   {"plasticity", d.plasticity},
                   {"fracture", d.fracture},
                   {"friction", d.friction},
                   {"contact_skin", d.contactSkin},
                   {"hourglass", d.hourglass},
                   {"seed", d.seed},
                   {"capped_tangent_ratio", d.cappedTangentRatio},
                   {"max_steps", d.maxStepsGuard}};

    j["output"] = {{"history_interval", scene.output.historyInterval},
                   {"profile_times", scene.output.profileTimes}};
    return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

} // namespace mca

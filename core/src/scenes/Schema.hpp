// Schema: the tables every object of a scene file is read, checked and written by, and the reader
// that applies them (private to mca_core).
//
// A table is a list of Field<T> rows, one per key of a JSON object, in the order the fields are
// read and written: its key, its kind (number, integer, choice, ...), its allowed range, whether
// it is required, a help text, and the member of T it fills. A field left out keeps the value T
// already holds (the struct's default, or a material preset's value). Reading an object checks its
// keys against the table (unknown keys first), then reads the rows in order; writing it writes
// the rows in the same order. The messages are those of docs/scene-format.md: the field's dotted
// path, the value found (as JSON) and what is allowed.
//
// A new field of an object is one row here (its member in SceneDesc.hpp, its line in
// docs/scene-format.md, and for a material its value in resources/materials.json).
#pragma once

#include "mca/SceneDesc.hpp"
#include "mca/SceneIO.hpp"
#include "mca/SceneKind.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace mca::schema {

// ordered_json keeps the document's key order, so "the first error" is the first in the file.
using Json = nlohmann::ordered_json;

// An allowed interval lo <= x <= hi; loOpen / hiOpen exclude a bound. `unit` is shown after it.
struct Range {
    double lo = 0.0;
    double hi = 0.0;
    bool loOpen = false;
    bool hiOpen = false;
    const char* unit = "";
};

// An enumerated value and its name in the file. EnumNames<E>::list holds every value of E, the
// default's name first where the field has one (the order of "allowed values" in messages).
template <class E> struct EnumName {
    E value;
    const char* name;
};
template <class E> struct EnumNames; // specialised next to the table that uses E
// Defines EnumNames<E> (in namespace mca::schema): MCA_ENUM_NAMES(E, {E::A, "a"}, {E::B, "b"}).
#define MCA_ENUM_NAMES(E, ...)                                                                     \
    template <> struct EnumNames<E> { static constexpr EnumName<E> list[] = {__VA_ARGS__}; }

template <class E> const char* nameOf(E value) {
    for (const auto& n : EnumNames<E>::list)
        if (n.value == value) return n.name;
    return "unknown";
}
template <class E> std::vector<std::string> namesOf() {
    std::vector<std::string> names;
    for (const auto& n : EnumNames<E>::list) names.emplace_back(n.name);
    return names;
}
template <class E> E valueOf(const std::string& name) {
    for (const auto& n : EnumNames<E>::list)
        if (name == n.name) return n.value;
    return EnumNames<E>::list[0].value; // not reached: the reader accepts only these names
}

// Message pieces.
std::string formatNumber(double x); // as people write it: 100000, 0.06, 2e12, 1e-9
std::string rangeText(std::string_view name, const Range& r); // "0 <= b <= 10"
std::string shown(const Json& v); // the value as JSON, cut to 60 characters
const char* typeName(const Json& v);
std::string join(const std::string& path, std::string_view key);
std::string quotedList(const std::vector<std::string>& values);
bool isComment(std::string_view key); // keys starting with '_'
bool inRange(double x, const Range& r);

enum class Kind {
    Number,   // a JSON number in `range`
    Integer,  // a number with no fractional part, in `range`
    Unsigned, // a 64-bit unsigned integer, 0 <= x <= `max`
    Boolean,
    Text,     // any string
    Choice,   // one of `choices()`
    Material, // a key of "materials" or a preset (body materials; added to the scene's list)
    Object,   // a nested object, read by `read`
    Custom    // read by `read` from the raw value (nullptr when absent): arrays
};

enum class Presence {
    Optional, // left out: keeps the value the struct holds
    Required,
    Preset // optional in a material that has a preset, else required (with a hint)
};

class Reader;

template <class T> struct Field {
    const char* key;
    Kind kind;
    const char* help = "";
    Range range{};
    Presence presence = Presence::Optional;
    std::uint64_t max = 0;                           // Unsigned
    std::vector<std::string> (*choices)() = nullptr; // Choice
    Json (*get)(const T&) = nullptr;                 // the value as written (sceneToJson)
    void (*put)(T&, const Json&) = nullptr;          // a checked value into the struct
    // Object and Custom: reads the value into the struct. Object: `requiredWhat` is the
    // explanation when it is missing ("" when it is optional).
    void (*read)(const Reader&, const Json* value, const std::string& path, T& out,
                 SceneDesc& scene) = nullptr;
    const char* requiredWhat = "";
};

template <class T> using Table = std::span<const Field<T>>;

// The class and the type of a data member, from a pointer to it.
template <auto M> struct MemberOf;
template <class C, class V, V C::*M> struct MemberOf<M> {
    using Class = C;
    using Value = V;
};
template <auto M> using ClassOf = typename MemberOf<M>::Class;

// Rows bound to a member M of the struct a table describes: get writes the member as JSON, put
// converts the checked JSON value to the member's type (an int member from the number it holds).
template <auto M> constexpr Field<ClassOf<M>> bound(Field<ClassOf<M>> f) {
    using C = ClassOf<M>;
    using V = typename MemberOf<M>::Value;
    f.get = [](const C& t) { return Json(t.*M); };
    f.put = [](C& t, const Json& v) {
        if constexpr (std::is_same_v<V, int>)
            t.*M = static_cast<int>(v.get<double>());
        else
            t.*M = v.get<V>();
    };
    return f;
}
template <auto M>
constexpr Field<ClassOf<M>> number(const char* key, Range r, Presence p, const char* help) {
    return bound<M>({.key = key, .kind = Kind::Number, .help = help, .range = r, .presence = p});
}
template <auto M>
constexpr Field<ClassOf<M>> integer(const char* key, Range r, Presence p, const char* help) {
    return bound<M>({.key = key, .kind = Kind::Integer, .help = help, .range = r, .presence = p});
}
template <auto M>
constexpr Field<ClassOf<M>> unsignedInteger(const char* key, std::uint64_t max, const char* help) {
    return bound<M>({.key = key, .kind = Kind::Unsigned, .help = help, .max = max});
}
template <auto M> constexpr Field<ClassOf<M>> boolean(const char* key, const char* help) {
    return bound<M>({.key = key, .kind = Kind::Boolean, .help = help});
}
template <auto M> constexpr Field<ClassOf<M>> text(const char* key, const char* help) {
    return bound<M>({.key = key, .kind = Kind::Text, .help = help});
}
// An enumerated member, by the names of EnumNames<its type>.
template <auto M>
constexpr Field<ClassOf<M>> choice(const char* key, Presence p, const char* help) {
    using C = ClassOf<M>;
    using E = typename MemberOf<M>::Value;
    return {.key = key,
            .kind = Kind::Choice,
            .help = help,
            .presence = p,
            .choices = &namesOf<E>,
            .get = [](const C& t) { return Json(nameOf(t.*M)); },
            .put = [](C& t, const Json& v) { t.*M = valueOf<E>(v.get<std::string>()); }};
}
template <auto M> constexpr Field<ClassOf<M>> material(const char* key, const char* help) {
    return bound<M>(
        {.key = key, .kind = Kind::Material, .help = help, .presence = Presence::Required});
}

// Everything that needs the origin (the file name) for its messages.
class Reader {
public:
    explicit Reader(std::string origin) : origin_(std::move(origin)) {}

    [[noreturn]] void fail(const std::string& path, const std::string& message) const;
    [[noreturn]] void missing(const std::string& path, const std::string& allowed) const;
    [[noreturn]] void wrongType(const std::string& path, const Json& v,
                                const std::string& expected) const;
    [[noreturn]] void notAllowed(const std::string& path, const Json& v,
                                 const std::string& allowed) const;

    // Unknown keys (comments aside) are errors that list `allowed`.
    void checkKeys(const Json& obj, const std::string& path,
                   const std::vector<std::string>& allowed) const;
    static const Json* field(const Json& obj, const std::string& key);

    // `note` follows the range in the message (when the range depends on another field); `hint`
    // is appended to the "required field is missing" explanation.
    double numberValue(const Json& v, const std::string& path, std::string_view name,
                       const Range& r, const std::string& note = "") const;
    double number(const Json& obj, const std::string& path, const std::string& key, const Range& r,
                  std::optional<double> fallback, const std::string& hint = "",
                  const std::string& note = "") const;
    int integer(const Json& obj, const std::string& path, const std::string& key, const Range& r,
                std::optional<int> fallback) const;
    std::uint64_t unsignedInteger(const Json& obj, const std::string& path, const std::string& key,
                                  std::uint64_t max, std::uint64_t fallback) const;
    bool boolean(const Json& obj, const std::string& path, const std::string& key,
                 bool fallback) const;
    std::string stringField(const Json& obj, const std::string& path, const std::string& key,
                            const std::string& fallback) const;
    std::string choice(const Json& obj, const std::string& path, const std::string& key,
                       const std::vector<std::string>& allowed,
                       const std::optional<std::string>& fallback) const;
    // An object field: nullptr when absent and optional (`requiredWhat` empty).
    const Json* object(const Json& obj, const std::string& path, const std::string& key,
                       const std::string& requiredWhat = "") const;
    // A body's "material": a key of "materials", or a preset, which is then added to the
    // resolved materials as if the scene had "<preset>": {} (Materials.cpp).
    std::string bodyMaterial(const Json& obj, const std::string& path, SceneDesc& s) const;

    // The keys of a table, in its order.
    template <class T> static std::vector<std::string> keysOf(Table<T> table) {
        std::vector<std::string> keys;
        for (const auto& f : table) keys.emplace_back(f.key);
        return keys;
    }

    // Reads the rows of `table` from `obj` into `out`, in table order (the keys are not checked:
    // readObject does both). `presetHint`: the material rows marked Presence::Preset are required
    // when it is set, and it is appended to their "missing" message.
    template <class T>
    void readFields(const Json& obj, const std::string& path, Table<T> table, T& out,
                    SceneDesc& scene, const std::optional<std::string>& presetHint = {}) const {
        for (const Field<T>& f : table) readField(obj, path, f, out, scene, presetHint);
    }
    template <class T>
    void readObject(const Json& obj, const std::string& path, Table<T> table, T& out,
                    SceneDesc& scene) const {
        checkKeys(obj, path, keysOf(table));
        readFields(obj, path, table, out, scene);
    }

private:
    std::string origin_;

    template <class T>
    void readField(const Json& obj, const std::string& path, const Field<T>& f, T& out,
                   SceneDesc& scene, const std::optional<std::string>& presetHint) const {
        const bool required = f.presence == Presence::Required ||
                              (f.presence == Presence::Preset && presetHint.has_value());
        const std::string hint = f.presence == Presence::Preset && presetHint ? *presetHint : "";
        const Json now = f.get ? f.get(out) : Json();
        switch (f.kind) {
        case Kind::Number:
            return f.put(out,
                         number(obj, path, f.key, f.range,
                                required ? std::nullopt : std::optional<double>(now.get<double>()),
                                hint));
        case Kind::Integer:
            return f.put(out,
                         integer(obj, path, f.key, f.range,
                                 required ? std::nullopt : std::optional<int>(now.get<int>())));
        case Kind::Unsigned:
            return f.put(out, unsignedInteger(obj, path, f.key, f.max, now.get<std::uint64_t>()));
        case Kind::Boolean:
            return f.put(out, boolean(obj, path, f.key, now.get<bool>()));
        case Kind::Text:
            return f.put(out, stringField(obj, path, f.key, now.get<std::string>()));
        case Kind::Choice:
            return f.put(out,
                         choice(obj, path, f.key, f.choices(),
                                required ? std::nullopt
                                         : std::optional<std::string>(now.get<std::string>())));
        case Kind::Material:
            return f.put(out, bodyMaterial(obj, path, scene));
        case Kind::Object:
            if (const Json* v = object(obj, path, f.key, f.requiredWhat))
                f.read(*this, v, join(path, f.key), out, scene);
            return;
        case Kind::Custom:
            return f.read(*this, field(obj, f.key), join(path, f.key), out, scene);
        }
    }
};

// Writes the rows of `table` of `t` into the object `j`, in table order.
template <class T> void writeFields(Table<T> table, const T& t, Json& j) {
    for (const Field<T>& f : table) j[f.key] = f.get(t);
}
// Appends the rows of `table` as the fields of the object at `path`.
template <class T>
void describe(Table<T> table, const std::string& path, std::vector<SchemaField>& out) {
    for (const Field<T>& f : table)
        out.push_back({join(path, f.key), f.range.unit, f.help, f.presence == Presence::Required,
                       f.choices ? f.choices() : std::vector<std::string>{}});
}

template <class T> Json writeObject(Table<T> table, const T& t) {
    Json j = Json::object();
    writeFields(table, t, j);
    return j;
}

// A row for the nested object member M, described by its own table (`requiredWhat`: the
// explanation when it is missing, "" when it is optional).
template <auto M, const auto& Fields>
constexpr Field<ClassOf<M>> object(const char* key, const char* help,
                                   const char* requiredWhat = "") {
    using C = ClassOf<M>;
    using V = typename MemberOf<M>::Value;
    return {.key = key,
            .kind = Kind::Object,
            .help = help,
            .get = [](const C& c) { return writeObject<V>(Fields, c.*M); },
            .read = [](const Reader& r, const Json* v, const std::string& path, C& c,
                       SceneDesc& s) { r.readObject<V>(*v, path, Fields, c.*M, s); },
            .requiredWhat = requiredWhat};
}

// The cross-field check of 2D bodies, once every field is known: a body must be at least 2
// automata of solver.automaton_size across in each direction, or the lattice fill gives it no
// interior pair to load (and a body thinner than one automaton would silently vanish).
void atLeastTwoAutomata(const Reader& r, const SceneDesc& s, const std::string& path, double size);

// Materials (Materials.cpp): the "materials" object of a scene, and one material written back.
void readMaterials(const Reader& r, const Json& doc, SceneDesc& s);
Json writeMaterial(const MaterialDesc& m);
// The table of a material's numeric fields (also read from resources/materials.json).
Table<MaterialDesc> materialFields();

// The solver and output objects (Solver.cpp).
Table<SolverDesc> solverFields();
Table<OutputDesc> outputFields();
// The unknown-key list of "solver" (its order differs from the table's: exact_reference last).
std::vector<std::string> solverKeyOrder();
// The fields of the solver, its viscosity and the output.
void describeCommon(std::vector<SchemaField>& out);

} // namespace mca::schema

// StateArchive: the full-precision state of a run as named, typed arrays (a checkpoint's content),
// and the one visitor that saves a state into it or loads a state from it.
//
// What a checkpoint holds is listed in one place per owner: Simulation::visitState (the solver's
// state: automata, pairs, the step's own lists, the ledger), SceneRecorder::visitState (what a
// scene's measures keep between steps) and the run loop's counters (Run.cpp). Each lists its
// fields as ar("name", field); the same list saves and loads, so a field cannot be saved and then
// forgotten on load. The image is written to HDF5 by the results library (results/), one dataset
// per entry; the core knows nothing of the file format.
//
// Load checks each entry's presence, type and (for scalars) count, and throws StateArchiveError
// naming the entry: a checkpoint written before a field existed is refused, not half-loaded.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace mca {

enum class StateType : std::uint8_t { F64, I64, U64, I32, U16, U8 };

struct StateImage {
    struct Entry {
        std::string name; // a path, e.g. "automata/x"
        StateType type = StateType::F64;
        bool scalar = false;
        std::size_t count = 0;
        std::vector<unsigned char> bytes;
    };
    std::vector<Entry> entries;

    const Entry* find(const std::string& name) const {
        for (const Entry& e : entries)
            if (e.name == name) return &e;
        return nullptr;
    }
    std::size_t bytes() const {
        std::size_t b = 0;
        for (const Entry& e : entries) b += e.bytes.size();
        return b;
    }
    // The value of a scalar entry (saved with the same T), or `otherwise` when there is none.
    template <class T> T scalarOr(const std::string& name, T otherwise) const {
        const Entry* e = find(name);
        if (!e || !e->scalar || e->bytes.size() != sizeof(T)) return otherwise;
        T v;
        std::memcpy(&v, e->bytes.data(), sizeof v);
        return v;
    }
};

class StateArchiveError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

std::size_t stateTypeSize(StateType t);
const char* toString(StateType t);

class StateArchive {
public:
    enum class Mode { Save, Load };
    StateArchive(Mode mode, StateImage& image) : mode_(mode), image_(image) {}
    bool saving() const { return mode_ == Mode::Save; }

    // Entries are named prefix + name; a Scope adds "group/" to the prefix while it lives.
    class Scope {
    public:
        Scope(StateArchive& ar, const std::string& group) : ar_(ar), saved_(ar.prefix_) {
            ar.prefix_ += group + "/";
        }
        ~Scope() { ar_.prefix_ = saved_; }
        Scope(const Scope&) = delete;
        Scope& operator=(const Scope&) = delete;

    private:
        StateArchive& ar_;
        std::string saved_;
    };

    template <class T> void operator()(const std::string& name, std::vector<T>& v) {
        using R = Repr<T>;
        if (saving()) {
            StateImage::Entry& e = add(name, R::type, false, v.size());
            if (!v.empty()) std::memcpy(e.bytes.data(), v.data(), e.bytes.size());
        } else {
            const StateImage::Entry& e = get(name, R::type, false);
            v.resize(e.count);
            if (!v.empty()) std::memcpy(v.data(), e.bytes.data(), e.bytes.size());
        }
    }
    template <class T> void operator()(const std::string& name, T& x) {
        using R = Repr<T>;
        if (saving()) {
            StateImage::Entry& e = add(name, R::type, true, 1);
            const typename R::Stored s = static_cast<typename R::Stored>(x);
            std::memcpy(e.bytes.data(), &s, sizeof s);
        } else {
            const StateImage::Entry& e = get(name, R::type, true);
            typename R::Stored s;
            std::memcpy(&s, e.bytes.data(), sizeof s);
            x = static_cast<T>(s);
        }
    }
    void operator()(const std::string& name, std::string& s);

private:
    // How a C++ type is stored: vectors of T are stored as T's bytes, so T must have the size of
    // its stored type (enums by their underlying type, bool as one byte).
    template <class T, class = void> struct Repr;
    template <class T> struct Repr<T, std::enable_if_t<std::is_enum_v<T>>> {
        using Stored = std::underlying_type_t<T>;
        static constexpr StateType type = Repr<Stored>::type;
    };
    template <class T> struct Repr<T, std::enable_if_t<std::is_arithmetic_v<T>>> {
        using Stored = T;
        static constexpr StateType type = [] {
            if constexpr (std::is_floating_point_v<T>) {
                static_assert(sizeof(T) == 8, "only double is stored");
                return StateType::F64;
            } else if constexpr (sizeof(T) == 8) {
                return std::is_signed_v<T> ? StateType::I64 : StateType::U64;
            } else if constexpr (sizeof(T) == 4) {
                static_assert(std::is_signed_v<T>, "32-bit fields are stored signed");
                return StateType::I32;
            } else if constexpr (sizeof(T) == 2) {
                return StateType::U16;
            } else {
                return StateType::U8;
            }
        }();
    };

    StateImage::Entry& add(const std::string& name, StateType t, bool scalar, std::size_t count);
    const StateImage::Entry& get(const std::string& name, StateType t, bool scalar) const;

    Mode mode_;
    StateImage& image_;
    std::string prefix_;
};

} // namespace mca

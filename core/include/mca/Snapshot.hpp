// Snapshot: what a viewer sees of a run at one moment (docs/architecture.md "Publish" and
// "Present").
//
// A Snapshot is a plain, self-contained copy made by the solver thread: counters and status,
// the automata's positions and radii, the per-automaton scalar fields selected by a FieldMask, and
// the time-series rows sampled since the previous snapshot. Viewers (the GUI, the offscreen
// exporter, tests) read only snapshots, never the solver state, so a snapshot must not refer to the
// Simulation it came from.
//
// Fields are a closed list (Field) with name and unit metadata. A field a scene does not have yet
// (von Mises stress in the 1D chain, say) is still filled, with zeros, and flagged not available,
// so a viewer's structure does not depend on the scene type. Positions and fields are float: they
// are for display and export, not for restarting a run (a checkpoint is another thing).
//
// Time series are a table whose columns are fixed for a run (SeriesSampler::columns) and whose rows
// carry a run-wide row number. The triple buffer may drop a snapshot that the reader never took,
// so each snapshot repeats every row not yet known to be delivered; SeriesHistory::append drops
// the repeats by row number. Appending every snapshot taken therefore gives each row exactly once.
#pragma once

#include "mca/SceneKind.hpp"

#include <array>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mca {

class Simulation;
struct BodyEnergies;
struct EnergyBalance;
struct SceneDesc;

// Per-automaton scalar fields. Append new fields before Count; viewers iterate 0..Count.
enum class Field : std::uint8_t {
    Body,              // index of the body (chain, plate, rod, ...) the automaton belongs to
    Material,          // index of its material in the scene's material list
    VelocityMagnitude, // |V|, m/s
    VelocityX,         // V_x, m/s
    VelocityY,         // V_y, m/s
    Pressure,          // p = -mean stress, Pa, positive in compression
    VonMises,          // equivalent (von Mises) stress, Pa
    PlasticStrain,     // accumulated equivalent plastic strain, dimensionless
    Damage,            // damage, 0 (intact) .. 1 (fully unlinked)
    Count
};
inline constexpr std::size_t kFieldCount = static_cast<std::size_t>(Field::Count);

struct FieldInfo {
    const char* name;  // stable key for files and the command line: "pressure", "von_mises"
    const char* label; // for people: "Pressure"
    const char* unit;  // SI unit, "" when dimensionless or an index
    bool categorical;  // an index (body, material): coloured by a discrete palette
};
const FieldInfo& fieldInfo(Field f);
// The field with that name (as in FieldInfo::name), if any.
std::optional<Field> fieldFromName(std::string_view name);
// "body, material, velocity_magnitude, ..." for messages listing the allowed names.
std::string fieldNameList();

// A set of fields, one bit per Field, and one more bit for the broken pairs (Snapshot::cracks),
// which is not a per-automaton field and not in all(): a viewer asks for it with withCracks().
class FieldMask {
public:
    constexpr FieldMask() = default;
    static constexpr FieldMask all() { return FieldMask((1u << kFieldCount) - 1u); }
    static constexpr FieldMask none() { return FieldMask(0u); }
    static constexpr FieldMask only(Field f) { return FieldMask(bit(f)); }
    constexpr bool has(Field f) const { return (bits_ & bit(f)) != 0; }
    constexpr FieldMask with(Field f) const { return FieldMask(bits_ | bit(f)); }
    constexpr FieldMask without(Field f) const { return FieldMask(bits_ & ~bit(f)); }
    constexpr bool hasCracks() const { return (bits_ & kCracksBit) != 0; }
    constexpr FieldMask withCracks(bool on = true) const {
        return FieldMask(on ? bits_ | kCracksBit : bits_ & ~kCracksBit);
    }
    constexpr std::uint32_t bits() const { return bits_; }
    constexpr bool operator==(const FieldMask&) const = default;

private:
    static constexpr std::uint32_t kCracksBit = 1u << 31;
    constexpr explicit FieldMask(std::uint32_t bits) : bits_(bits) {}
    static constexpr std::uint32_t bit(Field f) { return 1u << static_cast<unsigned>(f); }
    std::uint32_t bits_ = (1u << kFieldCount) - 1u; // default: every field
};

enum class RunState : std::uint8_t {
    Starting, // the scene is being built; nothing to show yet
    Running,
    Paused,
    Finished, // reached the scene's end time
    Stopped,  // stopped on request before the end time
    Unstable, // numerical trouble ended the run; message says where, when and what
    Failed    // the scene could not be built or run; message says why
};
const char* toString(RunState s);
// True for the states after which the solver thread does no more work.
inline bool isFinal(RunState s) {
    return s == RunState::Finished || s == RunState::Stopped || s == RunState::Unstable ||
           s == RunState::Failed;
}

// Time-series rows sampled since some earlier snapshot. Row r of this block has the run-wide
// row number firstRow + r; values are row-major, columns.size() per row.
struct SeriesBlock {
    std::vector<std::string> columns; // fixed for a run; "time_s" first, SI units in the names
    std::int64_t firstRow = 0;
    std::vector<double> values;

    std::size_t rowCount() const { return columns.empty() ? 0 : values.size() / columns.size(); }
    double at(std::size_t row, std::size_t column) const {
        return values[row * columns.size() + column];
    }
};

struct Snapshot {
    // Counters.
    std::int64_t serial = 0; // 1, 2, 3, ... in publication order within a run
    double time = 0.0;       // simulated time, s
    std::int64_t step = 0;
    double dt = 0.0;                      // current time step, s
    double endTime = 0.0;                 // scene's end time, s
    double wallSeconds = 0.0;             // solver wall time so far, pauses excluded, s
    double automatonStepsPerSecond = 0.0; // over the run so far, pauses excluded
    RunState state = RunState::Starting;
    std::string message; // why it is Unstable or Failed; a warning otherwise ("" if none)

    // Automata, index k = automaton k of the Simulation.
    std::vector<float> x, y;   // centre, m
    std::vector<float> radius; // display radius, m
    // fields[f] has one value per automaton when f was in the mask, else it is empty.
    std::array<std::vector<float>, kFieldCount> fields;
    std::array<bool, kFieldCount> available{}; // the scene really has this field (else zeros)
    // Names of the indices of the Body and Material fields ("plate 1", "steel-4340").
    std::vector<std::string> bodyNames, materialNames;
    // Broken lattice pairs (state Unlinked), when the mask asked for them (FieldMask::hasCracks;
    // else empty): per pair one segment x0, y0, x1, y1 (m), the crack face between its two
    // automata: centred on the pair's midpoint, perpendicular to the line of centres, as long as
    // the pair's contact face (2D: its area per metre of thickness).
    std::vector<float> cracks;

    SeriesBlock series;
    // The final snapshot of a run that finished or was stopped or became unstable (with a whole
    // state): the results of its summary.json (summarizeResults, Run.hpp) as JSON text; else "".
    std::string summary;

    std::size_t automata() const { return x.size(); }
    bool hasField(Field f) const { return fields[static_cast<std::size_t>(f)].size() == x.size(); }
    const std::vector<float>& field(Field f) const { return fields[static_cast<std::size_t>(f)]; }
    bool isAvailable(Field f) const { return available[static_cast<std::size_t>(f)]; }
    std::size_t crackCount() const { return cracks.size() / 4; }
};

// Copies the Simulation's counters, positions and the masked fields into `out`, reusing its
// storage (no allocation once the sizes are stable). Leaves out.series, the status and the wall
// clock figures alone: the runner owns those.
void fillSnapshot(const Simulation& sim, Snapshot& out, FieldMask mask);

// The time series of a run: which columns a scene has, and one row of them from the state now.
// The batch run's history.csv (Run.cpp) is written from the same sampler, so an exported series
// and a batch history read the same: time_s, step, dt_s; then the scene's own, from its kind's
// recorder (SceneKind.hpp: the chain's and the specimen's driven-end stress and deformation; the
// rod's velocity, length, penetration depth and deflection from PenetrationProbe, broken and
// contact pairs, the rod's and the plates' energies); then the energy balance and the
// capped-branch count.
class SeriesSampler {
public:
    // `expectedSteps` sizes the scene's per-step records (the batch run; 0 when not known).
    SeriesSampler(const SceneDesc& scene, const Simulation& sim, std::int64_t expectedSteps = 0);
    ~SeriesSampler();
    SeriesSampler(const SeriesSampler&) = delete;
    SeriesSampler& operator=(const SeriesSampler&) = delete;

    const std::vector<std::string>& columns() const { return columns_; }
    // Appends one row (columns().size() values) to `values`; `energy` and `bodies` are
    // sim.energy(&bodies), which the caller has already computed (it costs about as much as the
    // rest of the row). Not const: the rod's measures keep a running maximum and scratch space.
    void sample(const Simulation& sim, const EnergyBalance& energy, const BodyEnergies& bodies,
                std::vector<double>& values);
    // history.csv's header line and one row of it (`row`: columns().size() values), each value
    // in its column's format, without the newline.
    std::string header() const;
    void writeRow(std::FILE* f, const double* row) const;
    // The scene's recorder: what the batch run also watches every step and summarises.
    SceneRecorder& recorder() { return *recorder_; }

private:
    std::unique_ptr<SceneRecorder> recorder_;
    std::vector<SeriesColumn> specs_;
    std::vector<std::string> columns_;
};

// Every row of a run's series, built by appending the blocks of the snapshots as they are taken.
struct SeriesHistory {
    std::vector<std::string> columns;
    std::vector<double> values; // row-major
    std::int64_t nextRow = 0;   // run-wide number of the next row expected

    void clear() { *this = SeriesHistory{}; }
    // Adds the rows of `block` not yet held (by row number). Returns how many were added.
    std::size_t append(const SeriesBlock& block);
    std::size_t rowCount() const { return columns.empty() ? 0 : values.size() / columns.size(); }
    double at(std::size_t row, std::size_t column) const {
        return values[row * columns.size() + column];
    }
    // Index of a column by name, or -1.
    int column(std::string_view name) const;
};

} // namespace mca

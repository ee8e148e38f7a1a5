// Snapshot: field metadata, the copy of a Simulation into a Snapshot, and the run's time series.
//
// Where each field comes from:
//   Body, Material     Automata::body, Automata::material (indices; names in the snapshot);
//   Velocity*          Automata::vx, vy;
//   Pressure           2D: -Automata::sigmaM, the automaton's mean stress (viscosity included);
//                      the 1D chain: minus the mean of the central stress sigma of the pairs the
//                      automaton is in (the cells on either side of it);
//   VonMises           2D: as the linked pairs transmit it (Simulation::vonMisesFromPairs);
//   PlasticStrain      2D with the plasticity stage;
//   Damage             2D: unlinked / initially linked pairs of the automaton.
//   cracks (not a Field; FieldMask::withCracks): the lattice pairs (the first
//                      pairs.size() - contactPairs() pairs) whose state is Unlinked.
// What a scene does not have is zeros, flagged not available. A new per-automaton array in the
// solver state plugs in here, in fillField, and nowhere else.
#include "mca/Snapshot.hpp"

#include "mca/Measures.hpp"
#include "mca/SceneDesc.hpp"
#include "mca/Simulation.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>

namespace mca {

namespace {

constexpr std::array<FieldInfo, kFieldCount> kFieldInfo{{
    {"body", "Body", "", true},
    {"material", "Material", "", true},
    {"velocity_magnitude", "Velocity magnitude", "m/s", false},
    {"velocity_x", "Velocity x", "m/s", false},
    {"velocity_y", "Velocity y", "m/s", false},
    {"pressure", "Pressure", "Pa", false},
    {"von_mises", "von Mises stress", "Pa", false},
    {"plastic_strain", "Plastic strain", "", false},
    {"damage", "Damage", "", false},
}};

template <typename Src> void copyAsFloat(const std::vector<Src>& src, std::vector<float>& dst) {
    dst.resize(src.size());
    std::transform(src.begin(), src.end(), dst.begin(),
                   [](Src v) { return static_cast<float>(v); });
}

// The pairs' pressure (Measures.hpp), as floats.
void pairPressureAsFloat(const Simulation& sim, std::vector<float>& out) {
    thread_local std::vector<double> p; // no allocation once the size is stable
    pairPressure(sim, p);
    copyAsFloat(p, out);
}

// Fills one field; returns whether the scene really has it (else the values are zeros).
bool fillField(const Simulation& sim, Field f, std::vector<float>& out) {
    const Automata& a = sim.automata;
    const std::size_t n = a.size();
    const bool twoD = !sim.config.oneDimensional;
    switch (f) {
    case Field::Body:
        copyAsFloat(a.body, out);
        return true;
    case Field::Material:
        copyAsFloat(a.material, out);
        return true;
    case Field::VelocityMagnitude:
        out.resize(n);
        for (std::size_t k = 0; k < n; ++k)
            out[k] = static_cast<float>(std::hypot(a.vx[k], a.vy[k]));
        return true;
    case Field::VelocityX:
        copyAsFloat(a.vx, out);
        return true;
    case Field::VelocityY:
        copyAsFloat(a.vy, out);
        return true;
    case Field::Pressure:
        if (twoD) { // the automaton's own mean stress (docs/formulation.md 2.3), viscosity included
            out.resize(n);
            for (std::size_t k = 0; k < n; ++k) out[k] = static_cast<float>(-a.sigmaM[k]);
            return true;
        }
        pairPressureAsFloat(sim, out);
        return sim.pairs.size() > 0;
    case Field::VonMises: { // as the pairs transmit it, as automata.csv and the frames have it
        if (!twoD) break;
        std::vector<double> vonMises;
        sim.vonMisesFromPairs(vonMises);
        copyAsFloat(vonMises, out);
        return true;
    }
    case Field::PlasticStrain:
        if (!twoD || !sim.config.plasticity) break;
        copyAsFloat(a.epsP, out);
        return true;
    case Field::Damage:
        // The fraction of the automaton's initially linked pairs that have been unlinked.
        if (!twoD) break;
        out.resize(n);
        for (std::size_t k = 0; k < n; ++k) out[k] = static_cast<float>(automatonDamage(a, k));
        return true;
    case Field::Count:
        break;
    }
    out.assign(n, 0.0f);
    return false;
}

// One segment per broken lattice pair: the crack face at the pair's midpoint, perpendicular to the
// line of centres, of the pair's contact-face length (area per metre in 2D; d when it has none).
void fillCracks(const Simulation& sim, std::vector<float>& out) {
    out.clear(); // keeps the capacity: no allocation once the count is stable
    const Pairs& p = sim.pairs;
    const Automata& a = sim.automata;
    const std::size_t lattice = p.size() - std::min(p.size(), sim.contactPairs());
    const double d = sim.config.referenceSize;
    for (std::size_t k = 0; k < lattice; ++k) {
        if (p.state[k] != PairState::Unlinked) continue;
        const auto i = static_cast<std::size_t>(p.i[k]), j = static_cast<std::size_t>(p.j[k]);
        const double dx = a.x[j] - a.x[i], dy = a.y[j] - a.y[i];
        const double len = std::hypot(dx, dy);
        const double nx = len > 0.0 ? dx / len : 1.0, ny = len > 0.0 ? dy / len : 0.0;
        const double face = p.area[k] > 0.0 && p.area[k] < 2.0 * d ? p.area[k] : d;
        const double h = 0.5 * face;
        const double mx = 0.5 * (a.x[i] + a.x[j]), my = 0.5 * (a.y[i] + a.y[j]);
        out.insert(out.end(), {static_cast<float>(mx - h * ny), static_cast<float>(my + h * nx),
                               static_cast<float>(mx + h * ny), static_cast<float>(my - h * nx)});
    }
}

} // namespace

const FieldInfo& fieldInfo(Field f) {
    return kFieldInfo[std::min(static_cast<std::size_t>(f), kFieldCount - 1)];
}

std::optional<Field> fieldFromName(std::string_view name) {
    for (std::size_t k = 0; k < kFieldCount; ++k)
        if (name == kFieldInfo[k].name) return static_cast<Field>(k);
    return std::nullopt;
}

std::string fieldNameList() {
    std::string s;
    for (const FieldInfo& info : kFieldInfo) s += (s.empty() ? "" : ", ") + std::string(info.name);
    return s;
}

const char* toString(RunState s) {
    switch (s) {
    case RunState::Starting:
        return "starting";
    case RunState::Running:
        return "running";
    case RunState::Paused:
        return "paused";
    case RunState::Finished:
        return "finished";
    case RunState::Stopped:
        return "stopped";
    case RunState::Unstable:
        return "unstable";
    case RunState::Failed:
        return "failed";
    }
    return "unknown";
}

void fillSnapshot(const Simulation& sim, Snapshot& out, FieldMask mask) {
    out.time = sim.time();
    out.step = sim.steps();
    out.dt = sim.dt();
    const Automata& a = sim.automata;
    copyAsFloat(a.x, out.x);
    copyAsFloat(a.y, out.y);
    // Every automaton has the scene's size d today; a per-automaton size would be read here.
    out.radius.assign(a.size(), static_cast<float>(0.5 * sim.config.referenceSize));
    if (out.bodyNames != sim.bodyNames) out.bodyNames = sim.bodyNames;
    if (out.materialNames.size() != sim.materials.size()) {
        out.materialNames.clear();
        for (const MaterialModel& m : sim.materials) out.materialNames.push_back(m.name);
    }
    for (std::size_t k = 0; k < kFieldCount; ++k) {
        const auto f = static_cast<Field>(k);
        if (mask.has(f)) {
            out.available[k] = fillField(sim, f, out.fields[k]);
        } else {
            out.fields[k].clear(); // keeps the capacity for when the field is selected again
            out.available[k] = false;
        }
    }
    if (mask.hasCracks())
        fillCracks(sim, out.cracks);
    else
        out.cracks.clear();
}

// ---------------------------------------------------------------------------------------------

SeriesSampler::SeriesSampler(const SceneDesc& scene, const Simulation& sim,
                             std::int64_t expectedSteps)
    : recorder_(sceneKind(scene.type).makeRecorder(scene, sim, expectedSteps)) {
    using F = SeriesColumn::Format;
    specs_ = {{"time_s"}, {"step", F::Count}, {"dt_s"}};
    const auto own = recorder_->columns();
    specs_.insert(specs_.end(), own.begin(), own.end());
    specs_.insert(specs_.end(), {{"kinetic_energy_J"},
                                 {"elastic_energy_J"},
                                 {"dissipated_energy_J"},
                                 {"boundary_work_J"},
                                 {"energy_balance_error", F::Ratio},
                                 {"capped_automata", F::Count}});
    for (const SeriesColumn& c : specs_) columns_.emplace_back(c.name);
}

SeriesSampler::~SeriesSampler() = default;

void SeriesSampler::sample(const Simulation& sim, const EnergyBalance& e,
                           const BodyEnergies& bodies, std::vector<double>& values) {
    values.push_back(sim.time());
    values.push_back(static_cast<double>(sim.steps()));
    values.push_back(sim.dt());
    recorder_->sample(sim, bodies, values);
    values.insert(values.end(), {e.kinetic, e.elastic + e.sidePath, e.dissipated(), e.boundaryWork,
                                 e.relativeError(), static_cast<double>(sim.cappedAutomata())});
}

std::string SeriesSampler::header() const {
    std::string s;
    for (const std::string& c : columns_) s += (s.empty() ? "" : ",") + c;
    return s;
}

void SeriesSampler::writeRow(std::FILE* f, const double* row) const {
    for (std::size_t k = 0; k < specs_.size(); ++k) {
        if (k > 0) std::fputc(',', f);
        switch (specs_[k].format) {
        case SeriesColumn::Format::Real:
            std::fprintf(f, "%.9g", row[k]);
            break;
        case SeriesColumn::Format::Ratio:
            std::fprintf(f, "%.6g", row[k]);
            break;
        case SeriesColumn::Format::Count:
            std::fprintf(f, "%lld", static_cast<long long>(row[k]));
            break;
        }
    }
}

// ---------------------------------------------------------------------------------------------

std::size_t SeriesHistory::append(const SeriesBlock& block) {
    if (block.columns.empty()) return 0;
    if (columns.empty()) columns = block.columns;
    const std::size_t rows = block.rowCount();
    const std::int64_t end = block.firstRow + static_cast<std::int64_t>(rows);
    // A gap (block.firstRow > nextRow) cannot happen with the runner's protocol; if it did, the
    // rows are kept anyway rather than lost, and the row numbering resumes from the block.
    const std::int64_t from = std::max(nextRow, block.firstRow);
    if (from >= end) return 0;
    const std::size_t skip = static_cast<std::size_t>(from - block.firstRow);
    const std::size_t width = columns.size();
    values.insert(values.end(), block.values.begin() + static_cast<std::ptrdiff_t>(skip * width),
                  block.values.end());
    nextRow = end;
    return rows - skip;
}

int SeriesHistory::column(std::string_view name) const {
    for (std::size_t k = 0; k < columns.size(); ++k)
        if (columns[k] == name) return static_cast<int>(k);
    return -1;
}

} // namespace mca

// SceneKind: everything a scene type is, in one place per type (core/src/scenes/<Kind>.cpp), behind
// one registry that the reader and writer of scene files, the builder, the batch run (Run.cpp),
// the GUI's time series (SeriesSampler) and the GUI's scene preview use.
//
// A kind owns: its section of the scene file (schema table, reading with its cross-field checks,
// writing back), its builder (a Simulation through the public API of Simulation.hpp), its recorder
// (the history columns, what it watches every step, its summary fields, the chain's velocity
// profiles) and its cost estimate. Adding a scene type is its file in core/src/scenes/, one line
// in the registry (SceneKinds.cpp), its value in SceneType and its section struct in SceneDesc, one
// shipped scene in resources/scenes/ and one section of docs/scene-format.md.
#pragma once

#include "mca/SceneDesc.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mca {

struct BodyEnergies;
class Simulation;
class StateArchive;
namespace schema {
class Reader;
}

// One column of a run's time series: history.csv and the GUI's series (SeriesSampler) have the
// same columns, written with this format in history.csv.
struct SeriesColumn {
    enum class Format {
        Real,  // %.9g
        Ratio, // %.6g (a relative error)
        Count  // an integer
    };
    const char* name; // SI units in the name: "rod_velocity_m_s"
    Format format = Format::Real;
};

// What a run of one scene records and reports. One instance per run, made by the kind.
class SceneRecorder {
public:
    virtual ~SceneRecorder() = default;
    // The scene's own columns (between time_s, step, dt_s and the energy columns).
    virtual std::vector<SeriesColumn> columns() const = 0;
    // Appends one value per column of columns(), from the state now (`bodies`: its energies per
    // body, sim.energy(&bodies)). Not const: a probe may keep running maxima (the penetration's
    // deflection) sampled at every row.
    virtual void sample(const Simulation& sim, const BodyEnergies& bodies,
                        std::vector<double>& row) = 0;
    // After every step of a batch run (the chain's arrival times, the specimen's peak stress).
    virtual void everyStep(const Simulation&) {}
    // Why the run may end before solver.end_time (its outcome is decided: "perforated",
    // "stopped"); empty while it is not. Settled in everyStep, so the batch run and the window end
    // on the same step.
    virtual std::string decided() const { return {}; }
    // The scene's own fields of summary.json.
    virtual void summarize(nlohmann::json&, const Simulation&) {}
    // profiles.csv (the chain): nullptr when the scene writes none.
    virtual const char* profileHeader() const { return nullptr; }
    virtual void writeProfile(std::FILE*, const Simulation&) {}
    // What the recorder keeps between steps (running maxima, per-step records), saved into or
    // loaded from a checkpoint (StateArchive.hpp); scratch and what the scene gives are not.
    virtual void visitState(StateArchive&) {}
};

// About what a scene builds, before it is built (the GUI's preview).
struct SceneCost {
    double automata = 0.0;
    double pairs = 0.0;
};

// One field of a scene file as the schema tables describe it (docs/scene-format.md has a row for
// each key; the GUI's forms take their help texts from here).
struct SchemaField {
    std::string path; // dotted; "*" stands for a material's name or a list item's index
    const char* unit; // of its range ("" when dimensionless or not a number)
    const char* help;
    bool required;
    std::vector<std::string> choices; // the allowed names of a choice, else empty
};

struct SceneKind {
    SceneType type;
    const char* name; // its "type" in the scene file and the name of its section
    bool twoD;        // a 2D lattice scene (automata.csv is written for it)

    // Reads and checks the kind's section (an object) into scene (core-internal: SceneIO.cpp).
    void (*read)(const schema::Reader&, const nlohmann::ordered_json& section, SceneDesc& scene);
    // The cross-field checks that need the whole scene (after the solver section is read).
    void (*check)(const schema::Reader&, const SceneDesc& scene);
    // The kind's section, every field written (sceneToJson).
    nlohmann::ordered_json (*write)(const SceneDesc& scene);
    // Lays out automata, pairs, materials and stages (the solver config is set by the caller).
    void (*build)(const SceneDesc& scene, Simulation& sim);
    // The run's recorder. `expectedSteps` sizes the per-step records (0 when not known).
    std::unique_ptr<SceneRecorder> (*makeRecorder)(const SceneDesc& scene, const Simulation& sim,
                                                   std::int64_t expectedSteps);
    SceneCost (*estimate)(const SceneDesc& scene);
    // Appends the fields of its section, nested objects and list items included.
    void (*describe)(std::vector<SchemaField>& out);
};

// Every kind, in the order of SceneType.
std::span<const SceneKind* const> sceneKinds();
const SceneKind& sceneKind(SceneType type);
// The kind with that file name ("chain"), or nullptr.
const SceneKind* findSceneKind(std::string_view name);

// Every field of a scene of this type that a schema table describes: the materials' numeric
// fields, the type's section, the solver and the output.
std::vector<SchemaField> sceneSchema(SceneType type);
// The field at `path` ("penetration.plates.1.width", "materials.steel.b"), or nothing when no
// table describes it.
std::optional<SchemaField> findSceneField(SceneType type, std::string_view path);

} // namespace mca

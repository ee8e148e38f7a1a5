// Study: many runs of one base scene (docs/studies.md). A study file names the base scene, the
// fields that vary (a grid of lists over dotted scene paths, the `mca run --set` paths), the
// strength-scatter seeds run as replicas of every point, or a search (the ballistic limit). This
// file reads and checks the study file, expands it into runs (each with its own directory and the
// overrides of its scene) and collects what the runs wrote (summary.json) into study.csv and the
// summary table. Running the runs is Runner.hpp's; nothing here needs Qt, VTK or MPI.
//
// Every run's scene is parsed with its overrides before anything runs, so a misspelt path, an empty
// list or a value out of a field's range is a StudyError naming the key, the value and what the
// scene allows (exit code 2).
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mca::study {

// Invalid study file or options: exit code 2, nothing run.
class StudyError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct Varied {
    std::string path;                   // dotted scene path, e.g. penetration.plates.0.thickness
    std::vector<nlohmann::json> values; // in the order of the file
};

// "search": { "kind": "ballistic_limit", ... }: bisection on `field` between low (stopped) and
// high (perforated) until the bracket is narrower than tolerance, every velocity run with each
// seed.
struct Search {
    std::string field = "penetration.rod.velocity";
    double low = 0.0, high = 0.0; // m/s
    double tolerance = 25.0;      // m/s
    int replicas = 3;
};

struct StudySpec {
    std::string file;              // the study file as given
    std::string name;              // "name" or the file's stem
    std::string scenePath;         // the base scene, resolved against the study file's folder
    std::string sceneText;         // its text, read once (every run parses it with its overrides)
    std::vector<std::string> sets; // "path=value": the file's "set", then the command line's
    std::vector<Varied> vary;
    std::vector<std::uint64_t> seeds; // replicas; empty: the scene's own seed, no override
    std::optional<Search> search;
    std::vector<std::string> plots; // summary keys plotted against the first varied field
    nlohmann::json document;        // the study file as read
};

// Reads and checks the study file (not the runs' scenes: checkRuns). `cliSets` are the command
// line's --set KEY=VALUE, applied after the file's "set".
StudySpec loadStudy(const std::string& path, const std::vector<std::string>& cliSets = {});
StudySpec parseStudy(const std::string& text, const std::string& path,
                     const std::vector<std::string>& cliSets = {});

struct RunSpec {
    std::string dir; // below the study's output folder, e.g. "thickness=0.015-seed=1"
    std::vector<std::pair<std::string, nlohmann::json>> values; // varied path -> value
    std::optional<std::uint64_t> seed;
    std::vector<std::string> overrides; // sets, then values, then solver.seed
    std::string sceneJson;              // the resolved scene (sceneToJson), once checked
};

// The runs of a grid study: every combination of the varied values (the first field varying
// slowest), each with every seed.
std::vector<RunSpec> gridRuns(const StudySpec& spec);
// One run with these values and seed (a search's runs are made as the search goes).
RunSpec makeRun(const StudySpec& spec, std::vector<std::pair<std::string, nlohmann::json>> values,
                std::optional<std::uint64_t> seed);
// Parses every run's scene with its overrides and fills sceneJson. A problem is a StudyError that
// names the study file, the key ("set", "vary", the seed) and the scene's own message (the field's
// path, the value and what is allowed).
void checkRuns(const StudySpec& spec, std::vector<RunSpec>& runs);

// What one run left in its directory.
struct RunResult {
    enum class Status { Pending, Completed, Unstable, Failed };
    Status status = Status::Pending;
    std::string message;    // failed: why (the run's last error line); unstable: the summary's
    nlohmann::json summary; // summary.json (Completed, Unstable)
    bool kept = false;      // found complete, not run again
    double wallSeconds = 0.0;
};
const char* toString(RunResult::Status s);

// The run's result if its directory holds a complete summary.json; Pending otherwise.
RunResult readRun(const std::string& outDir, const RunSpec& run);

// Summary keys flattened ("energy.kinetic"), values as CSV text; bools as 1/0.
std::vector<std::pair<std::string, std::string>> flattenSummary(const nlohmann::json& summary);
// Keys of the run's cost, which differ between two runs of the same scene: wall_seconds,
// automaton_steps_per_second and stage_seconds.*.
bool isCostKey(const std::string& key);

// study.csv: one row per run (dir, the varied values, seed, status, message, every summary key).
void writeStudyCsv(const std::string& file, const StudySpec& spec, const std::vector<RunSpec>& runs,
                   const std::vector<RunResult>& results);

// Mean and standard error of every numeric summary key over the seeds of each point.
struct PointStats {
    std::vector<std::pair<std::string, nlohmann::json>> values;
    int runs = 0, completed = 0;
    std::vector<std::string> keys;
    std::vector<double> mean, se; // per key; se = sd / sqrt(n), 0 for one run
    std::vector<int> n;
    double meanOf(const std::string& key) const;
    double seOf(const std::string& key) const;
};
std::vector<PointStats> pointStats(const StudySpec& spec, const std::vector<RunSpec>& runs,
                                   const std::vector<RunResult>& results);
// study-summary.csv: a row per point, mean and se of every numeric key.
void writeSummaryCsv(const std::string& file, const StudySpec& spec,
                     const std::vector<PointStats>& points);

// Writes text under a ".partial" name and renames it: a file with its final name is whole.
void writeFileAtomically(const std::string& file, const std::string& text);

} // namespace mca::study

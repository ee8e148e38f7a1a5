// Run: runs a scene to its end time, records what the scene measures and writes the run's files.
//
// Used by the command-line solver and the benchmarks (and later by the GUI's runner thread).
// Files in the output directory (all optional: an empty outDir writes nothing):
//   scene.json    the resolved scene, written first;
//   history.csv   time series, one row per output step (header row, SI units in the names);
//   profiles.csv  the chain's velocity profile at output.profile_times;
//   summary.json  the run's key results and cost, written last.
// With RunOptions::output (the results library's writer: results.h5, checkpoints) the frames,
// broken pairs, history rows and checkpoints go there too; with RunOptions::resume the run
// continues from a checkpoint, bit for bit as if it had never stopped (history.csv and
// profiles.csv cut back to what the checkpoint had written, then continued).
// Each file is written under a ".partial" name and renamed when complete, so a file with its final
// name is whole. After an instability the files hold everything up to the stop and summary.json
// says "status": "unstable" with where, when and why; after a non-finite value (a half-updated
// state) the last history row is the last finite one and automata.csv is not written.
#pragma once

#include "mca/RunOutput.hpp"
#include "mca/SceneDesc.hpp"
#include "mca/StateArchive.hpp"

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace mca {

struct RunProgress {
    double time = 0.0, endTime = 0.0; // s
    std::int64_t steps = 0;
    double wallSeconds = 0.0;
    double automatonStepsPerSecond = 0.0;
};

struct RunOptions {
    std::string outDir;     // "" writes no files
    bool overwrite = false; // replace the results of an earlier run in outDir
    std::function<void(const RunProgress&)> onProgress; // about every 0.2 s of wall time
    std::function<void(const std::string&)> onWarning;  // e.g. the capped-branch warning
    RunOutput* output = nullptr;        // frames, broken pairs, checkpoints (results/); not owned
    const StateImage* resume = nullptr; // continue from this checkpoint (of this scene)
    // Asked after every step (a signal handler's flag): true stops the run there, with a
    // checkpoint of that step written and the files left as a killed run's (resumable, no
    // summary.json, history.csv still .partial); the report says Interrupted.
    std::function<bool()> stopRequested;
};

// The solver's version, as results files record it.
const char* solverVersion();

struct RunReport {
    enum class Status { Completed, Unstable, Interrupted } status = Status::Completed;
    std::string message;    // the instability's message when unstable
    nlohmann::json summary; // what summary.json holds (not written when interrupted)
    // 0 completed, 3 unstable; an interrupted run's code is its signal's (the CLI's: 130, 143).
    int exitCode() const {
        return status == Status::Completed ? 0 : status == Status::Unstable ? 3 : 1;
    }
};

// Thrown for problems with the output directory (exists with results, cannot be written) and for
// scenes that cannot run (too many steps); the CLI maps it to exit code 2.
class RunSetupError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Thrown when the run's files cannot be written once it has started (a full disk, a file-size
// limit, the output directory removed or made read-only): the message names the file and the
// system's reason; the files are left under their .partial names, nothing looks complete. The
// CLI maps it to exit code 1.
class RunIoError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Checks that outDir can receive this run's files (creating it), before anything is computed.
void prepareOutputDir(const std::string& outDir, bool overwrite);

RunReport runScene(const SceneDesc& scene, const RunOptions& options);

// The summary.json keys that depend on the machine and not on the physics: the cost of the run
// (wall_seconds, automaton_steps_per_second, stage_seconds and, flattened, stage_seconds.NAME) and
// the threads it ran on (threads, thread_wait). Two runs of one scene, on any thread count, agree
// in every other key; the tests and the study's resume compare those.
bool isMachineSummaryKey(std::string_view key);

class SceneRecorder;
class Simulation;
struct EnergyBalance;
// The results part of summary.json: the scene's own fields (its recorder's), capped_automata, the
// energy ledger and energy_balance_error. runScene writes them; the GUI's runner puts the same in
// its final snapshot (Snapshot::summary), so the window's results are the file's.
void summarizeResults(nlohmann::json& s, SceneRecorder& recorder, const Simulation& sim,
                      const EnergyBalance& energy);

} // namespace mca

// Runner: `mca study STUDY.json --out DIR`: checks the study, runs what is not yet done on an
// Executor, and writes into DIR
//   study.json          the study as run (the file, its resolved scene and the command line's sets)
//   <run>/              each run's directory (scene.json, summary.json, history.csv, results.h5,
//                       run.log: what `mca run` printed)
//   study.csv           a row per run, rewritten as each run ends
//   study-summary.csv   mean and standard error of every numeric summary key per point
//   plot-<key>.png      the plotted keys against the first varied field, error bars +- 1 se
//   ballistic-limit.json, ballistic-limit.png   (a ballistic-limit search)
// A rerun keeps every run whose directory holds a complete summary.json of the same scene.
#pragma once

#include "Executor.hpp"
#include "Study.hpp"

#include <functional>
#include <string>
#include <vector>

namespace mca::study {

struct StudyOptions {
    std::string studyFile, outDir;
    std::vector<std::string> sets; // --set KEY=VALUE, on the base scene
    int jobs = 0;                  // local runs at once (0: one per core)
    int threads = 1;               // solver threads of each run
    std::string mcaPath;           // the binary that runs (default: this one)
};

struct StudyProgress {
    std::size_t total = 0, done = 0, running = 0, failed = 0, kept = 0;
    double etaSeconds = -1; // < 0: not known yet
};

struct StudyCallbacks {
    std::function<void(const StudyProgress&)> onProgress;
    // A run ended (or was found complete): its index in `runs`, which may grow (a search).
    std::function<void(const std::vector<RunSpec>& runs, const std::vector<RunResult>& results,
                       std::size_t index)>
        onRun;
    std::function<void(const std::string&)> onMessage; // a line for the user
};

// Runs the study; returns the exit code (0 all completed, 3 some runs failed or became unstable).
// Throws StudyError for bad input (exit 2), before anything runs where it can be known before.
// `executor` null: localExecutor(jobs).
int runStudy(const StudyOptions& options, const StudyCallbacks& callbacks = {},
             Executor* executor = nullptr);

// The same with a study already read (and perhaps changed: `mca bench table1`); options.studyFile
// and options.sets are not used.
int runStudy(StudySpec spec, const StudyOptions& options, const StudyCallbacks& callbacks = {},
             Executor* executor = nullptr);

// The terminal's callbacks: a progress bar on a tty, a line per finished run otherwise.
StudyCallbacks terminalCallbacks();

} // namespace mca::study

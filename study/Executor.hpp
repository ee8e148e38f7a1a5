// Executor: where a study's runs run. Each run is a process of its own, `mca run SCENE --out DIR
// --threads T --overwrite --set ...` (the study's own binary), its output in DIR/run.log, so that a
// study runs exactly what `mca run` runs and a crashing run cannot take the study down. Locally
// (localExecutor) up to `jobs` of them at once; under MPI (mpiExecutor, Mpi.cpp) rank 0 hands runs
// out to every rank, itself included, each rank running one at a time.
//
// A run's process dies with the study (PR_SET_PDEATHSIG): a killed study loses at most the runs in
// flight, which left no summary.json and are run again when the study is rerun.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace mca::study {

struct Task {
    std::size_t id = 0;            // the study's index of the run
    std::vector<std::string> argv; // argv[0] is the mca binary
    std::string log;               // stdout and stderr go here
};

struct Finished {
    std::size_t id = 0;
    int exitCode = 0; // the run's exit status; 128 + signal when killed by one
    double wallSeconds = 0.0;
};

class Executor {
public:
    virtual ~Executor() = default;
    virtual std::size_t slots() const = 0; // runs at once
    virtual std::size_t busy() const = 0;
    virtual void start(const Task& task) = 0; // busy() < slots()
    // Runs that ended, waiting up to waitMs for the first one.
    virtual std::vector<Finished> poll(int waitMs) = 0;
    virtual std::string where() const = 0; // "4 local jobs", "MPI, 8 ranks"
};

std::unique_ptr<Executor> localExecutor(int jobs);

// Starts the task as a child process (its own process, dying with the caller); returns its pid.
int spawnTask(const Task& task);
// Exit code of a finished child, or -1 while it runs (block: wait for it).
int reapTask(int pid, bool block);

// The running binary (/proc/self/exe), for the runs' argv[0].
std::string selfExecutable();

} // namespace mca::study

// RunOutput: where a batch run (runScene) sends what it records beyond its CSV files: frames of
// the per-automaton fields, the lattice pairs that broke, the history rows and checkpoints. The
// results library (results/, HDF5) implements it on a writer thread; the core does not know the
// file format. Every call comes from the solver's thread, in the order of the run.
#pragma once

#include "mca/StateArchive.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace mca {

// One field of a frame: components values per automaton (1 or 2), float32 (docs/results.md says
// what that costs).
struct FrameField {
    std::string name; // "position", "velocity", "pressure", ...
    std::string unit; // SI
    int components = 1;
    std::vector<float> values; // automata x components, automaton-major
};

struct FrameData {
    std::int64_t step = 0;
    double time = 0.0;
    std::vector<FrameField> fields;
};

// What does not change during a run, written once.
struct RunStatic {
    std::string sceneJson; // the resolved scene, as scene.json
    std::string version;   // the solver's
    std::vector<std::int32_t> body, material;
    std::vector<double> radius; // m
    std::vector<std::string> bodyNames, materialNames;
    std::vector<std::int32_t> pairI, pairJ; // the lattice pairs as built
    std::vector<std::string> historyColumns;
    FrameData firstFrame; // the state at t = 0, which also fixes the frames' fields
};

class RunOutput {
public:
    virtual ~RunOutput() = default;
    // A fresh run, before its first step.
    virtual void begin(RunStatic data) = 0;
    // A resumed run: the files keep what the checkpoint counted (its "run/frames",
    // "run/history_rows" and "run/broken_events") and drop what was written after it.
    virtual void resume(const StateImage& checkpoint,
                        const std::vector<std::string>& historyColumns) = 0;
    virtual void frame(FrameData frame) = 0;
    // Lattice pairs (indices into RunStatic::pairI/pairJ) that became unlinked in this step.
    virtual void broken(const std::vector<std::int32_t>& pairs, std::int64_t step, double time) = 0;
    virtual void historyRow(const std::vector<double>& row) = 0;
    // A checkpoint of the state after `step` (written whole or not at all).
    virtual void checkpoint(StateImage image, std::int64_t step, double time) = 0;
    // The run is over: everything queued is written and the files closed. complete: the run
    // reached its end (or stopped as unstable with its state whole); finalStateHash: the bits of
    // its final state (Simulation::stateHash), recorded for comparisons (a resumed run's equals
    // the uninterrupted run's).
    virtual void finish(bool complete, std::uint64_t finalStateHash) = 0;
    // "" while every write succeeded; else what failed (the run then stops: RunSetupError).
    virtual std::string failure() const = 0;
};

} // namespace mca

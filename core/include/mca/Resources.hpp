// Resources: what a run will need of the machine, checked before the scene is built.
//
// The memory a scene needs is estimated from its kind's cost estimate (SceneKind::estimate: the
// automata and pairs it will build, before building them) times the bytes the solver keeps per
// automaton and per pair (the arrays of State.hpp, measured on a one-element state) and a factor
// for what a run holds beside them: the contacts appended to the pairs, the cell list, the
// checkpoint's copy of the state and the writer's queued frames (calibrated against the peak
// resident memory of `mca run --out`, docs/robustness.md). What the machine has is the smallest
// of MemAvailable (/proc/meminfo), the cgroup's memory.max less its memory.current, and the
// address-space limit (RLIMIT_AS); `mca run --max-memory` can lower it.
#pragma once

#include "mca/SceneDesc.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace mca {

struct MemoryEstimate {
    double automata = 0.0, pairs = 0.0; // what the scene's kind says it will build
    double bytes = 0.0;                 // peak resident memory of its run, about
};

// The scene's memory need (nothing is built).
MemoryEstimate estimateMemory(const SceneDesc& scene);

struct MemoryAvailable {
    double bytes = 0.0; // what a run may use; infinity when nothing says
    std::string source; // where that figure comes from ("MemAvailable in /proc/meminfo", ...)
};

// What this process may still allocate, from the sources above.
MemoryAvailable availableMemory();

// "4G", "512M", "1.5GiB", "300k", "1000000" (bytes; K/M/G/T in powers of 1024, an optional
// "B" or "iB"): the bytes, or nothing when the text is not a size.
std::optional<double> parseByteSize(const std::string& text);
// 1.5 GiB, 300 MiB, 12 KiB, 100 B.
std::string formatBytes(double bytes);

// The shipped resources (scenes/, bench/, materials.json): $MCA_RESOURCE_DIR when set; else
// PREFIX/share/mca-studio when the running executable is PREFIX/bin/NAME and that directory
// exists (an installed package); else the source tree's resources/ this was built from.
std::string resourceDir();

// Why the scene cannot run here: its estimate exceeds the memory available (or maxBytes when it is
// given, > 0). The message names the estimate (with the automata and pairs it counts) and the
// limit with its source. Nothing when it fits.
std::optional<std::string> memoryProblem(const SceneDesc& scene, double maxBytes = 0.0);

} // namespace mca

// Resources: the memory estimate of a scene and what the machine has (Resources.hpp).
#include "mca/Resources.hpp"

#include "mca/SceneKind.hpp"
#include "mca/State.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace mca {

namespace {

// Bytes per automaton and per pair of the solver's state arrays (State.hpp), from a one-element
// state, so that an array added there is counted here.
double stateBytesPerAutomaton() {
    Automata a;
    a.resize(1);
    return static_cast<double>(a.bytes());
}

double stateBytesPerPair() {
    Pairs p;
    p.resize(1);
    return static_cast<double>(p.bytes());
}

// What a run holds beside the state arrays, as a multiple of them: the contacts appended to the
// pairs and the cell list, the checkpoint's image of the state (a full copy, twice while it is
// handed to the writer), the writer's queue of float32 frames and the history. Calibrated on the
// peak resident memory of `mca run --out` (docs/robustness.md, "Memory estimate"): the estimate
// stays above the measured peak for every shipped scene kind at every size measured.
constexpr double kRunFactor = 4.0;
// The process before the scene: code, the C++ and OpenMP runtimes, HDF5, the writer thread.
constexpr double kBaseBytes = 48.0 * 1024 * 1024;

// A "Key:   123 kB" line of /proc/meminfo, in bytes.
std::optional<double> meminfo(const std::string& key) {
    std::ifstream in("/proc/meminfo");
    std::string line;
    while (std::getline(in, line)) {
        if (line.compare(0, key.size() + 1, key + ":") != 0) continue;
        std::istringstream s(line.substr(key.size() + 1));
        double kb = 0;
        if (s >> kb) return kb * 1024.0;
    }
    return std::nullopt;
}

// A number in a file of cgroup v2 ("max" or missing: nothing).
std::optional<double> cgroupValue(const std::string& path) {
    std::ifstream in(path);
    std::string word;
    if (!(in >> word) || word == "max") return std::nullopt;
    char* end = nullptr;
    const double v = std::strtod(word.c_str(), &end);
    if (end == word.c_str()) return std::nullopt;
    return v;
}

} // namespace

std::string resourceDir() {
    if (const char* env = std::getenv("MCA_RESOURCE_DIR"); env && *env) return env;
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec && exe.parent_path().filename() == "bin") {
        const auto installed = exe.parent_path().parent_path() / "share" / "mca-studio";
        if (std::filesystem::is_directory(installed / "scenes", ec)) return installed.string();
    }
    return MCA_SOURCE_RESOURCE_DIR;
}

MemoryEstimate estimateMemory(const SceneDesc& scene) {
    const SceneCost cost = sceneKind(scene.type).estimate(scene);
    MemoryEstimate e;
    e.automata = cost.automata;
    e.pairs = cost.pairs;
    e.bytes = kBaseBytes + kRunFactor * (cost.automata * stateBytesPerAutomaton() +
                                         cost.pairs * stateBytesPerPair());
    return e;
}

MemoryAvailable availableMemory() {
    MemoryAvailable m;
    m.bytes = std::numeric_limits<double>::infinity();
    m.source = "no limit known";
    auto consider = [&m](double bytes, std::string source) {
        if (bytes < m.bytes) {
            m.bytes = std::max(0.0, bytes);
            m.source = std::move(source);
        }
    };
    if (const auto avail = meminfo("MemAvailable"))
        consider(*avail, "MemAvailable in /proc/meminfo");
    // cgroup v2 (a container, a systemd slice): its limit less what it uses now.
    if (const auto max = cgroupValue("/sys/fs/cgroup/memory.max")) {
        const double used = cgroupValue("/sys/fs/cgroup/memory.current").value_or(0.0);
        consider(*max - used, "the cgroup's memory.max less memory.current");
    }
    rlimit rl{};
    if (getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY)
        consider(static_cast<double>(rl.rlim_cur), "the address-space limit (ulimit -v)");
    return m;
}

std::optional<double> parseByteSize(const std::string& text) {
    std::size_t k = 0;
    while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
    const char* begin = text.c_str() + k;
    char* end = nullptr;
    const double v = std::strtod(begin, &end);
    if (end == begin || !std::isfinite(v) || v < 0) return std::nullopt;
    std::string unit(end);
    while (!unit.empty() && std::isspace(static_cast<unsigned char>(unit.back()))) unit.pop_back();
    while (!unit.empty() && std::isspace(static_cast<unsigned char>(unit.front())))
        unit.erase(0, 1);
    for (char& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    double scale = 1.0;
    if (!unit.empty() && unit != "B") {
        const char* prefixes = "KMGT";
        const char* at = std::strchr(prefixes, unit[0]);
        if (!at || *at == '\0') return std::nullopt;
        const std::string rest = unit.substr(1);
        if (!rest.empty() && rest != "B" && rest != "IB") return std::nullopt;
        scale = std::pow(1024.0, static_cast<double>(at - prefixes + 1));
    }
    return v * scale;
}

std::string formatBytes(double bytes) {
    const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB"};
    int u = 0;
    while (bytes >= 1024.0 && u < 5) {
        bytes /= 1024.0;
        ++u;
    }
    char buf[48];
    std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.3g %s", bytes, units[u]);
    return buf;
}

std::optional<std::string> memoryProblem(const SceneDesc& scene, double maxBytes) {
    const MemoryEstimate e = estimateMemory(scene);
    double limit = 0.0;
    std::string source;
    if (maxBytes > 0) {
        limit = maxBytes;
        source = "--max-memory";
    } else {
        const MemoryAvailable m = availableMemory();
        limit = m.bytes;
        source = m.source;
    }
    if (!(e.bytes > limit)) return std::nullopt;
    char counts[128];
    std::snprintf(counts, sizeof counts,
                  "%.3g automata, %.3g pairs at solver.automaton_size = %g m", e.automata, e.pairs,
                  scene.solver.automatonSize);
    return "the scene needs about " + formatBytes(e.bytes) + " of memory (" + counts +
           "); available: " + formatBytes(limit) + " (" + source +
           "); use a coarser solver.automaton_size or a smaller scene" +
           (maxBytes > 0 ? ", or raise --max-memory" : "");
}

} // namespace mca

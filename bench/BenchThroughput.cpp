// `mca bench throughput` (docs/architecture.md "Benchmarks"): automaton-steps per second and
// per-stage times of the shipped scenes at two resolutions, on 1 and 2 threads, and whether every
// thread count gives the same bits (the state hash after the last step).
#include "Bench.hpp"

#include "mca/Resources.hpp"
#include "mca/SceneBuilder.hpp"
#include "mca/SceneIO.hpp"

#include <omp.h>

#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace mca::bench {

namespace {

struct Case {
    std::string name;
    std::string scene;                  // file under resources/scenes
    std::vector<std::string> overrides; // --set of the case
    long long steps;                    // default step count
};

struct Result {
    std::size_t automata = 0, pairs = 0;
    long long steps = 0;
    double wall = 0.0;
    std::uint64_t hash = 0;
    double leftOut = 0.0; // automaton-steps the quiet skip left out
    std::vector<Simulation::Stage> stages;
};

Result runCase(const Case& c, long long steps, int threads, bool fullContactSearch = false,
               bool computeQuiet = false) {
    omp_set_num_threads(threads);
    const SceneDesc scene = loadScene(mca::resourceDir() + "/scenes/" + c.scene, c.overrides);
    auto sim = buildSimulation(scene);
    sim->config.fullContactSearch = fullContactSearch;
    if (computeQuiet) { // Config::skipQuiet is read by initialise()
        sim->config.skipQuiet = false;
        sim->initialise();
    }
    Result r;
    r.automata = sim->automata.size();
    const auto t0 = std::chrono::steady_clock::now();
    for (long long s = 0; s < steps && !sim->stopped(); ++s) {
        r.leftOut += static_cast<double>(sim->automataLeftOut());
        sim->step();
    }
    r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.steps = sim->steps();
    r.pairs = sim->pairs.size();
    r.hash = sim->stateHash();
    r.stages = sim->stages;
    return r;
}

// Quiet automata: how much of a run the skip of the automata no wave has reached leaves out, and
// could leave out. Left out bit-identically, an automaton must be exactly in its reference state (at
// rest, at its reference centre, eps_v = 0) with exactly zero force, which only the exact reference
// (solver.exact_reference) gives: with r0 = d every pair starts with a round-off strain. Counted
// before every step up to the scene's end time (or until nothing is left): automata at exact rest,
// automata the skip leaves out (whole blocks, two block hops from any disturbance), and automata
// slower than 1e-6 m/s (what a skip with a tolerance, not bit-identical, could leave out). Each as a
// share of the run's automaton-steps; the speed-up is at most 1/(1 - share).
void quietBound(bool quick, int threads) {
    struct Quiet {
        const char* name;
        Case c;
    };
    const std::string xr = "solver.exact_reference=true";
    const std::vector<Quiet> cases = {
        {"compression d=0.5mm", {"", "compression.json", {xr}, 0}},
        {"compression d=0.25mm", {"", "compression.json", {"solver.automaton_size=0.25e-3", xr}, 0}},
        {"penetration d=1mm", {"", "penetration.json", {"solver.automaton_size=1e-3", xr}, 0}},
        {"penetration d=0.5mm", {"", "penetration.json", {xr}, 0}},
    };
    omp_set_num_threads(threads);
    std::printf("\nquiet automata (solver.exact_reference): the share of the run's automaton-steps at exact\n"
                "rest (what a bit-identical skip could leave out at most), left out by the skip (blocks of\n"
                "512 automata), and slower than 1e-6 m/s (what a skip with a tolerance could leave out)\n");
    std::printf("%-22s %8s %10s %13s %11s %8s %9s %8s %11s %8s\n", "case", "automata", "run steps",
                "rest gone at", "exact rest", "bound", "left out", "gain", "< 1e-6 m/s", "bound");
    for (const Quiet& k : cases) {
        const SceneDesc scene =
            loadScene(mca::resourceDir() + "/scenes/" + k.c.scene, k.c.overrides);
        auto sim = buildSimulation(scene);
        const Automata& a = sim->automata;
        const std::size_t n = a.size();
        double rest = 0.0, slow = 0.0, left = 0.0;
        long long restGone = -1;
        const long long cap = quick ? 20 : std::numeric_limits<long long>::max();
        while (sim->time() < scene.solver.endTime && sim->steps() < cap && !sim->stopped()) {
            std::size_t r = 0, v = 0;
            for (std::size_t i = 0; i < n; ++i) {
                r += a.vx[i] == 0.0 && a.vy[i] == 0.0 && a.omega[i] == 0.0 && a.fx[i] == 0.0 &&
                     a.fy[i] == 0.0 && a.torque[i] == 0.0 && a.x[i] == a.x0[i] && a.y[i] == a.y0[i] &&
                     a.theta[i] == 0.0 && a.epsV[i] == 0.0;
                v += a.vx[i] * a.vx[i] + a.vy[i] * a.vy[i] < 1e-12;
            }
            if (r == 0 && restGone < 0) restGone = sim->steps();
            if (r == 0 && v == 0) break; // nothing quiet is left to count
            rest += static_cast<double>(r);
            slow += static_cast<double>(v);
            left += static_cast<double>(sim->automataLeftOut());
            sim->step();
        }
        // The steps of the whole run: those done, and the rest of the end time at the last dt.
        const double runSteps = static_cast<double>(sim->steps()) +
                                std::max(0.0, scene.solver.endTime - sim->time()) / sim->dt();
        const double all = runSteps * static_cast<double>(n);
        const double fr = rest / all, fl = left / all, fs = slow / all;
        std::printf("%-22s %8zu %10.0f %13s %11.4f %8.3f %9.4f %8.3f %11.4f %8.3f\n", k.name, n, runSteps,
                    restGone < 0 ? "-" : std::to_string(restGone).c_str(), fr, 1.0 / (1.0 - fr), fl,
                    1.0 / (1.0 - fl), fs, 1.0 / (1.0 - fs));
        std::fflush(stdout);
    }
}

} // namespace

int throughput(const Options& o) {
    const bool q = o.quick;
    const std::vector<Case> cases = {
        {"chain N=10000", "chain-hugoniot.json", {"chain.automata=10000"}, q ? 200 : 4000},
        {"chain N=100000", "chain-hugoniot.json", {"chain.automata=100000"}, q ? 20 : 400},
        {"compression d=0.5mm", "compression.json", {}, q ? 50 : 1000},
        {"compression d=0.25mm", "compression.json", {"solver.automaton_size=0.25e-3"}, q ? 50 : 1000},
        {"penetration d=0.5mm", "penetration.json", {}, q ? 20 : 2000},
        {"penetration d=1mm", "penetration.json", {"solver.automaton_size=1e-3"}, q ? 20 : 1000},
    };
    std::vector<int> threadCounts;
    if (o.threads > 0) threadCounts = {o.threads};
    else threadCounts = {1, std::max(2, omp_get_num_procs() >= 2 ? 2 : 1)};
    std::printf("throughput: automaton-steps per second (Mas/s) from t = 0, %d cores on this machine\n"
                "hash: FNV-1a of the state after the last step; every thread count must give the same\n\n",
                omp_get_num_procs());
    std::printf("%-22s %8s %8s %7s %4s %9s %9s %8s  %-16s\n", "case", "automata", "pairs", "steps", "thr",
                "wall (s)", "Mas/s", "speedup", "hash");
    std::ofstream csv;
    if (!o.csvPath.empty()) {
        csv.open(o.csvPath);
        csv << "case,automata,pairs,steps,threads,wall_seconds,automaton_steps_per_second,hash";
    }
    bool allSame = true;
    for (const Case& c : cases) {
        const long long steps = o.steps > 0 ? o.steps : c.steps;
        std::vector<Result> results;
        for (const int t : threadCounts) {
            const Result r = runCase(c, steps, t);
            const double mas = static_cast<double>(r.automata) * static_cast<double>(r.steps) / r.wall;
            const double speedup = results.empty() ? 1.0 : results.front().wall / r.wall;
            const bool same = results.empty() || results.front().hash == r.hash;
            allSame &= same;
            std::printf("%-22s %8zu %8zu %7lld %4d %9.3f %9.3f %8.2f  %016" PRIx64 "%s\n", c.name.c_str(),
                        r.automata, r.pairs, r.steps, t, r.wall, mas / 1e6, speedup, r.hash,
                        same ? "" : "  DIFFERS");
            if (csv) {
                char hash[32];
                std::snprintf(hash, sizeof hash, "%016" PRIx64, r.hash);
                csv << "\n" << c.name << "," << r.automata << "," << r.pairs << "," << r.steps << "," << t
                    << "," << r.wall << "," << mas << "," << hash;
            }
            results.push_back(r);
        }
        // Per-stage times of each thread count, in ns per automaton-step.
        std::printf("    stage ns/automaton-step:");
        for (std::size_t s = 0; s < results.front().stages.size(); ++s) {
            std::printf(" %s", results.front().stages[s].name);
            for (const Result& r : results)
                std::printf(" %.1f", 1e9 * r.stages[s].seconds /
                                         (static_cast<double>(r.automata) * static_cast<double>(r.steps)));
            std::printf(";");
        }
        std::printf("\n");
        std::fflush(stdout);
    }
    if (csv) csv << "\n";
    std::printf("\nsame bits on every thread count: %s\n", allSame ? "yes" : "NO");

    // The skips: the same physics with the skipped work done, one thread; the bits must agree.
    struct Skip {
        const char* name;
        Case skipped, computed;
        bool fullContacts; // the computed variant searches contacts among every automaton
        bool computeQuiet; // the computed variant computes the quiet automata too
    };
    const std::string ys = "materials.steel-4340.yield_stress=1e12";
    const std::string ts = "materials.steel-4340.tensile_strength=1e12";
    const std::string xr = "solver.exact_reference=true";
    const std::vector<Skip> skips = {
        {"contact search from free-side automata only",
         {"", "penetration.json", {}, q ? 20 : 1000},
         {"", "penetration.json", {}, q ? 20 : 1000}, true, false},
        {"no return where nothing can yield",
         {"", "compression.json", {"solver.automaton_size=0.25e-3", "solver.plasticity=false"}, q ? 20 : 1000},
         {"", "compression.json", {"solver.automaton_size=0.25e-3", ys}, q ? 20 : 1000}, false, false},
        {"no fracture pass where nothing can break",
         {"", "compression.json", {"solver.automaton_size=0.25e-3", ys, "solver.plasticity=false"}, q ? 20 : 1000},
         {"", "compression.json", {"solver.automaton_size=0.25e-3", ys, "solver.plasticity=false",
                                   "solver.fracture=true", ts}, q ? 20 : 1000}, false, false},
        {"quiet automata, compression 0.25mm, exact r0",
         {"", "compression.json", {"solver.automaton_size=0.25e-3", xr}, q ? 20 : 1000},
         {"", "compression.json", {"solver.automaton_size=0.25e-3", xr}, q ? 20 : 1000}, false, true},
        {"quiet automata, penetration 0.5mm, exact r0",
         {"", "penetration.json", {xr}, q ? 20 : 2000},
         {"", "penetration.json", {xr}, q ? 20 : 2000}, false, true},
    };
    std::printf("\nskips (1 thread): the skipped work done anyway gives the same bits\n");
    std::printf("%-46s %12s %12s %8s  %s\n", "skip", "Mas/s skip", "Mas/s all", "speedup", "same bits");
    bool skipsSame = true;
    for (const Skip& k : skips) {
        const long long steps = o.steps > 0 ? o.steps : k.skipped.steps;
        const Result a = runCase(k.skipped, steps, 1);
        const Result b = runCase(k.computed, steps, 1, k.fullContacts, k.computeQuiet);
        const double ma = static_cast<double>(a.automata) * static_cast<double>(a.steps) / a.wall;
        const double mb = static_cast<double>(b.automata) * static_cast<double>(b.steps) / b.wall;
        skipsSame &= a.hash == b.hash;
        std::printf("%-46s %12.3f %12.3f %8.2f  %s", k.name, ma / 1e6, mb / 1e6, b.wall / a.wall,
                    a.hash == b.hash ? "yes" : "NO");
        if (k.computeQuiet)
            std::printf("  (%.2f %% of the automaton-steps left out)",
                        100.0 * a.leftOut / (static_cast<double>(a.automata) * static_cast<double>(a.steps)));
        std::printf("\n");
        std::fflush(stdout);
    }
    quietBound(q, threadCounts.back());
    return allSame && skipsSame ? 0 : 1;
}

} // namespace mca::bench

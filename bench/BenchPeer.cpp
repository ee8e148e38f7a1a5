// `mca bench peer` (issue 5): the MCA solver against LAMMPS on the same elastic-disc lattice, one
// after the other in one run.
//
// The lattice: nx = 201 discs per row, ny = 200 rows (40,200 discs), spacing d = 0.5 mm, periodic
// along x, the bottom row fixed and the top row driven down at 10 m/s (an impact), 2000 steps
// (--quick: 41 x 40 discs, 200 steps). Ours is the compression scene on that lattice with the
// elastic MCA response (linked pairs, shear, rotation, the many-body term, linear response law,
// the scene defaults otherwise; no plasticity, no fracture, no contact search). LAMMPS runs
// resources/bench/peer-hex-lattice.lmp (atom_style sphere, pair gran/hooke/history, fix nve/sphere
// disc, fix enforce2d) with our material, lattice size, step count and our time step, on one core
// (OMP_NUM_THREADS=1, no accelerator suffix). Both throughputs are particle-steps per second over
// the stepping loop only (ours timed here around Simulation::step; LAMMPS' own "Loop time").
//
// The LAMMPS executable: $MCA_LAMMPS if set, else the first of lmp, lmp_serial, lmp_stable, lmp_mpi
// on PATH. Without one the suite says so and exits 4 before running anything.
#include "Bench.hpp"

#include "mca/Resources.hpp"
#include "mca/SceneBuilder.hpp"
#include "mca/SceneIO.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace mca::bench {

namespace {

constexpr int kExitNoLammps = 4;
const double kSqrt3 = std::sqrt(3.0);

struct Lattice {
    int nx, ny; // discs per row, rows
    double d;   // spacing, m
    long long steps;
    double velocity; // impact velocity of the top row, m/s
};

std::string shellQuote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// The LAMMPS executable, or "" (with `why` saying what was looked for).
std::string findLammps(std::string& why) {
    auto executable = [](const std::string& p) { return access(p.c_str(), X_OK) == 0; };
    auto onPath = [&](const std::string& name) -> std::string {
        if (name.find('/') != std::string::npos) return executable(name) ? name : "";
        const char* path = std::getenv("PATH");
        std::stringstream ss(path ? path : "");
        std::string dir;
        while (std::getline(ss, dir, ':')) {
            const std::string p = (dir.empty() ? "." : dir) + "/" + name;
            if (executable(p)) return p;
        }
        return "";
    };
    if (const char* env = std::getenv("MCA_LAMMPS"); env && *env) {
        const std::string p = onPath(env);
        if (p.empty()) why = std::string("MCA_LAMMPS=") + env + " is not an executable";
        return p;
    }
    for (const char* name : {"lmp", "lmp_serial", "lmp_stable", "lmp_mpi"})
        if (const std::string p = onPath(name); !p.empty()) return p;
    why = "none of lmp, lmp_serial, lmp_stable, lmp_mpi is on PATH";
    return "";
}

struct Side {
    std::size_t particles = 0;
    std::size_t pairs = 0; // neighbour pairs at distance d
    double spacingMin = NAN, spacingMax = NAN;
    long long steps = 0;
    double wall = NAN;            // s, the stepping loop
    double dt = NAN, dtEnd = NAN; // s
    double kinetic = NAN;         // J per metre, at the end
    std::string note;
    double throughput() const { return double(particles) * double(steps) / wall; }
};

// Ours: the compression scene on the lattice, elastic.
Side runOurs(const Lattice& L, const MaterialDesc& steel, std::vector<Simulation::Stage>& stages) {
    SceneDesc s;
    s.name = "peer hexagonal lattice";
    s.type = SceneType::Compression;
    s.materials["steel-4340"] = steel;
    CompressionDesc& c = s.compression;
    c.material = "steel-4340";
    c.width = L.nx * L.d;
    c.height = L.d + (L.ny - 1) * 0.5 * kSqrt3 * L.d + 0.25 * L.d; // ny rows, not ny + 1
    c.velocity = L.velocity;
    c.loading = CompressionDesc::Loading::Normal;
    c.sides = CompressionDesc::Sides::Periodic;
    c.orientation = 0.0;
    s.solver.automatonSize = L.d;
    s.solver.response = ResponseLaw::Linear; // Hookean, as LAMMPS' contacts
    s.solver.plasticity = false;
    s.solver.fracture = false;
    s.solver.manyBody = true;
    s.solver.endTime = 1.0; // not used: the loop below counts steps

    auto sim = buildSimulation(s);
    Side r;
    r.particles = sim->automata.size();
    r.pairs = sim->pairs.size();
    r.dt = sim->dt();
    const double period = sim->config.periodicWidth;
    double lo = 1e300, hi = 0;
    for (std::size_t k = 0; k < sim->pairs.size(); ++k) {
        const auto i = static_cast<std::size_t>(sim->pairs.i[k]);
        const auto j = static_cast<std::size_t>(sim->pairs.j[k]);
        double dx = sim->automata.x[j] - sim->automata.x[i];
        if (period > 0) dx -= period * std::nearbyint(dx / period);
        const double dist = std::hypot(dx, sim->automata.y[j] - sim->automata.y[i]);
        lo = std::min(lo, dist);
        hi = std::max(hi, dist);
    }
    r.spacingMin = lo;
    r.spacingMax = hi;

    const auto t0 = std::chrono::steady_clock::now();
    for (long long k = 0; k < L.steps && !sim->stopped(); ++k) sim->step();
    r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.steps = sim->steps();
    r.dtEnd = sim->dt();
    r.kinetic = sim->energy().kinetic;
    if (sim->stopped()) r.note = "stopped: " + sim->instability()->message();
    stages = sim->stages;
    return r;
}

// The value after `key` on the first output line that contains it (NaN if none).
double numberAfter(const std::string& out, const std::string& key) {
    const auto p = out.find(key);
    if (p == std::string::npos) return NAN;
    return std::strtod(out.c_str() + p + key.size(), nullptr);
}

// LAMMPS on the deck. `output` keeps everything it printed.
Side runLammps(const std::string& lmp, const std::string& deck, const Lattice& L,
               const MaterialDesc& m, double dt, std::string& output, std::string& version,
               int& rc) {
    const double K = m.bulkModulus(), G = m.shearModulus;
    const double E = 9 * K * G / (3 * K + G);
    char vars[512];
    std::snprintf(vars, sizeof vars,
                  " -var nx %d -var ny %d -var d %.17g -var rho %.17g -var E %.17g -var vimp %.17g"
                  " -var dt %.17g -var steps %lld",
                  L.nx, L.ny, L.d, m.density, E, L.velocity, dt, L.steps);
    const std::string cmd = "OMP_NUM_THREADS=1 " + shellQuote(lmp) +
                            " -nocite -log none -echo none -in " + shellQuote(deck) + vars +
                            " 2>&1";
    output.clear();
    rc = -1;
    FILE* pipe = popen(cmd.c_str(), "r");
    if (!pipe) return {};
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) output.append(buf, n);
    rc = pclose(pipe);

    Side r;
    {
        const auto p = output.find("LAMMPS (");
        if (p != std::string::npos) version = output.substr(p, output.find(')', p) - p + 1);
    }
    // "Loop time of X on 1 procs for S steps with N atoms"
    const auto p = output.find("Loop time of ");
    if (p != std::string::npos) {
        double wall = 0;
        int procs = 0;
        long long steps = 0, atoms = 0;
        if (std::sscanf(output.c_str() + p,
                        "Loop time of %lf on %d procs for %lld steps with %lld atoms", &wall,
                        &procs, &steps, &atoms) == 4) {
            r.wall = wall;
            r.steps = steps;
            r.particles = static_cast<std::size_t>(atoms);
            if (procs != 1) r.note = std::to_string(procs) + " procs";
        }
    }
    const double created = numberAfter(output, "Created ");
    if (r.particles == 0 && std::isfinite(created)) r.particles = static_cast<std::size_t>(created);
    // The half neighbour list with cutoff d + skin (skin 0.1 d) holds exactly the pairs at d.
    const double neighbours = numberAfter(output, "Total # of neighbors = ");
    if (std::isfinite(neighbours)) r.pairs = static_cast<std::size_t>(neighbours);
    // "Lattice spacing in x,y,z = d sqrt3 d d": the nearest-neighbour distance is the x spacing.
    r.spacingMin = r.spacingMax = numberAfter(output, "Lattice spacing in x,y,z = ");
    r.dt = r.dtEnd = dt;
    // The last thermo row: step atoms ke contacts.
    const auto t = p == std::string::npos || p < 2 ? std::string::npos : output.rfind('\n', p - 2);
    if (t != std::string::npos) {
        long long step = 0, atoms = 0;
        double ke = 0, contacts = 0;
        if (std::sscanf(output.c_str() + t + 1, "%lld %lld %lf %lf", &step, &atoms, &ke,
                        &contacts) == 4)
            r.kinetic = ke;
    }
    return r;
}

std::string lastLines(const std::string& s, std::size_t n) {
    std::vector<std::string> lines;
    std::stringstream ss(s);
    for (std::string line; std::getline(ss, line);) lines.push_back(line);
    std::string tail;
    for (std::size_t k = lines.size() > n ? lines.size() - n : 0; k < lines.size(); ++k)
        tail += "  " + lines[k] + "\n";
    return tail.empty() ? "  (nothing)\n" : tail;
}

} // namespace

int peer(const Options& o) {
    const Lattice L =
        o.quick ? Lattice{41, 40, 0.5e-3, 200, 10.0} : Lattice{201, 200, 0.5e-3, 2000, 10.0};
    const std::string deck = mca::resourceDir() + "/bench/peer-hex-lattice.lmp";
    std::string why;
    const std::string lmp = findLammps(why);
    if (lmp.empty()) {
        std::fprintf(
            stderr,
            "mca bench peer: LAMMPS not found (%s).\n"
            "  It needs the LAMMPS executable: on Debian `apt-get install lammps` (gives lmp),\n"
            "  or set MCA_LAMMPS to the executable.\n",
            why.c_str());
        return kExitNoLammps;
    }
    if (access(deck.c_str(), R_OK) != 0) {
        std::fprintf(stderr, "mca bench peer: cannot read the LAMMPS deck %s\n", deck.c_str());
        return 2;
    }
    const int threads = o.threads > 0 ? o.threads : 1;
    const MaterialDesc& steel = materialPresets().at("steel-4340");

    std::printf(
        "peer%s: %d x %d hexagonal lattice of touching discs, d = %.3g mm, periodic along x,\n"
        "  bottom row fixed, top row driven down at %.3g m/s, %lld steps; steel 4340 (rho %.0f,\n"
        "  c0 %.0f m/s, G %.3g GPa); particle-steps per second over the stepping loop only\n",
        o.quick ? " (quick)" : "", L.nx, L.ny, L.d * 1e3, L.velocity, L.steps, steel.density,
        steel.c0, steel.shearModulus / 1e9);
    std::printf(
        "  ours:   MCA, linear response, linked pairs with shear and rotation, many-body term,\n"
        "          scene defaults otherwise; no plasticity, fracture or contact search; %d "
        "thread%s\n",
        threads, threads == 1 ? "" : "s");
    std::printf("  LAMMPS: %s -in %s\n          (gran/hooke/history, nve/sphere disc, enforce2d; "
                "OMP_NUM_THREADS=1, 1 process)\n\n",
                lmp.c_str(), deck.c_str());
    std::fflush(stdout);

    const int savedThreads = omp_get_max_threads();
    omp_set_num_threads(threads);
    std::vector<Simulation::Stage> stages;
    const Side ours = runOurs(L, steel, stages);
    omp_set_num_threads(savedThreads);

    std::string output, version;
    int rc = 0;
    const Side peer = runLammps(lmp, deck, L, steel, ours.dt, output, version, rc);
    if (rc != 0 || !std::isfinite(peer.wall) || peer.wall <= 0) {
        const int status = rc >= 0 && WIFEXITED(rc) ? WEXITSTATUS(rc) : rc;
        std::fprintf(stderr,
                     "mca bench peer: LAMMPS (%s) failed (exit status %d); its last output:\n%s",
                     lmp.c_str(), status, lastLines(output, 25).c_str());
        return 1;
    }

    std::printf("%-8s %9s %9s %10s %17s %12s %7s %10s %14s\n", "solver", "discs", "pairs",
                "pairs/disc", "spacing (mm)", "dt (s)", "steps", "loop (s)", "particle-st/s");
    auto row = [&](const char* name, const Side& s) {
        char spacing[40];
        if (s.spacingMin == s.spacingMax)
            std::snprintf(spacing, sizeof spacing, "%.6f", s.spacingMin * 1e3);
        else
            std::snprintf(spacing, sizeof spacing, "%.6f-%.6f", s.spacingMin * 1e3,
                          s.spacingMax * 1e3);
        std::printf("%-8s %9zu %9zu %10.4f %17s %12.4g %7lld %10.3f %14.4g%s%s\n", name,
                    s.particles, s.pairs, double(s.pairs) / double(s.particles), spacing, s.dt,
                    s.steps, s.wall, s.throughput(), s.note.empty() ? "" : "  ", s.note.c_str());
    };
    row("MCA", ours);
    row("LAMMPS", peer);
    const double ratio = ours.throughput() / peer.throughput();
    const bool same = ours.particles == peer.particles && ours.pairs == peer.pairs &&
                      std::abs(ours.spacingMin / peer.spacingMin - 1) < 1e-9 &&
                      std::abs(ours.spacingMax / peer.spacingMax - 1) < 1e-9;
    std::printf("\nsame lattice: %s (discs, neighbour pairs at distance d, spacing)\n",
                same ? "yes" : "NO");
    std::printf("MCA dt %.4g s at the start, %.4g s at the end (recomputed every 10 steps); LAMMPS "
                "dt %.4g s fixed\n",
                ours.dt, ours.dtEnd, peer.dt);
    std::printf("kinetic energy at the end: MCA %.4g J/m, LAMMPS %.4g J/m (motion check, not a "
                "comparison)\n",
                ours.kinetic, peer.kinetic);
    std::printf("MCA stage ns/automaton-step:");
    for (const Simulation::Stage& st : stages)
        std::printf(" %s %.1f;", st.name,
                    1e9 * st.seconds / (double(ours.particles) * double(ours.steps)));
    std::printf("\n%s\n", version.c_str());
    std::printf("throughput: MCA %.4g, LAMMPS %.4g particle-steps/s; ratio MCA/LAMMPS %.3f "
                "(target >= 2: %s)\n",
                ours.throughput(), peer.throughput(), ratio, ratio >= 2 ? "met" : "not met");

    if (!o.csvPath.empty()) {
        std::ofstream csv(o.csvPath);
        csv << "solver,particles,pairs,spacing_min_m,spacing_max_m,dt_s,steps,loop_seconds,"
               "particle_steps_per_second,ratio_to_lammps\n";
        for (const auto& [name, s] :
             {std::pair<const char*, const Side&>{"mca", ours}, {"lammps", peer}})
            csv << name << ',' << s.particles << ',' << s.pairs << ',' << s.spacingMin << ','
                << s.spacingMax << ',' << s.dt << ',' << s.steps << ',' << s.wall << ','
                << s.throughput() << ',' << s.throughput() / peer.throughput() << '\n';
        if (!csv) {
            std::fprintf(stderr, "mca bench: cannot write %s\n", o.csvPath.c_str());
            return 2;
        }
    }
    return same ? 0 : 1;
}

} // namespace mca::bench

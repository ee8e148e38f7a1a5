// The step's own state (Simulation::Work): what each 2D stage keeps between steps or reuses as
// scratch, grouped by the stage that owns it, and the blocks every pass runs in.
//
// Parallel and deterministic (docs/performance.md): a pair pass writes only its own pair's data;
// an automaton pass gathers its pairs' results in pair order (the incidence lists are sorted),
// which is exactly the order in which a serial scatter over the pairs would add them. Sums over
// many elements are added per fixed-size block (kBlock) into that stage's typed block sums, then
// block by block in order. So the bits of a run do not depend on the number of threads. Nothing
// allocates inside a step unless a scratch array has to grow past what was reserved at
// initialise() (the contact list, the contact grid).
#pragma once

#include "mca/Simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

namespace mca::step {

inline constexpr double kThird = 1.0 / 3.0;
inline constexpr std::size_t kBlock = 512;        // elements per block of the ordered reductions
inline constexpr std::size_t kParallelMin = 4096; // fewer elements: one thread (fork costs more)
// A stage that finds the stiffest K'/rho this much above the last dt update's recomputes dt at
// once: a sudden stiffening (an impact driving automata up the shock adiabat) must not wait for
// the next scheduled update (Config::dtUpdateInterval).
inline constexpr double kStiffeningTrigger = 1.1;
// Pairs of an interior automaton of the hexagonal lattice: fewer at t = 0 marks a surface one.
inline constexpr std::uint8_t kFullyLinked = 6;

// The minimum image of dx in a period (0: not periodic).
inline double wrap(double dx, double period) {
    return period > 0.0 ? dx - period * std::nearbyint(dx / period) : dx;
}

// A centre that left [0, period) by less than a period, put back (the drift does it every step).
inline double intoPeriod(double x, double period) {
    if (x < 0.0) return x + period;
    return x >= period ? x - period : x;
}

// The pairs of each automaton in pair order, as CSR lists with entry 2k + side (side 1 where the
// automaton is j): the lattice pairs (fixed at initialise) and the contacts (rebuilt with the
// contact list); per entry the side's weight S q0 / Omega0 for the homogenisation. And each
// automaton's lattice neighbours, to tell a contact from a lattice pair.
struct IncidenceLists {
    std::vector<std::int32_t> nbrStart, nbrList;
    std::vector<std::int32_t> latStart, latList, conStart, conList;
    std::vector<double> latWeight, conWeight;
};

// The lists as plain pointers, taken once per pass: an automaton pass gathers through them
// without reloading the vectors after every store.
struct Incidence {
    const std::int32_t* latStart;
    const std::int32_t* latList;
    const double* latWeight;
    const std::int32_t* conStart;
    const std::int32_t* conList;
    const double* conWeight;

    explicit Incidence(const IncidenceLists& l)
        : latStart(l.latStart.data()), latList(l.latList.data()), latWeight(l.latWeight.data()),
          conStart(l.conStart.data()), conList(l.conList.data()), conWeight(l.conWeight.data()) {}

    // f(pairIndex, sideJ) for every pair of automaton `id`, in pair order (lattice pairs first).
    // An f that takes a third argument also gets the side's weight S q0 / Omega0.
    template <class F> void forEach(std::size_t id, F&& f) const {
        each(latStart, latList, latWeight, id, f);
        each(conStart, conList, conWeight, id, f);
    }
    // The same over the lattice pairs only.
    template <class F> void forEachLattice(std::size_t id, F&& f) const {
        each(latStart, latList, latWeight, id, f);
    }

private:
    template <class F>
    static void each(const std::int32_t* start, const std::int32_t* list, const double* weight,
                     std::size_t id, F& f) {
        constexpr bool weighted = std::is_invocable_v<F&, std::size_t, bool, double>;
        for (std::int32_t e = start[id], last = start[id + 1]; e < last; ++e) {
            if constexpr (weighted)
                f(static_cast<std::size_t>(list[e] >> 1), (list[e] & 1) != 0, weight[e]);
            else
                f(static_cast<std::size_t>(list[e] >> 1), (list[e] & 1) != 0);
        }
    }
};

// The force and torque that automaton k's pairs exert on it, gathered in pair order into fx, fy and
// torque (the half-kick's, and the forces at t = 0). P: the pairs, or a view of them.
template <class P>
inline void gatherPairForces(const P& p, const Incidence& inc, std::size_t k, double& fx,
                             double& fy, double& torque) {
    inc.forEach(k, [&](std::size_t q, bool sideJ) {
        if (!p.active[q]) return;
        // Branch-free on the side (which alternates from pair to pair): -x added is x subtracted,
        // the same bits.
        const double sign = sideJ ? -1.0 : 1.0;
        fx += sign * p.fx[q];
        fy += sign * p.fy[q];
        torque += sideJ ? p.torqueJ[q] : p.torqueI[q];
    });
}

inline constexpr int kCarriedArrays = 10; // per-contact arrays a contact keeps over a rebuild

// The contact search (step/ContactSearch.cpp): its cell grid, the candidates, the contacts found
// and the scratch of a rebuild, sized once at initialise (the cell grid by the first search: it
// grows only).
struct ContactSearchState {
    struct Found {
        std::int32_t i, j;
        std::uint32_t offset; // neighbour cell of j seen from i, 0..8
    };
    std::vector<std::int32_t> cellHead, cellNext; // cell lists (cellHead all -1 between searches)
    std::vector<std::int32_t> candidates;
    std::vector<std::uint8_t> candidate;      // free side, or a neighbour with one (monotone)
    std::vector<std::size_t> cellOfAutomaton; // scratch of a search: each automaton's cell
    std::vector<std::uint8_t> candidateNow;   // scratch of a search: isCandidate per automaton
    std::vector<Found> found;
    std::vector<std::vector<Found>> foundPart; // per part of a parallel search
    std::vector<double> xAtBuild, yAtBuild;    // positions at the last build
    double maxMove2 = 0.0;                     // largest squared displacement since the last build
    bool built = false;
    // Scratch of a rebuild: the new contacts, where each was before, the old contact block.
    std::vector<std::int32_t> freshI, freshJ;
    std::vector<std::int64_t> carried;
    std::vector<double> oldContact[kCarriedArrays];
    std::vector<std::uint8_t> oldActive;
};

// Quiet automata (Config::skipQuiet; step/QuietSkip.cpp). Per block of automata: whether any of
// its automata has left the exact reference state (monotone), and whether the block is left out
// of this step (no disturbed block within two block hops: a step reads each neighbour's
// neighbours). A block of lattice pairs is left out when every automaton block its pairs touch is.
struct QuietSkip {
    std::vector<std::uint8_t> disturbed, skipAutomata, skipPairs;
    std::vector<std::int32_t> blockNbrStart, blockNbrList; // automaton-block adjacency (CSR)
    std::vector<std::int32_t> pairBlockLo, pairBlockHi;    // automaton blocks of a pair block
    std::vector<std::uint8_t> nearDisturbed;               // scratch of update()
    std::size_t undisturbedBlocks = 0;
    bool tracking = false; // some block may still be undisturbed: check after each step
    bool skip = false;     // some block is left out of this step
    bool firstStep = true; // the first step computes every block, then checks them all

    // The block graph of the lattice pairs; the first step computes all.
    void setUp(const Pairs& pairs, std::size_t automata, std::size_t latticePairs, bool enabled);
    bool disturb(std::size_t block); // marks it disturbed; false if it already was
    void update();                   // skipAutomata, skipPairs from disturbed
    bool skipsAutomata(std::size_t begin) const { return skip && skipAutomata[begin / kBlock]; }
    bool skipsPairs(std::size_t begin, std::size_t end, std::size_t latticePairs) const {
        return skip && end <= latticePairs && skipPairs[begin / kBlock];
    }
};

// The typed sums of each pass's blocks (aligned: threads write neighbouring blocks).
struct alignas(64) NoSums {};
struct alignas(64) DriftSums {
    double maxMove2 = 0.0; // largest squared move since the last contact build
};
struct alignas(64) VolumeSums {
    double fadeWork = 0.0;     // fracture energy released by fading volume offsets, J
    double viscousPower = 0.0; // W
    double maxRate = 0.0;      // largest compression rate, 1/s
    double maxStiffness = 0.0; // largest K'/rho of compressed automata
    std::int64_t firstCapped = -1, capped = 0; // newly capped automata
    std::int64_t firstCollapsed = -1;          // first automaton with eps_v <= -1
};
struct alignas(64) ReturnSums {
    double plasticWork = 0.0;  // J
    std::int64_t negative = 0; // returns that booked a negative dissipation
    std::int64_t deferred = 0; // returns cut short so as not to book a negative dissipation
    double mostNegative = 0.0; // the most negative, relative to Omega0 sigma_Y^2 / 2G
};
struct alignas(64) ForceSums {
    double dashpotPower = 0.0;   // W
    double fractureEnergy = 0.0; // released by the pairs that broke, J
    double frictionWork = 0.0;   // J
    std::int64_t broken = 0;     // pairs that broke in this block
};
struct alignas(64) EnergySums { // Simulation::energy(), J (scale: sum m c0^2, J)
    double kinetic = 0.0, verlet = 0.0, elastic = 0.0, sidePath = 0.0, scale = 0.0;
};
struct alignas(64) BoundsSums { // the contact search's box of the finite centres, m
    double xmin = std::numeric_limits<double>::infinity(), ymin = xmin;
    double xmax = -std::numeric_limits<double>::infinity(), ymax = xmax;
    std::int64_t nonFinite = 0; // automata with a non-finite centre
};
struct alignas(64) KickSums {
    double edgeWork = 0.0;      // removed at damped and absorbing edges, J
    std::int64_t nonFinite = 0; // automata with a non-finite or runaway velocity
};

// Runs body(sums, begin, end) over fixed blocks of [0, n), in parallel; returns the block count.
// Each block's sums start from their defaults; `blocks` grows only with the contact list.
template <class Sums, class F>
std::size_t forBlocks(std::vector<Sums>& blocks, std::size_t n, F&& body) {
    const std::size_t nb = (n + kBlock - 1) / kBlock;
    if (blocks.size() < nb) blocks.resize(nb + nb / 2 + 1);
    const auto count = static_cast<std::int64_t>(nb);
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
    for (std::int64_t b = 0; b < count; ++b) {
        Sums& s = blocks[static_cast<std::size_t>(b)];
        s = Sums{};
        const std::size_t begin = static_cast<std::size_t>(b) * kBlock;
        body(s, begin, std::min(n, begin + kBlock));
    }
    return nb;
}

} // namespace mca::step

namespace mca {

struct Simulation::Work {
    step::IncidenceLists incidence;
    step::ContactSearchState contacts;
    step::QuietSkip quiet;
    // Block sums, one vector per pass that sums anything.
    std::vector<step::NoSums> none;
    std::vector<step::DriftSums> drift;
    std::vector<step::VolumeSums> volume;
    std::vector<step::ReturnSums> plastic;
    std::vector<step::ForceSums> forces;
    std::vector<step::KickSums> kick;
    std::vector<step::BoundsSums> bounds; // the contact search's box
    std::vector<step::EnergySums> energy; // Simulation::energy(), outside the stages
    std::vector<double> energyBodies;     // energy(&bodies): per block, 3 sums per body
    std::size_t bodyCount = 1;            // 1 + the largest Automata::body (initialise())
    std::vector<double> impedance;        // per material: rho0 c_s, Pa s/m (the slip dashpot)
    std::vector<double> shear;            // per automaton: its material's G, Pa (the pair passes)
    std::vector<std::uint8_t> brokeNow;   // lattice pairs that broke in this step's force pass
    std::vector<std::int32_t> brokenList; // the same, in pair order (Simulation::brokenInStep)
    // Per lattice pair: its direction in the reference state (from x0, y0), for the reference
    // share of the mean stress in each automaton's stress tensor (step/AutomatonStress.cpp).
    std::vector<double> n0x, n0y;
    // Per automaton, scratch of the step: the side shift B (xx, yy, xy) of the radial return
    // (laws::SideMap), which the force pass adds to the M-scaled sides of its linked pairs.
    std::vector<double> shift;

    step::Incidence lists() const { return step::Incidence(incidence); }
    // Every block vector sized for n elements, so that a step does not allocate.
    void reserveBlocks(std::size_t n) {
        const std::size_t nb = n / step::kBlock + 2;
        none.resize(nb);
        drift.resize(nb);
        volume.resize(nb);
        plastic.resize(nb);
        forces.resize(nb);
        kick.resize(nb);
        bounds.resize(nb);
        energy.resize(nb);
    }
};

} // namespace mca

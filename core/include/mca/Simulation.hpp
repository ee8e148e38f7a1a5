// Simulation: one MCA run's state and its time step, as an ordered list of named stages.
//
// step() reads top to bottom as PHYSICS.md section 5: half-kick and drift, pair kinematics, pair
// response, forces, half-kick and boundary conditions. The stage list is composed by the
// SceneBuilder from what the scene needs: a stage a scene does not use is not in the list (the 1D
// chain has no shear, rotation, plasticity, fracture or contact stage). Each stage is timed.
//
// The stable time step (PHYSICS.md 5) is recomputed every `dtUpdateInterval` steps from the current
// largest tangent modulus K'; it shrinks at once and never grows by more than 5 % per update.
//
// Numerical trouble (a non-finite velocity, an automaton volume at or below zero, an energy
// blow-up) stops the run: step() then does nothing and instability() says where, when and what.
#pragma once

#include "mca/SceneDesc.hpp"
#include "mca/State.hpp"
#include "mca/VolumeResponse.hpp"

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace mca {

struct MaterialModel {
    std::string name;
    double density = 0.0;  // rho0, kg/m^3
    double c0 = 0.0;       // bulk sound speed, m/s
    double shearModulus = 0.0;
    double yieldStress = 0.0;      // sigma_Y0, Pa
    double hardeningModulus = 0.0; // H, Pa
    double tensileStrength = 0.0;  // fracture thresholds (PHYSICS.md 3.2); 0 = criterion off
    double failureStrain = 0.0;
    double compressiveStrength = 0.0;
    VolumeResponse response;
    double shearSpeed() const { return std::sqrt(shearModulus / density); } // c_s, m/s
    // The normal stress of a contact at the strain eps = h/r0 of its own overlap: this material's
    // stress in uniaxial strain, f(eps) + 4G eps/3, compression only (PHYSICS.md 3.3 [CHOICE],
    // docs/physics-notes.md); and its energy density W(eps) + 2G eps^2/3 (J/m^3), whose
    // derivative it is.
    double contactStress(double eps) const {
        return eps < 0.0 ? response.stress(eps) + 4.0 * shearModulus * eps / 3.0 : 0.0;
    }
    double contactEnergy(double eps) const {
        return eps < 0.0 ? response.energy(eps) + 2.0 * shearModulus * eps * eps / 3.0 : 0.0;
    }
};

struct Instability {
    enum class Kind { NonFinite, VolumeCollapse, EnergyBlowUp, Runaway } kind;
    std::int64_t automaton = -1; // index of the automaton where it was found
    std::int64_t step = 0;
    double time = 0.0;           // s
    std::string quantity;        // e.g. "velocity", "volumetric strain", "total energy"
    double value = 0.0;
    std::string message() const;
};

// Strain energy density (s^2 + tau^2)/4G of a pair side, J/m^3. A material without shear stiffness
// (G = 0 is allowed) never builds up s or tau, and stores nothing: 0, not 0/0.
inline double sideEnergyDensity(double s, double tau, double shearModulus) {
    return shearModulus > 0.0 ? (s * s + tau * tau) / (4.0 * shearModulus) : 0.0;
}

// No valid scene moves an automaton faster than this (impacts up to 2e4 m/s, sound speeds far
// below): a faster one is a blow-up, stopped before its energies overflow (m/s).
inline constexpr double kMaxSpeed = 1e6;

struct EnergyBalance {
    double kinetic = 0.0;        // J (per unit thickness where 2D)
    double elastic = 0.0;        // J, stored in pair cells
    double viscous = 0.0;        // J dissipated by the artificial viscosity so far
    double plastic = 0.0;        // J dissipated by plasticity so far (2D)
    double fracture = 0.0;       // J released by pairs switching to unlinked (2D)
    double friction = 0.0;       // J done by the tangential (Coulomb) force of contacts (2D)
    double damping = 0.0;        // J removed at damped or absorbing edges (2D)
    double boundaryWork = 0.0;   // J done on the system by prescribed-velocity automata so far
    double initial = 0.0;        // J, kinetic + elastic at t = 0
    double mechanical() const { return kinetic + elastic; }
    double dissipated() const { return viscous + plastic + fracture + friction + damping; }
    // (E_mech + dissipated - E0 - W_b) / max(E0, |W_b|): 0 for a perfect integrator.
    double relativeError() const;
};

class Simulation {
public:
    using StageFn = void (Simulation::*)();
    struct Stage {
        const char* name;
        StageFn run;
        double seconds = 0.0; // accumulated wall time
    };

    struct Config {
        double referenceSize = 0.5e-3;  // d0, m
        double timeStepFactor = 0.3;
        int dtUpdateInterval = 10;
        ViscosityDesc viscosity;
        double energyBlowUpFactor = 2.0; // stop when E_mech > factor * (E0 + W_b) + slack
        bool oneDimensional = true;      // the chain's 1D mode (PHYSICS.md 6.1)
        bool manyBody = true;            // 2D: the volumetric term of PHYSICS.md 2.3
        double periodicWidth = 0.0;      // 2D: period along x, m (0: not periodic)
        double friction = 0.1;           // Coulomb mu of unlinked pairs
        double contactSkin = 0.2;        // cell-list skin, in d0
        double edgeDamping = 0.1;        // kappa of damped edges, per step
        // Fraction of the lagged side mismatch R fed back into the split of PHYSICS.md 2.2
        // (1 = the full closed form; see docs/physics-notes.md for why the default is 0).
        double splitRelaxation = 0.0;
        double hourglass = 0.0;          // hourglass-control stiffness / K' (docs/physics-notes.md)
        bool plasticity = false;         // 2D: the radial return (PHYSICS.md 3.1)
        bool fracture = false;           // 2D: the fracture criteria (PHYSICS.md 3.2)
        // 2D: search contacts among every automaton, not only those with a free side (surface or
        // broken pair); the same result, for the test that proves the skip changes nothing.
        bool fullContactSearch = false;
        // 2D: leave blocks of automata that no disturbance has reached out of the step (only
        // automata exactly in the reference state qualify; docs/performance.md). The same bits as
        // computing them; false computes them, for the benchmark and the test of that. Read by
        // initialise(). State written through the API between steps must be followed by
        // initialise(), as always, or a quiet block would not see it.
        bool skipQuiet = true;
    };

    Automata automata;
    Pairs pairs;
    std::vector<MaterialModel> materials;
    std::vector<std::string> bodyNames; // indexed by Automata::body
    std::vector<Stage> stages;
    Config config;

    // Stage functions (composed into `stages` by the SceneBuilder).
    void stageHalfKickDrift();
    void stagePairKinematics1D();
    void stagePairResponse1D();
    void stagePairForces1D();
    void stageHalfKickBoundaries();
    // 2D stages (PHYSICS.md 5, in order). Each is one pass over the pairs or over the automata
    // (Simulation2D.cpp): a pair pass writes only its pair's data, an automaton pass gathers its
    // pairs' results in pair order, so that any number of threads gives the same bits.
    void stageHalfKickDrift2D();
    void stageContactSearch();
    void stagePairKinematics2D();
    void stageAutomatonVolume();   // eps_v, sigma_m, K' (and the hourglass fit)
    void stagePairTrialStress();   // trial s and tau (and the hourglass side forces)
    void stageAutomatonStress();   // homogenised deviator and the radial return
    void stagePairForces2D();      // return scaling, fracture, the pair forces
    void stageHalfKickBoundaries2D();

    // Homogenised deviatoric stress (dxx, dyy, dxy) and von Mises stress of every automaton from
    // the current pair forces (PHYSICS.md 3.1 step 1-3); the plasticity stage does this itself.
    void homogeniseStress();
    // Whether the step needs the homogenised deviator: the radial return, or the Drucker-Prager
    // fracture criterion (which reads the von Mises stress).
    bool needsDeviator() const;
    // Kinetic and elastic energy per body (indexed by Automata::body), J; pair sides count for the
    // body of their automaton.
    void energyByBody(std::vector<double>& kinetic, std::vector<double>& elastic) const;
    // Number of linked pairs switched to unlinked so far.
    std::int64_t brokenPairs() const { return brokenPairs_; }
    // Number of contact (non-lattice) pairs currently in the pair list.
    std::size_t contactPairs() const { return pairs.size() - latticePairs_; }
    void setLatticePairCount(std::size_t n) { latticePairs_ = n; }
    // Takes each lattice pair's reference length from the built positions, r0 = |R_j - R_i| computed
    // exactly as the step computes it, with q0 = r0/2 on each side (periodic centres first put inside
    // the period): the lattice then starts exactly unstrained, not with strains of round-off size
    // against r0 = d, and an automaton no wave has reached feels exactly zero force, so that the
    // quiet skip (Config::skipQuiet) can leave it out. Call initialise() after it. The builders call
    // it for solver.exact_reference (off by default: it changes the bits of every run, and Table 1
    // was computed without it).
    void takeLatticeReference();

    // Called once after the state is built: forces at t = 0, first dt, initial energy.
    void initialise();
    void step();

    double time() const { return time_; }
    std::int64_t steps() const { return steps_; }
    double dt() const { return dt_; }
    double stableDt() const { return dtStable_; }
    bool stopped() const { return instability_.has_value(); }
    const std::optional<Instability>& instability() const { return instability_; }

    // Kinetic and elastic energy now, with the running dissipation and boundary work.
    EnergyBalance energy() const;
    // Number of automata that have entered the capped branch of the shock adiabat at least once.
    std::int64_t cappedAutomata() const { return cappedCount_; }
    // The first capped-branch entry as a message ("" while none), for the one warning of a run.
    const std::string& cappedWarning() const { return cappedWarning_; }

    // A 64-bit FNV-1a hash of the bits of the evolving state (positions, velocities, rotations,
    // strains, pair forces and states, contacts, time): equal hashes mean the same trajectory, bit
    // for bit (the determinism check across thread counts and optimisations). -0 counts as +0.
    // The energy bookkeeping sums are not part of it (they never feed back into the motion).
    std::uint64_t stateHash() const;

    // Automata the quiet skip leaves out of the next step (Config::skipQuiet), 0 once every block
    // has been disturbed.
    std::size_t automataLeftOut() const;

    // Central specific force of pair k (Pa, tension positive) as applied in the last step.
    double pairStress(std::size_t k) const { return pairs.sigma[k]; }

private:
    void updateTimeStep();
    void checkEnergy();
    void stop(Instability::Kind kind, std::int64_t automaton, std::string quantity, double value,
              double at);
    double drivenPower() const; // power done on the system by the driven automata, W
    double verletKineticTerm() const; // dt^2/8 sum F^2/m (+ torques), J: see energy()
    // Strain energy of the hourglass control in pair k's sides, (S q0/2) hg^2/(h K'), J.
    double hourglassSideEnergy(std::size_t k) const;
    double returnDissipation(std::size_t k, double M) const; // J, see the .cpp
    double hourglassEnergy() const; // over the linked pairs, J
    double contactEnergy() const;   // over the contacts, J
    double contactHalfEnergy(std::size_t k, std::int32_t id) const; // side id's half of contact k, J

    double time_ = 0.0;
    double dt_ = 0.0;
    double dtStable_ = 0.0;
    std::int64_t steps_ = 0;
    double maxCompressionRate_ = 0.0; // max |eps_rate| over compressing cells in the last step
    void updateTimeStep2D();
    void initialise2D();
    void sumPairVolumes();
    // Marks automaton id as having entered the capped branch; the first one makes the warning.
    void noteCapped(std::size_t id, double eps, double kMax);
    double sideStress(std::size_t k, bool sideJ) const; // sigma_i(j) or sigma_j(i), Pa

    double stiffestAtUpdate_ = 0.0; // max K'/rho over compressed automata at the last dt update
    double stiffest1D_ = 0.0;       // the chain's max K'/rho over its cells at the last dt update
    std::int64_t brokenPairs_ = 0;
    std::size_t latticePairs_ = 0;
    double plasticWork_ = 0.0;     // J dissipated by the radial return
    double fractureWork_ = 0.0;    // J released when pairs unlinked
    double frictionWork_ = 0.0;    // J done by the tangential force of contacts
    double dampingWork_ = 0.0;     // J removed by damped and absorbing edges
    // Cell list of the contact search (cellHead_ is all -1 between searches).
    std::vector<std::int32_t> cellHead_, cellNext_, candidates_;
    std::vector<std::uint8_t> contactCandidate_; // free side, or a neighbour with one
    std::vector<std::size_t> cellOfAutomaton_;   // scratch of a search: each automaton's cell
    std::vector<std::uint8_t> candidateNow_;     // scratch of a search: isCandidate per automaton
    struct FoundContact {
        std::int32_t i, j;
        std::uint32_t offset; // neighbour cell of j seen from i, 0..8
    };
    std::vector<FoundContact> found_;
    std::vector<std::vector<FoundContact>> foundPart_; // per part of a parallel search
    std::vector<double> xAtBuild_, yAtBuild_;
    double maxMove2_ = 0.0; // largest squared displacement since the last build
    bool contactsBuilt_ = false;
    // Scratch of a contact rebuild, sized once: the new contacts and the old contact block.
    std::vector<std::int32_t> freshI_, freshJ_;
    std::vector<std::int64_t> carried_;
    std::vector<double> oldContact_[9];
    std::vector<std::uint8_t> oldActive_;
    // Lattice neighbours of each automaton (CSR), to tell a contact from a lattice pair.
    std::vector<std::int32_t> nbrStart_, nbrList_;
    // The pairs of each automaton in pair order (CSR; entry 2k + side, side 1 where it is j):
    // lattice pairs (fixed) and contacts (rebuilt with the contact list).
    std::vector<std::int32_t> latStart_, latList_, conStart_, conList_;
    // Per entry: S q0 / Omega0 of that side, the homogenisation's weight (constant for the lattice).
    std::vector<double> latWeight_, conWeight_;
    void buildIncidence();        // the lattice lists and the contact lists
    void buildContactIncidence(); // the contact lists alone, after a contact search
    template <class F> void forEachPairOf(std::size_t id, F&& f) const;
    struct Incidence;               // the lists above as plain pointers (Simulation2D.cpp)
    Incidence incidence() const;
    std::vector<double> impedance_; // per material: rho0 c_s, Pa s/m
    std::vector<double> shear_;     // per automaton: its material's G, Pa (for the pair passes)
    // Per-block partial results of the passes: blocks of fixed size, so that sums are added in
    // the same order for any number of threads.
    struct alignas(64) BlockSums {
        double sum[3];
        double max[2];
        std::int64_t first; // smallest index with an event, -1 if none
        std::int64_t count;
        std::int64_t other; // smallest index with a second kind of event, -1 if none
    };
    std::vector<BlockSums> blocks_;
    std::vector<std::uint8_t> brokeNow_; // lattice pairs that broke in this step's force pass
    // Quiet automata (Config::skipQuiet). Per block of automata: whether any of its automata has
    // left the exact reference state (monotone), and whether the block is left out of this step
    // (no disturbed block within two block hops: a step reads each neighbour's neighbours). A
    // block of lattice pairs is left out when every automaton block its pairs touch is.
    std::vector<std::uint8_t> disturbed_, skipAutomata_, skipPairs_;
    std::vector<std::int32_t> blockNbrStart_, blockNbrList_; // automaton-block adjacency (CSR)
    std::vector<std::int32_t> pairBlockLo_, pairBlockHi_;    // automaton blocks of a pair block
    std::vector<std::uint8_t> nearDisturbed_;                // scratch of updateQuietSkip
    std::size_t undisturbedBlocks_ = 0;
    bool quietTracking_ = false; // some block may still be undisturbed: check after each step
    bool quietSkip_ = false;     // some block is left out of this step
    bool quietFirstStep_ = true; // the first step computes every block, then checks them all
    void setUpQuietSkip();       // at initialise(): the block graph; the first step computes all
    bool atReference(std::size_t id) const; // automaton id and its pairs exactly as built
    bool disturb(std::size_t block);        // marks it disturbed; false if it already was
    void noteDisturbed(bool all); // after the kick: blocks computed this step (all: every block)
    void disturbBlocksOfContacts(); // after a contact search: both ends of every contact
    void updateQuietSkip();         // skipAutomata_, skipPairs_ from disturbed_
    template <class F> std::size_t forBlocks(std::size_t n, F&& body);
    double viscousWork_ = 0.0;
    double viscousPower_ = 0.0; // W absorbed by the viscosity in the last step
    double boundaryWork_ = 0.0;
    double lastDrivenPower_ = 0.0;
    double initialEnergy_ = 0.0;
    std::int64_t cappedCount_ = 0;
    std::string cappedWarning_;
    std::optional<Instability> instability_;
    std::vector<std::int32_t> driven_; // prescribed-velocity automata, built in initialise()
};

} // namespace mca

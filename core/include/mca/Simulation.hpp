// Simulation: one MCA run's state and its time step, as an ordered list of named stages.
//
// step() reads top to bottom as docs/formulation.md section 5: half-kick and drift, pair
// kinematics, pair response, forces, half-kick and boundary conditions. The stage list is composed
// by the SceneBuilder from what the scene needs: a stage a scene does not use is not in the list
// (the 1D chain has no shear, rotation, plasticity, fracture or contact stage). Each stage is
// timed.
//
// The stable time step (docs/formulation.md 5) is recomputed every `dtUpdateInterval` steps from
// the current largest tangent modulus K'; it shrinks at once and never grows by more than 5 % per
// update.
//
// Numerical trouble (a non-finite velocity, an automaton volume at or below zero, an energy
// blow-up) stops the run: step() then does nothing and instability() says where, when and what.
#pragma once

#include "mca/SceneDesc.hpp"
#include "mca/State.hpp"
#include "mca/laws/Contact.hpp"
#include "mca/laws/VolumeResponse.hpp"

#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace mca {

class StateArchive;

struct MaterialModel {
    std::string name;
    double density = 0.0; // rho0, kg/m^3
    double c0 = 0.0;      // bulk sound speed, m/s
    double shearModulus = 0.0;
    double yieldStress = 0.0;      // sigma_Y0, Pa
    double hardeningModulus = 0.0; // H, Pa
    double tensileStrength =
        0.0; // fracture thresholds (docs/formulation.md 3.2); 0 = criterion off
    double failureStrain = 0.0;
    double compressiveStrength = 0.0;
    VolumeResponse response;
    double shearSpeed() const { return std::sqrt(shearModulus / density); } // c_s, m/s
    // The normal stress of a contact at the strain eps = h/r0 of its own overlap: this material's
    // stress in uniaxial strain, f(eps) + 4G eps/3, compression only (docs/formulation.md 3.3
    // [CHOICE], docs/physics-notes.md); and its energy density W(eps) + 2G eps^2/3 (J/m^3), whose
    // derivative it is.
    double contactStress(double eps) const {
        return laws::uniaxialContactStress(response, shearModulus, eps);
    }
    double contactEnergy(double eps) const {
        return laws::uniaxialContactEnergy(response, shearModulus, eps);
    }
};

struct Instability {
    enum class Kind { NonFinite, VolumeCollapse, EnergyBlowUp, Runaway } kind;
    std::int64_t automaton = -1; // index of the automaton where it was found
    std::int64_t step = 0;
    double time = 0.0;    // s
    std::string quantity; // e.g. "velocity", "volumetric strain", "total energy"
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
    double kinetic = 0.0; // J (per unit thickness where 2D)
    double elastic = 0.0; // J, stored in pair cells: W(eps_v) and (s^2 + tau^2)/4G per side
    // J, also stored, but integrated along the path: the work of s on the -eps_v/3 part of a side's
    // strain and of tau over the arm's change (docs/physics-notes.md "Energy bookkeeping").
    double sidePath = 0.0;
    double viscous = 0.0;      // J dissipated by the artificial viscosity so far
    double plastic = 0.0;      // J dissipated by plasticity so far (2D)
    double fracture = 0.0;     // J released by pairs switching to unlinked (2D)
    double friction = 0.0;     // J done by the tangential (Coulomb) force of contacts (2D)
    double damping = 0.0;      // J removed at damped or absorbing edges (2D)
    double boundaryWork = 0.0; // J done on the system by prescribed-velocity automata so far
    double initial = 0.0;      // J, kinetic + elastic at t = 0
    double mechanical() const { return kinetic + elastic + sidePath; }
    double dissipated() const { return viscous + plastic + fracture + friction + damping; }
    // (E_mech + dissipated - E0 - W_b) / max(E0, |W_b|): 0 for a perfect integrator.
    double relativeError() const;
};
// The energy of the state per body (Automata::body), J: kinetic is Verlet's (as
// EnergyBalance::kinetic), elastic all that is stored (the volumes, the sides of linked pairs with
// their path shares and hourglass terms, and each side's half of a contact). Over the bodies they
// add up to EnergyBalance::kinetic and elastic + sidePath, to round-off.
struct BodyEnergies {
    std::vector<double> kinetic, elastic;
};
// Every category of the balance, saved into or loaded from a checkpoint (SimulationState.cpp).
void visitEnergyBalance(StateArchive& ar, EnergyBalance& e);

class Simulation {
public:
    using StageFn = void (Simulation::*)();
    struct Stage {
        const char* name;
        StageFn run;
        double seconds = 0.0; // accumulated wall time
    };

    struct Config {
        double referenceSize = 0.5e-3; // d0, m
        double timeStepFactor = 0.3;
        int dtUpdateInterval = 10;
        ViscosityDesc viscosity;
        double energyBlowUpFactor = 2.0; // stop when E_mech > factor * (E0 + W_b) + slack
        bool oneDimensional = true;      // the chain's 1D mode (docs/formulation.md 6.1)
        bool manyBody = true;            // 2D: the volumetric term of docs/formulation.md 2.3
        double periodicWidth = 0.0;      // 2D: period along x, m (0: not periodic)
        double friction = 0.1;           // Coulomb mu of unlinked pairs
        double contactSkin = 0.2;        // cell-list skin, in d0
        double edgeDampingRate = 9.3e6;  // damped edges: V_x *= exp(-rate dt) a step, 1/s
        double fadeRate = 9.3e6; // a broken pair's volume offset *= exp(-rate dt) a step, 1/s
        // Fraction of the lagged side mismatch R fed back into the split of docs/formulation.md 2.2
        // (1 = the full closed form; see docs/physics-notes.md for why the default is 0).
        double splitRelaxation = 0.0;
        double hourglass = 0.0;  // hourglass-control stiffness / K' (docs/physics-notes.md)
        bool plasticity = false; // 2D: the radial return (docs/formulation.md 3.1)
        bool fracture = false;   // 2D: the fracture criteria (docs/formulation.md 3.2)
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

    Simulation();
    ~Simulation();
    Simulation(const Simulation&) = delete;
    Simulation& operator=(const Simulation&) = delete;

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
    // 2D stages (docs/formulation.md 5, in order), one file each in core/src/step/. Each is one
    // pass over the pairs or over the automata: a pair pass writes only its pair's data, an
    // automaton pass gathers its pairs' results in pair order, so that any number of threads gives
    // the same bits.
    void stageHalfKickDrift2D();
    void stageContactSearch();
    void stagePairKinematics2D();
    void stageAutomatonVolume(); // eps_v, sigma_m, K' (and the hourglass fit)
    void stagePairTrialStress(); // trial s and tau (and the hourglass side forces)
    void stageAutomatonStress(); // homogenised deviator and the radial return
    void stagePairForces2D();    // return scaling, fracture, the pair forces
    void stageHalfKickBoundaries2D();

    // Homogenised deviatoric stress (dxx, dyy, dxy) and von Mises stress of every automaton from
    // the current pair forces (docs/formulation.md 3.1 step 1-3); the plasticity stage does this
    // itself.
    void homogeniseStress();
    // The von Mises stress of every automaton as its linked pairs transmit it now (what
    // homogeniseStress computes), without touching the state: what every output shows (frames,
    // automata.csv, the window). The step's own vonMises is its return's, which for an automaton
    // at a surface or a broken pair leaves out the geometric part (stageAutomatonStress).
    void vonMisesFromPairs(std::vector<double>& out) const;
    // Whether the step needs the homogenised deviator: the radial return, or the Drucker-Prager
    // fracture criterion (which reads the von Mises stress).
    bool needsDeviator() const;
    // Number of linked pairs switched to unlinked so far.
    std::int64_t brokenPairs() const { return brokenPairs_; }
    // The lattice pairs that broke in the last step, in increasing order (step/PairForces2D.cpp):
    // what a results file records without a scan of all pairs.
    const std::vector<std::int32_t>& brokenInStep() const;
    // Radial returns so far whose booked dissipation was negative beyond round-off, and the most
    // negative of them relative to Omega0 sigma_Y^2 / 2G (plastic dissipation >= 0 per automaton).
    std::int64_t negativeReturns() const { return negativeReturns_; }
    double mostNegativeReturn() const { return mostNegativeReturn_; }
    // Radial returns so far cut short (the rest deferred to the next step) because the whole
    // return would have booked a negative dissipation (stageAutomatonStress).
    std::int64_t deferredReturns() const { return deferredReturns_; }
    // Number of contact (non-lattice) pairs currently in the pair list.
    std::size_t contactPairs() const { return pairs.size() - latticePairs_; }
    void setLatticePairCount(std::size_t n) { latticePairs_ = n; }
    // Takes each lattice pair's reference length from the built positions, r0 = |R_j - R_i|
    // computed exactly as the step computes it, with q0 = r0/2 on each side (periodic centres first
    // put inside the period): the lattice then starts exactly unstrained, not with strains of
    // round-off size against r0 = d, and an automaton no wave has reached feels exactly zero force,
    // so that the quiet skip (Config::skipQuiet) can leave it out. Call initialise() after it. The
    // builders call it for solver.exact_reference (off by default: it changes the bits of every
    // run, and Table 1 was computed without it).
    void takeLatticeReference();

    // Called once after the state is built: forces at t = 0, first dt, initial energy.
    void initialise();
    void step();

    double time() const { return time_; }
    std::int64_t steps() const { return steps_; }
    double dt() const { return dt_; }
    bool stopped() const { return instability_.has_value(); }
    const std::optional<Instability>& instability() const { return instability_; }

    // Kinetic and elastic energy now, with the running dissipation and boundary work. On the
    // solver's threads, with the step's block scratch: like step(), not to be called from two
    // threads at once on one Simulation. With `bodies`, the same pass also splits the kinetic and
    // the stored energy per body (indexed by Automata::body).
    EnergyBalance energy(BodyEnergies* bodies = nullptr) const;
    // Number of automata that have entered the capped branch of the shock adiabat at least once.
    std::int64_t cappedAutomata() const { return cappedCount_; }
    // The first capped-branch entry as a message ("" while none), for the one warning of a run.
    const std::string& cappedWarning() const { return cappedWarning_; }

    // A 64-bit FNV-1a hash of the bits of the evolving state (positions, velocities, rotations,
    // strains, pair forces and states, contacts, time): equal hashes mean the same trajectory, bit
    // for bit (the determinism check across thread counts and optimisations). -0 counts as +0.
    // The energy bookkeeping sums are not part of it (they never feed back into the motion).
    std::uint64_t stateHash() const;

    // Every field of the evolving state (what the next step reads), saved into or loaded from a
    // checkpoint by the same list (core/src/SimulationState.cpp). Load it over a simulation built
    // afresh from the same scene: the result steps on exactly as the saved one would have.
    void visitState(StateArchive& ar);

    // Automata the quiet skip leaves out of the next step (Config::skipQuiet), 0 once every block
    // has been disturbed.
    std::size_t automataLeftOut() const;

private:
    struct Work; // the step's own state: contact search, quiet skip, incidence lists, block sums
                 // (core/src/step/Work.hpp)

    // Time stepping (step/TimeStep.cpp).
    void updateTimeStep();
    void updateTimeStep2D();
    void endStep(bool finite); // the bookkeeping every step ends with; non-finite, blow-up
    void stop(Instability::Kind kind, std::int64_t automaton, std::string quantity, double value,
              double at);
    // Marks automaton id as having entered the capped branch; the first one makes the warning.
    void noteCapped(std::size_t id, double eps, double kMax);

    // Energy bookkeeping (step/Energy.cpp).
    void checkEnergy(); // the blow-up check of the total energy, every dtUpdateInterval steps
    double drivenPower() const; // power done on the system by the driven automata, W
    // energy(), with Verlet's kinetic term dt^2/8 sum F^2/m (+ torques) and sum m c0^2, J.
    EnergyBalance energyParts(double& verlet, double& scale, BodyEnergies* bodies = nullptr) const;
    // Strain energy of the hourglass control in pair k's sides i and j, (S q0/2) hg^2/(h K'), J.
    void hourglassSideEnergies(std::size_t k, double& i, double& j) const;
    double contactHalfEnergy(std::size_t k,
                             std::int32_t id) const; // side id's half of contact k, J

    // 2D set-up (step/Initialise2D.cpp, step/Incidence.cpp).
    void initialise2D();
    void sumPairVolumes();
    void reserveScratch();        // the step's scratch, sized once
    void buildIncidence();        // the lattice lists and the contact lists
    void buildContactIncidence(); // the contact lists alone, after a contact search

    // Parts of the 2D stages (their files in step/).
    void rebuildContacts(); // ContactSearch.cpp: the list from the found contacts
    bool contactGridUnusable(double spanCells); // ContactSearch.cpp: stops a runaway or a NaN
    double returnDissipation(std::size_t k, double M,
                             const double* shift) const; // AutomatonStress.cpp
    void noteBrokenPairs(std::size_t block); // PairForces2D.cpp: the automaton side of broken pairs

    // Quiet automata (Config::skipQuiet; step/QuietSkip.cpp).
    bool atReference(std::size_t id) const; // automaton id and its pairs exactly as built
    void noteDisturbed(bool all);   // after the kick: blocks computed this step (all: every block)
    void disturbBlocksOfContacts(); // after a contact search: both ends of every contact

    double time_ = 0.0;
    double dt_ = 0.0;
    double dtStable_ = 0.0;
    std::int64_t steps_ = 0;
    double maxCompressionRate_ = 0.0; // max |eps_rate| over compressing cells in the last step
    double stiffestAtUpdate_ = 0.0;   // max K'/rho over compressed automata at the last dt update
    double stiffest1D_ = 0.0;         // the chain's max K'/rho over its cells at the last dt update
    std::int64_t brokenPairs_ = 0;
    std::size_t latticePairs_ = 0;
    std::int64_t negativeReturns_ = 0;
    double mostNegativeReturn_ = 0.0;
    std::int64_t deferredReturns_ = 0;
    // The running sums of the energy balance (its dissipation, boundary work and initial energy;
    // energy() adds the kinetic and elastic energy of the state), J.
    EnergyBalance ledger_;
    double viscousPower_ = 0.0;    // W absorbed by the viscosity and the slip dashpot, last step
    double lastDrivenPower_ = 0.0; // W done by the driven automata at the end of the last step
    std::int64_t cappedCount_ = 0;
    std::string cappedWarning_;
    std::optional<Instability> instability_;
    std::vector<std::int32_t> driven_; // prescribed-velocity automata, built in initialise()
    std::unique_ptr<Work> work_;
};

} // namespace mca

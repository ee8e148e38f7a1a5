// ChainProbe: what the 1D chain measures from its own simulated field
// (docs/formulation.md 6.1-6.2).
//
// During the run it records the stress at the driven end (the cell between the piston and its
// neighbour, positive in compression) and the arrival time of the first wave at each automaton
// (the time its velocity first reaches u/2, interpolated between steps). analyse() then measures:
// - wave_speed: least-squares slope of reference position against arrival time over the middle
//   three fifths of the chain (Lagrangian: the speed into the material at rest);
// - first_plateau_stress: the mean driven-end stress over [0.3 T1, T1], T1 = (N-1) d / wave_speed,
//   which lies before any reflection can return;
// - the staircase: each jump is found where the stress crosses P_n + (P_n - P_(n-1))/2 (the
//   midpoint for a linear chain), each later plateau level is the mean over the middle half of the
//   previous stair's duration after its jump; each jump time is then refined to the time of the
//   ideal step with the same area (robust to ringing); the stair durations are the times between
//   successive reflection jumps (the first stair, which starts with the piston's start-up
//   transient, is measured by its level only).
#pragma once

#include "mca/Simulation.hpp"

#include <cstdint>
#include <vector>

namespace mca {

struct ChainMeasures {
    double waveSpeed = 0.0;           // m/s (NaN when too few automata were reached)
    double firstPlateauStress = 0.0;  // Pa, positive in compression (NaN if the run was too short)
    double stairPeriod = 0.0;         // s, time between the first two reflection jumps (NaN if none)
    std::vector<double> stairLevels;  // Pa, plateau levels, first plateau first
    std::vector<double> jumpTimes;    // s, the return of each reflection to the driven end
    std::vector<double> stairDurations; // s, between successive reflection jumps
    int arrivals = 0;                 // automata the first wave reached
};

class ChainProbe {
public:
    ChainProbe(const Simulation& sim, double drivenVelocity, double referenceSize,
               std::int64_t expectedSteps);

    // Call after every step.
    void record(const Simulation& sim);
    ChainMeasures analyse() const;
    // The records so far and the wave's front, for a checkpoint (StateArchive.hpp).
    void visitState(StateArchive& ar);

    // Stress in the cell next to the piston, Pa, positive in compression.
    static double drivenEndStress(const Simulation& sim) { return -sim.pairs.sigma.front(); }

    const std::vector<double>& times() const { return t_; }
    const std::vector<double>& stresses() const { return s_; }
    const std::vector<double>& arrivalTimes() const { return arrival_; }

private:
    double u_, d_;
    std::int64_t stride_ = 1;
    std::vector<double> t_, s_;
    std::vector<double> arrival_; // per automaton, NaN until reached
    std::size_t next_ = 1;        // next automaton waiting for the wave
    double prevV_ = 0.0;          // its velocity at the previous step
    double prevT_ = 0.0;
};

} // namespace mca

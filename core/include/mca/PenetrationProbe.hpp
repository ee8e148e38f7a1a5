// PenetrationProbe: what the rod-plate scene measures (docs/validation.md 5), with one definition
// each, used by the history, the summary, the benchmarks and the GUI alike (docs/results.md).
//
// - Rod fragment: the largest set of rod automata connected through linked pairs (union-find over
//   the rod's linked pairs); eroded and broken-off pieces are not part of it.
// - Rod velocity U: the mass-weighted mean velocity of that fragment along the rod axis, positive
//   towards the target (the axis is the initial direction of flight).
// - Rod length l: the fragment's extent along the axis, max - min of the centres' axial
//   coordinates plus one automaton diameter (so that the intact rod measures its nominal length).
// - Penetration depth: how far the fragment's nose (centre + d/2 along the axis) is below the first
//   plate's top face, measured along the axis; 0 before contact.
// - Lateral deflection of the axis: the fragment's automata are binned along the axis (bins of 2
// d);
//   the deflection is the spread (max - min) of the bins' mass-weighted lateral centroids, bins of
//   fewer than 4 automata ignored; the summary keeps its maximum over the run, and over the time
//   the nose is still within the plates (depth <= top - bottom face), when the bending is the
//   plate's doing rather than the exit's.
// - Lips: the plate material still connected to a plate's largest linked fragment that rose above
//   the first plate's top face (entry lip) or sank below the last plate's bottom face (exit lip),
//   measured at the disc's edge: the greatest such height at the end of the run.
// - Perforated: at the end the fragment's tail (its rearmost disc edge) is below the last plate's
//   bottom face, or its nose is and it still moves at more than 1 % of U0.
#pragma once

#include "mca/SceneDesc.hpp"
#include "mca/Simulation.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace mca {

struct RodState {
    double velocity = 0.0;    // U, m/s
    double length = 0.0;      // l, m
    double depth = 0.0;       // m
    double deflection = 0.0;  // m
    std::size_t automata = 0; // in the fragment
    double tailY = -1e300;    // the highest disc edge of the fragment (y), m
};

struct PenetrationMeasures {
    double initialVelocity = 0.0, initialLength = 0.0;
    RodState final;
    double velocityDropRatio = 0.0; // (U0 - U)/U0
    double lengthLossRatio = 0.0;   // (l0 - l)/l0
    bool perforated = false;
    double plateVelocity = 0.0; // the plates' mean velocity along the rod's axis, m/s
    double maxLateralDeflection = 0.0;
    double maxLateralDeflectionInPlate = 0.0;
    double entryLipHeight = 0.0, exitLipHeight = 0.0;
};

class PenetrationProbe {
public:
    PenetrationProbe(const SceneDesc& scene, const Simulation& sim);

    RodState rodState(const Simulation& sim);
    // Updates the running maximum of the deflection; call at every output step (`r`: the
    // rodState() of the state now, where the caller has it).
    void record(const Simulation& sim);
    void record(const RodState& r);
    PenetrationMeasures finish(const Simulation& sim);
    // The run's outcome once it is decided, in the frame of the plates (a free plate is pushed
    // along: a 40 mm plate that stops the shipped rod moves off at about a quarter of its
    // speed): "perforated" (the fragment wholly below the last plate's back face, moved with the
    // plate's mean displacement) or "stopped" (slower than the plates by less than kAtRest of the
    // impact speed); else empty.
    std::string outcome(const Simulation& sim);
    static constexpr double kAtRest = 0.01;
    // The running maxima, for a checkpoint (StateArchive.hpp).
    void visitState(StateArchive& ar);

    std::uint16_t rodBody() const { return rodBody_; }
    double topFace() const { return top_; }
    double bottomFace() const { return bottom_; }

private:
    // Largest linked fragment of body `b`: marks members in `member_` (1) and returns the count.
    // Only member_[memberBegin_, memberEnd_) can be 1.
    std::size_t largestFragment(const Simulation& sim, std::uint16_t b);
    // A body's automata (their index range: a body is built as one block of automata) and its
    // lattice pairs (a contact is never linked), found at its first use: a history row then walks
    // the rod's and not the whole state.
    struct BodySpan {
        bool found = false;
        std::size_t begin = 0, end = 0;
        std::vector<std::int32_t> pairs;
    };
    const BodySpan& span(const Simulation& sim, std::uint16_t b);
    // The plates' mean velocity along the axis and the last plate's mean displacement along y.
    struct PlateMotion {
        double velocity = 0.0, shift = 0.0;
    };
    PlateMotion plateMotion(const Simulation& sim) const;
    bool through(const RodState& r, const PlateMotion& p) const {
        return r.tailY < bottom_ + p.shift;
    }

    double d_, ax_, ay_; // automaton size; axis direction towards the target
    double u0_, l0_;
    double top_ = 0.0, bottom_ = 0.0;
    double lastPlateY0_ = 0.0; // the last plate's mean y at the start
    std::uint16_t rodBody_ = 0;
    std::size_t plates_ = 0;
    double maxDeflection_ = 0.0, maxDeflectionInPlate_ = 0.0;
    std::vector<std::int32_t> parent_, count_;
    std::vector<std::uint8_t> member_;
    std::size_t memberBegin_ = 0, memberEnd_ = 0;
    std::vector<BodySpan> spans_;
    std::vector<double> binMass_, binLat_;
    std::vector<int> binCount_;
};

} // namespace mca

// PenetrationProbe: rod velocity, length, depth, deflection, lips and perforation.
#include "mca/PenetrationProbe.hpp"

#include "mca/StateArchive.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mca {

namespace {

std::int32_t findRoot(std::vector<std::int32_t>& parent, std::int32_t k) {
    while (parent[k] != k) {
        parent[k] = parent[parent[k]];
        k = parent[k];
    }
    return k;
}
} // namespace

PenetrationProbe::PenetrationProbe(const SceneDesc& scene, const Simulation& sim)
    : d_(scene.solver.automatonSize) {
    const PenetrationDesc& p = scene.penetration;
    const double alpha = p.rod.obliquity * std::numbers::pi / 180.0;
    ax_ = std::sin(alpha);
    ay_ = -std::cos(alpha);
    u0_ = p.rod.velocity;
    plates_ = p.plates.size();
    rodBody_ = static_cast<std::uint16_t>(plates_);
    top_ = 0.0;
    double y = 0.0;
    for (std::size_t k = 0; k < p.plates.size(); ++k) {
        if (k > 0) y -= p.plates[k].gap;
        y -= p.plates[k].thickness;
    }
    bottom_ = y;
    parent_.resize(sim.automata.size());
    member_.resize(sim.automata.size());
    l0_ = rodState(sim).length;
    lastPlateY0_ = plateMotion(sim).shift;
}

PenetrationProbe::PlateMotion PenetrationProbe::plateMotion(const Simulation& sim) const {
    const auto& a = sim.automata;
    const auto last = static_cast<std::uint16_t>(plates_ - 1);
    double mass = 0.0, momentum = 0.0, lastMass = 0.0, lastY = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        if (a.body[k] >= rodBody_) continue;
        mass += a.mass[k];
        momentum += a.mass[k] * (a.vx[k] * ax_ + a.vy[k] * ay_);
        if (a.body[k] != last) continue;
        lastMass += a.mass[k];
        lastY += a.mass[k] * a.y[k];
    }
    return {mass > 0.0 ? momentum / mass : 0.0,
            (lastMass > 0.0 ? lastY / lastMass : 0.0) - lastPlateY0_};
}

const PenetrationProbe::BodySpan& PenetrationProbe::span(const Simulation& sim, std::uint16_t b) {
    if (spans_.size() <= b) spans_.resize(b + 1u);
    BodySpan& s = spans_[b];
    if (s.found) return s;
    s.found = true;
    const auto& a = sim.automata;
    const auto& p = sim.pairs;
    s.begin = a.size();
    for (std::size_t k = 0; k < a.size(); ++k) {
        if (a.body[k] != b) continue;
        s.begin = std::min(s.begin, k);
        s.end = k + 1;
    }
    if (s.end == 0) s.begin = 0;
    const std::size_t lattice = p.size() - sim.contactPairs();
    for (std::size_t k = 0; k < lattice; ++k)
        if (a.body[p.i[k]] == b && a.body[p.j[k]] == b)
            s.pairs.push_back(static_cast<std::int32_t>(k));
    return s;
}

std::size_t PenetrationProbe::largestFragment(const Simulation& sim, std::uint16_t b) {
    const auto& a = sim.automata;
    const auto& p = sim.pairs;
    const BodySpan& s = span(sim, b);
    std::fill(member_.begin() + static_cast<std::ptrdiff_t>(memberBegin_),
              member_.begin() + static_cast<std::ptrdiff_t>(memberEnd_), 0);
    memberBegin_ = s.begin;
    memberEnd_ = s.end;
    for (std::size_t k = s.begin; k < s.end; ++k) parent_[k] = static_cast<std::int32_t>(k);
    for (const std::int32_t q : s.pairs) {
        if (p.state[q] != PairState::Linked) continue;
        const std::int32_t ri = findRoot(parent_, p.i[q]), rj = findRoot(parent_, p.j[q]);
        if (ri != rj) parent_[std::max(ri, rj)] = std::min(ri, rj);
    }
    // Members per root, in scratch kept between calls (the decision looks every microsecond).
    std::vector<std::int32_t>& count = count_;
    count.resize(a.size());
    std::fill(count.begin() + static_cast<std::ptrdiff_t>(s.begin),
              count.begin() + static_cast<std::ptrdiff_t>(s.end), 0);
    std::int32_t best = -1;
    for (std::size_t k = s.begin; k < s.end; ++k) {
        if (a.body[k] != b) continue;
        const std::int32_t r = findRoot(parent_, static_cast<std::int32_t>(k));
        if (++count[r] > (best < 0 ? 0 : count[best])) best = r;
    }
    std::size_t members = 0;
    for (std::size_t k = s.begin; k < s.end; ++k) {
        member_[k] =
            a.body[k] == b && best >= 0 && findRoot(parent_, static_cast<std::int32_t>(k)) == best;
        members += member_[k];
    }
    return members;
}

RodState PenetrationProbe::rodState(const Simulation& sim) {
    RodState s;
    s.automata = largestFragment(sim, rodBody_);
    if (s.automata == 0) return s;
    const auto& a = sim.automata;
    double mass = 0.0, momentum = 0.0, amin = 1e300, amax = -1e300;
    for (std::size_t k = memberBegin_; k < memberEnd_; ++k) {
        if (!member_[k]) continue;
        mass += a.mass[k];
        momentum += a.mass[k] * (a.vx[k] * ax_ + a.vy[k] * ay_);
        const double axial = a.x[k] * ax_ + a.y[k] * ay_;
        amin = std::min(amin, axial);
        amax = std::max(amax, axial);
        s.tailY = std::max(s.tailY, a.y[k] + 0.5 * d_);
    }
    s.velocity = momentum / mass;
    s.length = amax - amin + d_;
    // The first plate's top face passes through the origin; along the axis it is at 0.
    s.depth = std::max(0.0, amax + 0.5 * d_);
    // Lateral centroids of axial bins of 2 d.
    const auto bins = static_cast<std::size_t>(std::ceil(s.length / (2.0 * d_))) + 1;
    binMass_.assign(bins, 0.0);
    binLat_.assign(bins, 0.0);
    binCount_.assign(bins, 0);
    for (std::size_t k = memberBegin_; k < memberEnd_; ++k) {
        if (!member_[k]) continue;
        const double axial = a.x[k] * ax_ + a.y[k] * ay_;
        const double lateral = a.x[k] * -ay_ + a.y[k] * ax_;
        const auto b = std::min(bins - 1, static_cast<std::size_t>((axial - amin) / (2.0 * d_)));
        binMass_[b] += a.mass[k];
        binLat_[b] += a.mass[k] * lateral;
        ++binCount_[b];
    }
    double lo = 1e300, hi = -1e300;
    for (std::size_t b = 0; b < bins; ++b) {
        if (binCount_[b] < 4) continue;
        const double c = binLat_[b] / binMass_[b];
        lo = std::min(lo, c);
        hi = std::max(hi, c);
    }
    s.deflection = hi > lo ? hi - lo : 0.0;
    return s;
}

std::string PenetrationProbe::outcome(const Simulation& sim) {
    const RodState r = rodState(sim);
    if (r.automata == 0) return {};
    const PlateMotion plates = plateMotion(sim);
    if (through(r, plates)) return "perforated";
    if (r.velocity - plates.velocity < kAtRest * u0_) return "stopped";
    return {};
}

void PenetrationProbe::record(const Simulation& sim) {
    record(rodState(sim));
}

void PenetrationProbe::record(const RodState& r) {
    maxDeflection_ = std::max(maxDeflection_, r.deflection);
    if (r.depth <= top_ - bottom_)
        maxDeflectionInPlate_ = std::max(maxDeflectionInPlate_, r.deflection);
}

PenetrationMeasures PenetrationProbe::finish(const Simulation& sim) {
    PenetrationMeasures m;
    m.initialVelocity = u0_;
    m.initialLength = l0_;
    m.final = rodState(sim);
    maxDeflection_ = std::max(maxDeflection_, m.final.deflection);
    m.maxLateralDeflection = maxDeflection_;
    m.maxLateralDeflectionInPlate = maxDeflectionInPlate_;
    m.velocityDropRatio = (u0_ - m.final.velocity) / u0_;
    m.lengthLossRatio = (l0_ - m.final.length) / l0_;
    // Perforation: rearmost disc edge of the fragment below the last plate's bottom face, or the
    // nose below it while still moving.
    const auto& a = sim.automata;
    double noseY = 1e300;
    for (std::size_t k = memberBegin_; k < memberEnd_; ++k)
        if (member_[k]) noseY = std::min(noseY, a.y[k] - 0.5 * d_);
    const PlateMotion plates = plateMotion(sim);
    m.plateVelocity = plates.velocity;
    m.perforated =
        m.final.automata > 0 &&
        (through(m.final, plates) ||
         (noseY < bottom_ + plates.shift && m.final.velocity - plates.velocity > kAtRest * u0_));
    // Lips of the first and the last plate, from their largest linked fragments.
    largestFragment(sim, 0);
    for (std::size_t k = memberBegin_; k < memberEnd_; ++k)
        if (member_[k]) m.entryLipHeight = std::max(m.entryLipHeight, a.y[k] + 0.5 * d_ - top_);
    largestFragment(sim, static_cast<std::uint16_t>(plates_ - 1));
    for (std::size_t k = memberBegin_; k < memberEnd_; ++k)
        if (member_[k]) m.exitLipHeight = std::max(m.exitLipHeight, bottom_ - (a.y[k] - 0.5 * d_));
    return m;
}

} // namespace mca

namespace mca {

void PenetrationProbe::visitState(StateArchive& ar) {
    ar("max_deflection", maxDeflection_);
    ar("max_deflection_in_plate", maxDeflectionInPlate_);
}

} // namespace mca

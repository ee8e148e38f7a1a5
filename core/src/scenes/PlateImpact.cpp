// PlateImpact: a flyer plate striking a target plate in uniaxial strain (docs/formulation.md 6.8)
// as a scene kind: its section, its builder (one periodic strip, the flyer's lattice continuing the
// target's), and what a VISAR on the target's free face would record: the free-surface velocity
// history, the HEL from its elastic precursor, the peak and the spall pull-back.
#include "Lattice2D.hpp"
#include "SceneKinds.hpp"

#include "mca/StateArchive.hpp"
#include "mca/laws/Fracture.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace mca {

namespace {

using namespace schema;
using namespace lattice;
using P = PlateImpactDesc;
using Plate = ImpactPlateDesc;

constexpr Range kSize{1e-6, 10.0, false, false, "m"};

constexpr std::array<Field<Plate>, 2> kPlateFields{{
    number<&Plate::thickness>("thickness", kSize, Presence::Required,
                              "Thickness of the plate (along y, the impact direction)."),
    material<&Plate::material>("material", "Material of the plate."),
}};

constexpr std::array<Field<P>, 5> kPlateImpactFields{{
    number<&P::width>("width", kSize, Presence::Required,
                      "Width of the strip (x), periodic: uniaxial strain."),
    number<&P::velocity>("velocity", {0.0, 1e4, false, false, "m/s"}, Presence::Required,
                         "Impact speed of the flyer."),
    object<&P::flyer, kPlateFields>("flyer", "The flyer plate, above the target, moving down.",
                                    "an object with thickness and material"),
    object<&P::target, kPlateFields>("target", "The target plate; its lower face is free.",
                                     "an object with thickness and material"),
    number<&P::orientation>("orientation", {-180.0, 180.0, false, false, "degrees"},
                            Presence::Optional,
                            "Rotation of both lattices: 0 puts close-packed rows along the faces, "
                            "30 across them."),
}};

void read(const Reader& r, const Json& obj, SceneDesc& s) {
    r.readObject<P>(obj, "plate_impact", kPlateImpactFields, s.plateImpact, s);
    const double o = s.plateImpact.orientation;
    // The strip is periodic along x: only the two orientations whose lattice repeats along x.
    if (o != 0.0 && o != 30.0)
        r.fail("plate_impact.orientation",
               "plate_impact.orientation = " + shown(obj.at("orientation")) +
                   ": allowed values: 0, 30 (degrees; the strip is "
                   "periodic along x)");
}

void check(const Reader& r, const SceneDesc& s) {
    atLeastTwoAutomata(r, s, "plate_impact.width", s.plateImpact.width);
    atLeastTwoAutomata(r, s, "plate_impact.flyer.thickness", s.plateImpact.flyer.thickness);
    atLeastTwoAutomata(r, s, "plate_impact.target.thickness", s.plateImpact.target.thickness);
}

Json write(const SceneDesc& s) {
    return writeObject<P>(kPlateImpactFields, s.plateImpact);
}

// The flyer starts this far above the target (in d), so that the plates do not start in contact
// by round-off; the impact is at gap / velocity.
constexpr double kGap = 0.1;
// Automata within this distance of the target's lower face (in d) are its free surface: one row at
// 0 degrees, the zigzag row at 30 (centres 0.5 d apart in y), never the next row.
constexpr double kSurfaceLayer = 0.55;

void build(const SceneDesc& scene, Simulation& sim) {
    const PlateImpactDesc& c = scene.plateImpact;
    const double d = scene.solver.automatonSize;
    setConfig(scene, sim);
    sim.materials.clear();
    // One lattice for both plates, so that the flyer's rows continue the target's across the
    // impact face: a disc wholly below y = target thickness is the target's, the rest the flyer's.
    std::vector<Point> pts;
    const double period =
        fillPeriodic(pts, c.width, c.target.thickness + c.flyer.thickness, d, c.orientation);
    sim.config.periodicWidth = period;
    std::vector<Point> target, flyer;
    const double face = c.target.thickness + 1e-9 * d;
    for (const Point& q : pts) (q.y + 0.5 * d <= face ? target : flyer).push_back(q);
    if (target.size() < 4 || flyer.size() < 4)
        throw std::invalid_argument("plate_impact: the target (" + std::to_string(target.size()) +
                                    ") or the flyer (" + std::to_string(flyer.size()) +
                                    " automata) is too thin for solver.automaton_size = " +
                                    std::to_string(d) + " m; allowed: at least 2 rows of 2 each");
    for (Point& q : flyer) q.y += kGap * d;
    const std::uint16_t targetMat = materialIndex(scene, sim, c.target.material);
    const std::uint16_t flyerMat = materialIndex(scene, sim, c.flyer.material);
    addBody(sim, target, targetMat, 0, d, period);
    const BodyRange f = addBody(sim, flyer, flyerMat, 1, d, period);
    sim.bodyNames = {"target", "flyer"};
    for (std::size_t k = f.first; k < f.first + f.count; ++k) sim.automata.vy[k] = -c.velocity;
    finishPairs(sim, d, scene.solver.exactReference);
    finishBuild(scene, sim, true);
}

// The free-surface velocity u_fs (the mean downward velocity of the target's lower row) every step,
// and from its history the measures of a VISAR record (docs/formulation.md 6.8).
class Recorder : public SceneRecorder {
public:
    Recorder(const SceneDesc& scene, const Simulation& sim, std::int64_t expectedSteps) {
        const Automata& a = sim.automata;
        const double d = scene.solver.automatonSize;
        double ymin = 1e300, ymax = -1e300;
        for (std::size_t k = 0; k < a.size(); ++k)
            if (a.body[k] == 0) {
                ymin = std::min(ymin, a.y[k]);
                ymax = std::max(ymax, a.y[k]);
            }
        for (std::size_t k = 0; k < a.size(); ++k)
            if (a.body[k] == 0 && a.y[k] < ymin + kSurfaceLayer * d) surface_.push_back(k);
        faceY_ = ymin - 0.5 * d;
        d_ = d;
        targetThickness_ = ymax - ymin + d;
        const MaterialDesc& m = scene.material(scene.plateImpact.target.material);
        rho0_ = m.density;
        c0_ = m.c0;
        cl_ = std::sqrt((m.bulkModulus() + 4.0 * m.shearModulus / 3.0) / m.density);
        // What the summary sets its measures beside: the HEL of docs/formulation.md 6.4 and the
        // spall strength the target's pair criterion amounts to (laws::uniaxialSpallStrength).
        helClosedForm_ =
            m.yieldStress * (m.bulkModulus() + 4.0 * m.shearModulus / 3.0) / (2.0 * m.shearModulus);
        const double pairAngle = scene.plateImpact.orientation == 0.0 ? kPi / 6.0 : 0.0;
        declaredSpall_ = laws::uniaxialSpallStrength(m.tensileStrength, m.bulkModulus(),
                                                     m.shearModulus, m.yieldStress, pairAngle);
        if (expectedSteps > 0) {
            t_.reserve(static_cast<std::size_t>(expectedSteps) + 1);
            u_.reserve(static_cast<std::size_t>(expectedSteps) + 1);
        }
    }
    std::vector<SeriesColumn> columns() const override {
        return {{"free_surface_velocity_m_s"}, {"broken_pairs", SeriesColumn::Format::Count}};
    }
    double freeSurfaceVelocity(const Simulation& sim) const {
        double v = 0.0;
        for (std::size_t k : surface_) v -= sim.automata.vy[k];
        return surface_.empty() ? 0.0 : v / static_cast<double>(surface_.size());
    }
    void sample(const Simulation& sim, const BodyEnergies&, std::vector<double>& v) override {
        v.push_back(freeSurfaceVelocity(sim));
        v.push_back(static_cast<double>(sim.brokenPairs()));
    }
    void everyStep(const Simulation& sim) override {
        t_.push_back(sim.time());
        u_.push_back(freeSurfaceVelocity(sim));
    }
    void summarize(nlohmann::json& s, const Simulation& sim) override;
    void visitState(StateArchive& ar) override {
        ar("free_surface_time", t_);
        ar("free_surface_velocity", u_);
    }

private:
    double precursorVelocity(double umax) const;

    std::vector<std::size_t> surface_;
    double helClosedForm_ = 0.0, declaredSpall_ = 0.0;
    double d_ = 0.0, faceY_ = 0.0, targetThickness_ = 0.0, rho0_ = 0.0, c0_ = 0.0, cl_ = 0.0;
    std::vector<double> t_, u_; // every step
};

constexpr double kArrival = 0.02; // of the peak: the record's first arrival

// u_HEL, the free-surface velocity at the knee between the elastic precursor and the plastic wave:
// on the record's rise (from its first arrival to kPlasticRise of the peak) the slope du/dt, over
// windows of kWindow d / c_L, has two maxima (the two fronts); the knee is the least slope between
// the first two that reach kFront of the largest. 0 when the rise has one front (no precursor
// apart: below the HEL, or the two waves merged).
double Recorder::precursorVelocity(double umax) const {
    constexpr double kPlasticRise = 0.9; // of the peak
    constexpr double kWindow = 2.0;      // in d / c_L
    constexpr double kFront = 0.05;      // of the largest slope
    const std::size_t n = u_.size();
    if (n < 3 || umax <= 0.0) return 0.0;
    std::size_t first = 0;
    while (first < n && u_[first] < kArrival * umax) ++first;
    std::size_t rise = first;
    while (rise < n && u_[rise] < kPlasticRise * umax) ++rise;
    if (rise >= n || rise <= first) return 0.0;
    const double tau = kWindow * d_ / cl_;
    auto at = [&](double t) { // u(t), linear between steps
        const auto k = std::upper_bound(t_.begin(), t_.end(), t) - t_.begin();
        if (k == 0) return u_.front();
        if (static_cast<std::size_t>(k) >= n) return u_.back();
        const double w = (t - t_[k - 1]) / (t_[k] - t_[k - 1]);
        return u_[k - 1] + w * (u_[k] - u_[k - 1]);
    };
    std::vector<double> times, slope;
    for (double t = t_[first]; t <= t_[rise]; t += 0.25 * tau) {
        times.push_back(t);
        slope.push_back((at(t + 0.5 * tau) - at(t - 0.5 * tau)) / tau);
    }
    const double top = *std::max_element(slope.begin(), slope.end());
    std::vector<std::size_t> peaks; // local maxima of the slope that are fronts
    for (std::size_t k = 1; k + 1 < slope.size(); ++k)
        if (slope[k] >= slope[k - 1] && slope[k] > slope[k + 1] && slope[k] >= kFront * top)
            peaks.push_back(k);
    if (peaks.size() < 2) return 0.0;
    const auto knee = std::min_element(slope.begin() + static_cast<std::ptrdiff_t>(peaks[0]),
                                       slope.begin() + static_cast<std::ptrdiff_t>(peaks[1])) -
                      slope.begin();
    return at(times[static_cast<std::size_t>(knee)]);
}

// The measures of the free-surface record (docs/formulation.md 6.8):
// - the peak u_max;
// - the pull-back Delta u_fs = u_max - u_min, u_min the first minimum after the peak that the
//   record climbs back from by at least kRebound of the drop (the spall signal); without one,
//   the lowest velocity after the peak; spall_strength = 0.5 rho0 c0 Delta u_fs (the acoustic
//   estimate, target material);
// - the HEL from the elastic precursor, hel = 0.5 rho0 c_L u_HEL (precursorVelocity).
void Recorder::summarize(nlohmann::json& s, const Simulation& sim) {
    constexpr double kRebound = 0.05; // of the drop: the spall signal's recompression
    const std::size_t n = u_.size();
    std::size_t peak = 0;
    for (std::size_t k = 0; k < n; ++k)
        if (u_[k] > u_[peak]) peak = k;
    const double umax = n ? u_[peak] : 0.0;
    double umin = umax;
    bool rebound = false;
    for (std::size_t k = peak; k < n && !rebound; ++k) {
        umin = std::min(umin, u_[k]);
        rebound = u_[k] > umin + kRebound * (umax - umin) && umax - umin > kArrival * umax;
    }
    const double hel = 0.5 * rho0_ * cl_ * precursorVelocity(umax);
    // Where the target spalled: the median depth below its free face of its broken pairs'
    // midpoints.
    std::vector<double> depths;
    const Automata& a = sim.automata;
    const Pairs& p = sim.pairs;
    for (std::size_t k = 0; k < p.size(); ++k)
        if (p.state[k] == PairState::Unlinked && a.body[p.i[k]] == 0 && a.body[p.j[k]] == 0)
            depths.push_back(0.5 * (a.y0[p.i[k]] + a.y0[p.j[k]]) - faceY_);
    std::sort(depths.begin(), depths.end());
    s["free_surface_velocity_peak"] = umax;
    s["pullback_velocity"] = umax - umin;
    s["spall_signal"] = rebound;
    s["spall_strength"] = 0.5 * rho0_ * c0_ * (umax - umin);
    s["hel"] = hel;
    s["hel_closed_form"] = helClosedForm_;
    s["declared_spall_strength"] = declaredSpall_;
    s["spalled"] = !depths.empty();
    s["spall_plane_depth"] = depths.empty() ? 0.0 : depths[depths.size() / 2];
    s["target_thickness"] = targetThickness_;
    s["broken_pairs"] = sim.brokenPairs();
}

std::unique_ptr<SceneRecorder> makeRecorder(const SceneDesc& scene, const Simulation& sim,
                                            std::int64_t expectedSteps) {
    return std::make_unique<Recorder>(scene, sim, expectedSteps);
}

SceneCost estimate(const SceneDesc& s) {
    const PlateImpactDesc& c = s.plateImpact;
    const double automata =
        c.width * (c.flyer.thickness + c.target.thickness) * latticeDensity(s.solver.automatonSize);
    return {automata, 3.0 * automata};
}

void describePlateImpact(std::vector<SchemaField>& out) {
    describe<P>(kPlateImpactFields, "plate_impact", out);
    describe<Plate>(kPlateFields, "plate_impact.flyer", out);
    describe<Plate>(kPlateFields, "plate_impact.target", out);
}

} // namespace

const SceneKind kPlateImpactKind{
    SceneType::PlateImpact, "plate_impact", true, read, check, write, build, makeRecorder, estimate,
    describePlateImpact};

} // namespace mca

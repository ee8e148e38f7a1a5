// Penetration: the long rod striking plates (docs/formulation.md 4.2; the seed's Table 1) as a
// scene kind: its section (plates, rod, plate edges), its builder, and what it measures
// (PenetrationProbe).
#include "Lattice2D.hpp"
#include "SceneKinds.hpp"

#include "mca/PenetrationProbe.hpp"
#include "mca/StateArchive.hpp"
#include "mca/TateEstimate.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace mca {

namespace schema {
MCA_ENUM_NAMES(EdgeDesc::Kind, {EdgeDesc::Kind::Free, "free"}, {EdgeDesc::Kind::Damped, "damped"},
               {EdgeDesc::Kind::Absorbing, "absorbing"});
} // namespace schema

namespace {

using namespace schema;
using namespace lattice;

constexpr std::size_t kMaxPlates = 20;
constexpr Presence kRequired = Presence::Required;
constexpr Presence kOptional = Presence::Optional;
// The lower bounds only keep the numbers sane; the real minimum, 2 automata across, depends on
// solver.automaton_size and is checked once the whole scene is read (check()).
constexpr Range kRodSize{1e-6, 100.0, false, false, "m"}; // rod width and length
constexpr Range kGap{0.0, 10.0, false, false, "m"};       // plate gap and rod standoff
constexpr Range kOrientation{-180.0, 180.0, false, false, "degrees"};

constexpr std::array<Field<PlateDesc>, 5> kPlateFields{{
    number<&PlateDesc::width>("width", {1e-6, 100.0, false, false, "m"}, kRequired,
                              "Width of the plate (along x, centred on the rod's axis)."),
    number<&PlateDesc::thickness>("thickness", {1e-6, 10.0, false, false, "m"}, kRequired,
                                  "Thickness of the plate (along y)."),
    number<&PlateDesc::gap>("gap", kGap, kOptional,
                            "Free space between this plate and the one above it."),
    material<&PlateDesc::material>("material", "Material of the plate."),
    number<&PlateDesc::orientation>("orientation", kOrientation, kOptional,
                                    "Rotation of the plate's lattice: 0 puts close-packed rows "
                                    "along x, 30 along y."),
}};

constexpr std::array<Field<RodDesc>, 7> kRodFields{{
    number<&RodDesc::width>("width", kRodSize, kRequired, "Width of the rod."),
    number<&RodDesc::length>("length", kRodSize, kRequired, "Length of the rod."),
    number<&RodDesc::velocity>("velocity", {0.0, 2e4, false, false, "m/s"}, kRequired,
                               "Impact speed."),
    number<&RodDesc::obliquity>("obliquity", {-89.0, 89.0, false, false, "degrees"}, kOptional,
                                "Angle between the rod's axis and the plate normal."),
    number<&RodDesc::standoff>("standoff", kGap, kOptional,
                               "Gap between the rod's nose and the first plate at t = 0."),
    material<&RodDesc::material>("material", "Material of the rod."),
    number<&RodDesc::orientation>("orientation", kOrientation, kOptional,
                                  "Rotation of the rod's lattice, relative to its axis."),
}};

constexpr std::array<Field<EdgeDesc>, 3> kEdgeFields{{
    choice<&EdgeDesc::kind>("kind", kOptional,
                            "Lateral plate edges: free, damped (V_x scaled by exp(-rate dt) "
                            "every step) or absorbing (a viscous boundary)."),
    number<&EdgeDesc::rate>("rate", {0.0, 1e12, false, false, "1/s"}, kOptional,
                            "The damped edge's rate: the share of V_x removed per second."),
    integer<&EdgeDesc::layers>("layers", {1.0, 100.0, false, false, ""}, kOptional,
                               "Columns of the damped edge on each side."),
}};

void readPlates(const Reader& r, const Json* plates, const std::string& path, PenetrationDesc& p,
                SceneDesc& s) {
    const std::string what = "an array of 1 to " + std::to_string(kMaxPlates) + " plate objects";
    if (!plates) r.missing(path, what);
    if (!plates->is_array()) r.wrongType(path, *plates, what);
    if (plates->empty() || plates->size() > kMaxPlates)
        r.fail(path, path + " = " + shown(*plates) + ": has " + std::to_string(plates->size()) +
                         " plates; allowed 1 to " + std::to_string(kMaxPlates));
    p.plates.clear();
    for (std::size_t i = 0; i < plates->size(); ++i) {
        const std::string ppath = path + "." + std::to_string(i);
        const Json& pj = (*plates)[i];
        if (!pj.is_object()) r.wrongType(ppath, pj, "an object");
        PlateDesc plate;
        r.readObject<PlateDesc>(pj, ppath, kPlateFields, plate, s);
        p.plates.push_back(std::move(plate));
    }
}

Json writePlates(const PenetrationDesc& p) {
    Json plates = Json::array();
    for (const PlateDesc& plate : p.plates)
        plates.push_back(writeObject<PlateDesc>(kPlateFields, plate));
    return plates;
}

using P = PenetrationDesc;
constexpr std::array<Field<P>, 4> kPenetrationFields{{
    {.key = "plates",
     .kind = Kind::Custom,
     .help = "The plates, stacked downwards from y = 0.",
     .get = writePlates,
     .read = readPlates},
    object<&P::rod, kRodFields>("rod", "The long rod.",
                                "an object with width, length, velocity and material"),
    object<&P::edges, kEdgeFields>("edges", "The lateral edges of the plates."),
    boolean<&P::stopWhenDecided>(
        "stop_when_decided",
        "End the run before solver.end_time once its outcome is decided: the rod's largest "
        "fragment wholly past the last plate's back face (perforated) or slower than the plates by "
        "less than 1 % of its impact speed (stopped). Checked every microsecond of simulated "
        "time."),
}};

void read(const Reader& r, const Json& obj, SceneDesc& s) {
    r.readObject<P>(obj, "penetration", kPenetrationFields, s.penetration, s);
}

void check(const Reader& r, const SceneDesc& s) {
    for (std::size_t i = 0; i < s.penetration.plates.size(); ++i) {
        const std::string p = "penetration.plates." + std::to_string(i);
        atLeastTwoAutomata(r, s, p + ".width", s.penetration.plates[i].width);
        atLeastTwoAutomata(r, s, p + ".thickness", s.penetration.plates[i].thickness);
    }
    atLeastTwoAutomata(r, s, "penetration.rod.width", s.penetration.rod.width);
    atLeastTwoAutomata(r, s, "penetration.rod.length", s.penetration.rod.length);
}

Json write(const SceneDesc& s) {
    return writeObject<P>(kPenetrationFields, s.penetration);
}

// The plates, stacked downwards from y = 0, with their lateral edges; returns the next body.
std::uint16_t buildPlates(const SceneDesc& scene, Simulation& sim) {
    const PenetrationDesc& pen = scene.penetration;
    const double d = scene.solver.automatonSize;
    double top = 0.0;
    std::uint16_t body = 0;
    for (std::size_t p = 0; p < pen.plates.size(); ++p) {
        const PlateDesc& plate = pen.plates[p];
        if (p > 0) top -= plate.gap;
        const std::uint16_t mat = materialIndex(scene, sim, plate.material);
        const auto pts = fillRectangle(-0.5 * plate.width, top - plate.thickness, plate.width,
                                       plate.thickness, d, plate.orientation);
        if (pts.empty())
            throw std::invalid_argument("penetration.plates." + std::to_string(p) +
                                        ": holds no automata of solver.automaton_size = " +
                                        std::to_string(d) + " m; allowed: at least 1 per side");
        const BodyRange range = addBody(sim, pts, mat, body++, d, 0.0);
        sim.bodyNames.push_back("plate " + std::to_string(p + 1));
        // Lateral edges: the outermost `layers` columns on both sides.
        if (pen.edges.kind != EdgeDesc::Kind::Free) {
            Automata& a = sim.automata;
            double xmin = 1e300, xmax = -1e300;
            for (std::size_t k = range.first; k < range.first + range.count; ++k) {
                xmin = std::min(xmin, a.x[k]);
                xmax = std::max(xmax, a.x[k]);
            }
            // A Lysmer edge is one layer (more would add impedance and reflect); the damped edge
            // covers `layers` columns.
            const int layers = pen.edges.kind == EdgeDesc::Kind::Absorbing ? 1 : pen.edges.layers;
            const double band = (layers - 0.5) * d + 1e-9 * d;
            const std::uint8_t flag =
                pen.edges.kind == EdgeDesc::Kind::Damped ? kEdgeDamped : kEdgeAbsorbing;
            for (std::size_t k = range.first; k < range.first + range.count; ++k)
                if (a.x[k] <= xmin + band || a.x[k] >= xmax - band) a.edge[k] |= flag;
        }
        top -= plate.thickness;
    }
    return body;
}

void build(const SceneDesc& scene, Simulation& sim) {
    const PenetrationDesc& pen = scene.penetration;
    const double d = scene.solver.automatonSize;
    setConfig(scene, sim);
    sim.materials.clear();
    sim.bodyNames.clear();
    sim.config.edgeDampingRate = pen.edges.rate;
    const std::uint16_t body = buildPlates(scene, sim);

    // The rod in its own frame (lateral u, axial v from the nose), rotated by the obliquity and
    // placed with its lowest disc at least max(standoff, 0.1 d) above the first plate.
    const RodDesc& rod = pen.rod;
    auto pts = fillRectangle(-0.5 * rod.width, 0.0, rod.width, rod.length, d, rod.orientation);
    const double alpha = rod.obliquity * kPi / 180.0;
    const double ca = std::cos(alpha), sa = std::sin(alpha);
    double lowest = 1e300;
    for (Point& q : pts) {
        const Point r{q.x * ca - q.y * sa, q.x * sa + q.y * ca};
        q = r;
        lowest = std::min(lowest, q.y);
    }
    // The rod's lowest automaton starts this far above the plate at the least (in d), so that a
    // stand-off of 0 does not start with the two bodies overlapping by round-off.
    constexpr double kMinStandoff = 0.1;
    const double lift = std::max(rod.standoff, kMinStandoff * d) - (lowest - 0.5 * d);
    for (Point& q : pts) q.y += lift;
    const std::uint16_t rodMat = materialIndex(scene, sim, rod.material);
    const BodyRange range = addBody(sim, pts, rodMat, body, d, 0.0);
    sim.bodyNames.push_back("rod");
    Automata& a = sim.automata;
    for (std::size_t k = range.first; k < range.first + range.count; ++k) {
        a.vx[k] = rod.velocity * sa;
        a.vy[k] = -rod.velocity * ca;
    }
    finishPairs(sim, d, scene.solver.exactReference);
    finishBuild(scene, sim, true);
}

// The rod and the plates (PenetrationProbe holds the definitions).
class Recorder : public SceneRecorder {
public:
    Recorder(const SceneDesc& scene, const Simulation& sim)
        : probe_(scene, sim), edgeRate_(scene.penetration.edges.rate),
          decide_(scene.penetration.stopWhenDecided) {}
    std::vector<SeriesColumn> columns() const override {
        using F = SeriesColumn::Format;
        return {{"rod_velocity_m_s"},       {"rod_length_m"},
                {"penetration_depth_m"},    {"rod_lateral_deflection_m"},
                {"broken_pairs", F::Count}, {"contact_pairs", F::Count},
                {"rod_kinetic_energy_J"},   {"rod_elastic_energy_J"},
                {"plate_kinetic_energy_J"}, {"plate_elastic_energy_J"}};
    }
    void sample(const Simulation& sim, const BodyEnergies& bodies,
                std::vector<double>& v) override {
        const RodState r = probe_.rodState(sim);
        probe_.record(r);
        double plateKe = 0.0, plateEl = 0.0;
        for (std::size_t b = 0; b < probe_.rodBody(); ++b) {
            plateKe += bodies.kinetic[b];
            plateEl += bodies.elastic[b];
        }
        v.insert(v.end(),
                 {r.velocity, r.length, r.depth, r.deflection,
                  static_cast<double>(sim.brokenPairs()), static_cast<double>(sim.contactPairs()),
                  bodies.kinetic[probe_.rodBody()], bodies.elastic[probe_.rodBody()], plateKe,
                  plateEl});
    }
    // The outcome, looked at every kDecisionInterval of simulated time (the same steps whatever
    // is written or shown).
    void everyStep(const Simulation& sim) override {
        if (!decide_ || !outcome_.empty() || sim.time() < nextDecision_) return;
        nextDecision_ += kDecisionInterval;
        if (nextDecision_ <= sim.time()) nextDecision_ = sim.time() + kDecisionInterval;
        outcome_ = probe_.outcome(sim);
    }
    std::string decided() const override { return outcome_; }
    // The Alekseevskii-Tate estimate of the same rod and plates (TateEstimate.hpp), once.
    void estimateTate(const SceneDesc& scene) {
        try {
            tate_ = tate::estimate(scene);
        } catch (const std::exception& e) {
            tateError_ = e.what();
        }
    }
    void summarize(nlohmann::json& s, const Simulation& sim) override {
        const PenetrationMeasures m = probe_.finish(sim);
        // The Alekseevskii-Tate estimate (docs/validation.md 6); null where it could not be had.
        const bool tate = tateError_.empty();
        const auto value = [&](double v) { return tate ? nlohmann::json(v) : nlohmann::json(); };
        s["tate_residual_velocity"] = value(tate_.result.velocity);
        s["tate_residual_length"] = value(tate_.result.length);
        s["tate_penetration_depth"] = value(tate_.result.depth);
        s["tate_outcome"] = tate ? nlohmann::json(tate::toString(tate_.result.outcome))
                                 : nlohmann::json("not estimated: " + tateError_);
        s["tate_rod_strength"] = tate_.rodStrength;
        s["tate_target_resistance"] = tate_.plateResistances;
        s["velocity_drop_ratio"] = m.velocityDropRatio;
        s["length_loss_ratio"] = m.lengthLossRatio;
        s["perforated"] = m.perforated;
        s["residual_velocity"] = m.final.velocity;
        s["plate_velocity"] = m.plateVelocity;
        s["residual_length"] = m.final.length;
        s["initial_length"] = m.initialLength;
        s["penetration_depth"] = m.final.depth;
        s["max_lateral_deflection"] = m.maxLateralDeflection;
        s["max_lateral_deflection_in_plate"] = m.maxLateralDeflectionInPlate;
        s["entry_lip_height"] = m.entryLipHeight;
        s["exit_lip_height"] = m.exitLipHeight;
        s["broken_pairs"] = sim.brokenPairs();
        s["edge_damping_rate"] = edgeRate_;
    }
    void visitState(StateArchive& ar) override {
        probe_.visitState(ar);
        ar("next_decision", nextDecision_);
        ar("outcome", outcome_);
    }

private:
    static constexpr double kDecisionInterval = 1e-6; // s
    PenetrationProbe probe_;
    double edgeRate_;
    bool decide_;
    double nextDecision_ = kDecisionInterval;
    std::string outcome_;
    tate::SceneEstimate tate_;
    std::string tateError_;
};

std::unique_ptr<SceneRecorder> makeRecorder(const SceneDesc& scene, const Simulation& sim,
                                            std::int64_t) {
    auto recorder = std::make_unique<Recorder>(scene, sim);
    recorder->estimateTate(scene);
    return recorder;
}

SceneCost estimate(const SceneDesc& s) {
    double area = s.penetration.rod.width * s.penetration.rod.length;
    for (const PlateDesc& p : s.penetration.plates) area += p.width * p.thickness;
    const double automata = area * latticeDensity(s.solver.automatonSize);
    return {automata, 3.0 * automata};
}

void describePenetration(std::vector<SchemaField>& out) {
    describe<P>(kPenetrationFields, "penetration", out);
    describe<PlateDesc>(kPlateFields, "penetration.plates.*", out);
    describe<RodDesc>(kRodFields, "penetration.rod", out);
    describe<EdgeDesc>(kEdgeFields, "penetration.edges", out);
}

} // namespace

const SceneKind kPenetrationKind{
    SceneType::Penetration, "penetration", true, read, check, write, build, makeRecorder, estimate,
    describePenetration};

} // namespace mca

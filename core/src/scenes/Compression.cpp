// Compression: the 2D uniaxial-strain specimen (docs/formulation.md 6.3-6.4; the seed's 2D
// compression) as a scene kind: its section, its builder (bottom layer fixed, top layer driven,
// sides periodic or constrained), the stress on the driven layer and the deformation.
#include "Lattice2D.hpp"
#include "SceneKinds.hpp"

#include "mca/StateArchive.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace mca {

namespace schema {
MCA_ENUM_NAMES(CompressionDesc::Loading, {CompressionDesc::Loading::Normal, "normal"},
               {CompressionDesc::Loading::Shear, "shear"});
MCA_ENUM_NAMES(CompressionDesc::Sides, {CompressionDesc::Sides::Periodic, "periodic"},
               {CompressionDesc::Sides::Constrained, "constrained"});
} // namespace schema

namespace {

using namespace schema;
using namespace lattice;
using C = CompressionDesc;

// The lower bounds only keep the numbers sane; the real minimum, 2 automata across, depends on
// solver.automaton_size and is checked once the whole scene is read (check()).
constexpr Range kSpecimenSize{1e-6, 10.0, false, false, "m"};

constexpr std::array<Field<C>, 7> kCompressionFields{{
    number<&C::width>("width", kSpecimenSize, Presence::Required, "Width of the specimen (x)."),
    number<&C::height>("height", kSpecimenSize, Presence::Required, "Height of the specimen (y)."),
    material<&C::material>("material", "Material of the specimen."),
    number<&C::velocity>("velocity", {-1e4, 1e4, false, false, "m/s"}, Presence::Required,
                         "Velocity imposed on the top layer."),
    choice<&C::loading>("loading", Presence::Optional, "Direction of the driven top layer."),
    choice<&C::sides>("sides", Presence::Optional,
                      "Left and right sides: periodic, or constrained (V_x = 0)."),
    number<&C::orientation>("orientation", {-180.0, 180.0, false, false, "degrees"},
                            Presence::Optional,
                            "Rotation of the lattice: 0 puts close-packed rows along x, 30 along "
                            "y."),
}};

void read(const Reader& r, const Json& obj, SceneDesc& s) {
    r.readObject<C>(obj, "compression", kCompressionFields, s.compression, s);
    const C& c = s.compression;
    // Periodic sides join the left column to the right one: only the two orientations whose
    // lattice repeats along x (close-packed rows along x or along y) can be made periodic.
    if (c.sides == C::Sides::Periodic && c.orientation != 0.0 && c.orientation != 30.0)
        r.fail("compression.orientation",
               "compression.orientation = " + shown(obj.at("orientation")) +
                   ": not allowed with compression.sides = \"periodic\"; allowed values: 0, 30 "
                   "(any -180 <= orientation <= 180 degrees with sides \"constrained\")");
}

void check(const Reader& r, const SceneDesc& s) {
    atLeastTwoAutomata(r, s, "compression.width", s.compression.width);
    atLeastTwoAutomata(r, s, "compression.height", s.compression.height);
}

Json write(const SceneDesc& s) {
    return writeObject<C>(kCompressionFields, s.compression);
}

void build(const SceneDesc& scene, Simulation& sim) {
    const CompressionDesc& c = scene.compression;
    const double d = scene.solver.automatonSize;
    setConfig(scene, sim);
    sim.materials.clear();
    const std::uint16_t mat = materialIndex(scene, sim, c.material);
    std::vector<Point> pts;
    double period = 0.0;
    if (c.sides == CompressionDesc::Sides::Periodic) {
        period = fillPeriodic(pts, c.width, c.height, d, c.orientation);
        sim.config.periodicWidth = period;
    } else {
        pts = fillRectangle(0.0, 0.0, c.width, c.height, d, c.orientation);
    }
    if (pts.size() < 4)
        throw std::invalid_argument(
            "compression.width x compression.height = " + std::to_string(c.width) + " x " +
            std::to_string(c.height) + " m holds " + std::to_string(pts.size()) +
            " automata of solver.automaton_size = " + std::to_string(d) +
            " m; allowed: at least 4 (2 rows of 2)");
    addBody(sim, pts, mat, 0, d, period);
    finishPairs(sim, d, scene.solver.exactReference);
    sim.bodyNames = {"specimen"};

    Automata& a = sim.automata;
    const auto [xmin, xmax, ymin, ymax] = bounds(a);
    // The boundary layers: automata within 0.55 d of the bottom (top) are fixed (driven), one row
    // of a lattice at 0 degrees, and at 30 degrees the zigzag row, whose centres lie 0.5 d apart
    // in y; 0.55 d takes those and never the next row (sqrt3/2 d away).
    constexpr double kBoundaryLayer = 0.55; // in d
    const double layer = kBoundaryLayer * d;
    for (std::size_t k = 0; k < a.size(); ++k) {
        if (a.y[k] < ymin + layer) {
            a.boundary[k] = Boundary::Fixed;
        } else if (a.y[k] > ymax - layer) {
            a.boundary[k] = Boundary::Driven;
            if (c.loading == CompressionDesc::Loading::Normal)
                a.vy[k] = -c.velocity;
            else
                a.vx[k] = c.velocity;
        }
        if (a.boundary[k] != Boundary::Free) {
            a.invMassX[k] = a.invMassY[k] = a.invInertia[k] = 0.0;
        } else if (period == 0.0 && (a.x[k] < xmin + layer || a.x[k] > xmax - layer)) {
            a.invMassX[k] = 0.0; // constrained side: V_x = 0
        }
    }
    finishBuild(scene, sim, false);
}

// The stress on the driven layer (force per unit width, positive in compression for normal
// loading; the shear stress for shear loading) and the deformation (its displacement over the
// specimen's height).
class Recorder : public SceneRecorder {
public:
    Recorder(const SceneDesc& scene, const Simulation& sim)
        : shear_(scene.compression.loading == CompressionDesc::Loading::Shear) {
        const Automata& a = sim.automata;
        for (std::size_t k = 0; k < a.size(); ++k)
            if (a.boundary[k] == Boundary::Driven) driven_.push_back(k);
        const Bounds box = bounds(a);
        width_ = sim.config.periodicWidth > 0 ? sim.config.periodicWidth
                                              : box.xmax - box.xmin + scene.solver.automatonSize;
        height_ = box.ymax - box.ymin;
        if (!driven_.empty()) {
            x0_ = a.x[driven_.front()];
            y0_ = a.y[driven_.front()];
        }
    }
    std::vector<SeriesColumn> columns() const override {
        return {{shear_ ? "driven_end_shear_stress_Pa" : "driven_end_compressive_stress_Pa"},
                {"deformation"}};
    }
    double stress(const Simulation& sim) const {
        double f = 0.0;
        for (std::size_t k : driven_) f += shear_ ? -sim.automata.fx[k] : sim.automata.fy[k];
        return f / width_;
    }
    void sample(const Simulation& sim, const BodyEnergies&, std::vector<double>& v) override {
        v.push_back(stress(sim));
        const std::size_t k = driven_.empty() ? 0 : driven_.front();
        const double disp = shear_ ? sim.automata.x[k] - x0_ : y0_ - sim.automata.y[k];
        v.push_back(disp / height_);
    }
    void everyStep(const Simulation& sim) override { peak_ = std::max(peak_, stress(sim)); }
    void summarize(nlohmann::json& s, const Simulation& sim) override {
        s["driven_end_stress"] = stress(sim);
        s["peak_driven_end_stress"] = peak_;
        s["specimen_width"] = width_;
        s["specimen_height"] = height_;
        s["plastic_automata"] = std::count_if(sim.automata.epsP.begin(), sim.automata.epsP.end(),
                                              [](double e) { return e > 0.0; });
    }
    void visitState(StateArchive& ar) override { ar("peak_driven_end_stress", peak_); }

private:
    bool shear_;
    std::vector<std::size_t> driven_;
    double width_ = 1.0, height_ = 1.0, x0_ = 0.0, y0_ = 0.0, peak_ = 0.0;
};

std::unique_ptr<SceneRecorder> makeRecorder(const SceneDesc& scene, const Simulation& sim,
                                            std::int64_t) {
    return std::make_unique<Recorder>(scene, sim);
}

SceneCost estimate(const SceneDesc& s) {
    const double automata =
        s.compression.width * s.compression.height * latticeDensity(s.solver.automatonSize);
    return {automata, 3.0 * automata};
}

} // namespace

const SceneKind kCompressionKind{
    SceneType::Compression,
    "compression",
    true,
    read,
    check,
    write,
    build,
    makeRecorder,
    estimate,
    [](std::vector<SchemaField>& out) { describe<C>(kCompressionFields, "compression", out); }};

} // namespace mca

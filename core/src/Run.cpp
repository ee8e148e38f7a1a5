// Run: the batch driver of one scene, with its history, profiles and summary files.
#include "mca/Run.hpp"

#include "mca/ChainProbe.hpp"
#include "mca/PenetrationProbe.hpp"
#include "mca/SceneBuilder.hpp"
#include "mca/SceneIO.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>

namespace mca {

namespace fs = std::filesystem;

namespace {

constexpr const char* kResultFiles[] = {"summary.json", "history.csv", "profiles.csv", "automata.csv",
                                        "scene.json"};

// A text file written under NAME.partial and renamed to NAME by commit(): a file with its final
// name is always complete.
class PartialFile {
public:
    PartialFile() = default;
    PartialFile(const PartialFile&) = delete;
    PartialFile& operator=(const PartialFile&) = delete;
    ~PartialFile() {
        if (f_) std::fclose(f_);
    }
    void open(const fs::path& finalPath) {
        final_ = finalPath;
        partial_ = finalPath;
        partial_ += ".partial";
        f_ = std::fopen(partial_.c_str(), "w");
        if (!f_) throw RunSetupError("cannot write " + partial_.string());
    }
    bool isOpen() const { return f_ != nullptr; }
    std::FILE* get() { return f_; }
    void commit() {
        if (!f_) return;
        std::fclose(f_);
        f_ = nullptr;
        fs::rename(partial_, final_);
    }

private:
    std::FILE* f_ = nullptr;
    fs::path final_, partial_;
};

void writeWholeFile(const fs::path& path, const std::string& text) {
    PartialFile f;
    f.open(path);
    std::fwrite(text.data(), 1, text.size(), f.get());
    f.commit();
}

nlohmann::json toJsonArray(const std::vector<double>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (double x : v) a.push_back(x);
    return a;
}

// Automaton volumetric strain of the chain (seed eq 3 with S = A, Omega0 = A d): the mean of the
// half-cell strains around it; an end automaton has one half-cell.
double chainAutomatonStrain(const Simulation& sim, std::size_t k) {
    const auto& p = sim.pairs;
    double sum = 0.0;
    if (k > 0) sum += 0.5 * p.eps[k - 1] * p.r0[k - 1] * p.area[k - 1];
    if (k < p.size()) sum += 0.5 * p.eps[k] * p.r0[k] * p.area[k];
    return sum / sim.automata.volume0[k];
}

double chainAutomatonPressure(const Simulation& sim, std::size_t k) {
    const auto& p = sim.pairs;
    double sum = 0.0;
    int cnt = 0;
    if (k > 0) sum += p.sigma[k - 1], ++cnt;
    if (k < p.size()) sum += p.sigma[k], ++cnt;
    return cnt ? -sum / cnt : 0.0;
}


// What one scene type records and reports: its history columns (after time_s, step, dt_s), what it
// watches every step, and its summary fields. The run loop below is the same for every scene.
class Scenario {
public:
    virtual ~Scenario() = default;
    virtual std::string historyHeader() const = 0;
    virtual void writeHistory(std::FILE* f, const Simulation& sim) = 0;
    virtual void everyStep(const Simulation&) {}
    virtual void summarize(nlohmann::json& s, const Simulation& sim) = 0;
    virtual void writeProfile(std::FILE*, const Simulation&) {}
    virtual const char* profileHeader() const { return nullptr; }
};

// Energy columns shared by every scene.
constexpr const char* kEnergyHeader =
    "kinetic_energy_J,elastic_energy_J,dissipated_energy_J,boundary_work_J,energy_balance_error";

void writeEnergy(std::FILE* f, const Simulation& sim) {
    const EnergyBalance e = sim.energy();
    std::fprintf(f, ",%.9g,%.9g,%.9g,%.9g,%.6g", e.kinetic, e.elastic, e.dissipated(),
                 e.boundaryWork, e.relativeError());
}

void summarizeEnergy(nlohmann::json& s, const EnergyBalance& e) {
    s["energy"] = {{"kinetic", e.kinetic},          {"elastic", e.elastic},
                   {"viscous_dissipation", e.viscous}, {"plastic_dissipation", e.plastic},
                   {"fracture_dissipation", e.fracture}, {"friction_dissipation", e.friction},
                   {"edge_damping", e.damping},
                   {"boundary_work", e.boundaryWork}, {"initial", e.initial}};
    s["energy_balance_error"] = e.relativeError();
}

class ChainScenario : public Scenario {
public:
    ChainScenario(const SceneDesc& scene, const Simulation& sim, std::int64_t expectedSteps)
        : length0_(static_cast<double>(scene.chain.automata - 1) * scene.solver.automatonSize),
          probe_(sim, scene.chain.drivenVelocity, scene.solver.automatonSize, expectedSteps) {}
    std::string historyHeader() const override {
        return std::string("driven_end_compressive_stress_Pa,deformation,chain_length_m,") +
               kEnergyHeader + ",capped_automata";
    }
    void writeHistory(std::FILE* f, const Simulation& sim) override {
        const double length = sim.automata.x.back() - sim.automata.x.front();
        std::fprintf(f, ",%.9g,%.9g,%.9g", ChainProbe::drivenEndStress(sim),
                     (length0_ - length) / length0_, length);
        writeEnergy(f, sim);
        std::fprintf(f, ",%lld", static_cast<long long>(sim.cappedAutomata()));
    }
    void everyStep(const Simulation& sim) override { probe_.record(sim); }
    void summarize(nlohmann::json& s, const Simulation& sim) override {
        const ChainMeasures m = probe_.analyse();
        // Unmeasurable values are NaN, which nlohmann writes as null.
        s["first_plateau_stress"] = m.firstPlateauStress;
        s["wave_speed"] = m.waveSpeed;
        s["stair_period"] = m.stairPeriod;
        s["stair_levels"] = toJsonArray(m.stairLevels);
        s["stair_jump_times"] = toJsonArray(m.jumpTimes);
        s["stair_durations"] = toJsonArray(m.stairDurations);
        const double length = sim.automata.x.back() - sim.automata.x.front();
        s["final_deformation"] = (length0_ - length) / length0_;
    }
    const char* profileHeader() const override {
        return "time_s,automaton,x0_m,x_m,velocity_m_s,volumetric_strain,compressive_stress_Pa";
    }
    void writeProfile(std::FILE* f, const Simulation& sim) override {
        for (std::size_t k = 0; k < sim.automata.size(); ++k)
            std::fprintf(f, "%.9g,%zu,%.9g,%.9g,%.9g,%.9g,%.9g\n", sim.time(), k,
                         sim.automata.x0[k], sim.automata.x[k], sim.automata.vx[k],
                         chainAutomatonStrain(sim, k), chainAutomatonPressure(sim, k));
    }

private:
    double length0_;
    ChainProbe probe_;
};

// The uniaxial-strain specimen: the stress on the driven layer (force per unit width, positive in
// compression for normal loading; the shear stress for shear loading) and the deformation.
class CompressionScenario : public Scenario {
public:
    CompressionScenario(const SceneDesc& scene, const Simulation& sim)
        : shear_(scene.compression.loading == CompressionDesc::Loading::Shear) {
        double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
        for (std::size_t k = 0; k < sim.automata.size(); ++k) {
            xmin = std::min(xmin, sim.automata.x[k]);
            xmax = std::max(xmax, sim.automata.x[k]);
            ymin = std::min(ymin, sim.automata.y[k]);
            ymax = std::max(ymax, sim.automata.y[k]);
            if (sim.automata.boundary[k] == Boundary::Driven) driven_.push_back(k);
        }
        width_ = sim.config.periodicWidth > 0 ? sim.config.periodicWidth
                                              : xmax - xmin + scene.solver.automatonSize;
        height_ = ymax - ymin;
        y0_ = sim.automata.y[driven_.front()];
        x0_ = sim.automata.x[driven_.front()];
    }
    std::string historyHeader() const override {
        return std::string(shear_ ? "driven_end_shear_stress_Pa" : "driven_end_compressive_stress_Pa") +
               ",deformation," + kEnergyHeader + ",capped_automata";
    }
    double stress(const Simulation& sim) const {
        double f = 0.0;
        for (std::size_t k : driven_) f += shear_ ? -sim.automata.fx[k] : sim.automata.fy[k];
        return f / width_;
    }
    void writeHistory(std::FILE* f, const Simulation& sim) override {
        const std::size_t k = driven_.front();
        const double disp = shear_ ? sim.automata.x[k] - x0_ : y0_ - sim.automata.y[k];
        std::fprintf(f, ",%.9g,%.9g", stress(sim), disp / height_);
        writeEnergy(f, sim);
        std::fprintf(f, ",%lld", static_cast<long long>(sim.cappedAutomata()));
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

private:
    bool shear_;
    std::vector<std::size_t> driven_;
    double width_ = 0.0, height_ = 0.0, x0_ = 0.0, y0_ = 0.0, peak_ = 0.0;
};

// The rod and the plates (PenetrationProbe holds the definitions).
class PenetrationScenario : public Scenario {
public:
    PenetrationScenario(const SceneDesc& scene, const Simulation& sim)
        : probe_(scene, sim), kappa_(scene.penetration.edges.coefficient) {}
    std::string historyHeader() const override {
        return std::string("rod_velocity_m_s,rod_length_m,penetration_depth_m,rod_lateral_deflection_m,"
                           "broken_pairs,contact_pairs,rod_kinetic_energy_J,rod_elastic_energy_J,"
                           "plate_kinetic_energy_J,plate_elastic_energy_J,") +
               kEnergyHeader + ",capped_automata";
    }
    void writeHistory(std::FILE* f, const Simulation& sim) override {
        const RodState r = probe_.rodState(sim);
        probe_.record(sim);
        std::vector<double> ke, el;
        sim.energyByBody(ke, el);
        double plateKe = 0.0, plateEl = 0.0;
        for (std::size_t b = 0; b < probe_.rodBody(); ++b) {
            plateKe += ke[b];
            plateEl += el[b];
        }
        std::fprintf(f, ",%.9g,%.9g,%.9g,%.9g,%lld,%zu,%.9g,%.9g,%.9g,%.9g", r.velocity, r.length,
                     r.depth, r.deflection, static_cast<long long>(sim.brokenPairs()),
                     sim.contactPairs(), ke[probe_.rodBody()], el[probe_.rodBody()], plateKe, plateEl);
        writeEnergy(f, sim);
        std::fprintf(f, ",%lld", static_cast<long long>(sim.cappedAutomata()));
    }
    void summarize(nlohmann::json& s, const Simulation& sim) override {
        const PenetrationMeasures m = probe_.finish(sim);
        s["velocity_drop_ratio"] = m.velocityDropRatio;
        s["length_loss_ratio"] = m.lengthLossRatio;
        s["perforated"] = m.perforated;
        s["residual_velocity"] = m.final.velocity;
        s["residual_length"] = m.final.length;
        s["initial_length"] = m.initialLength;
        s["penetration_depth"] = m.final.depth;
        s["max_lateral_deflection"] = m.maxLateralDeflection;
        s["max_lateral_deflection_in_plate"] = m.maxLateralDeflectionInPlate;
        s["entry_lip_height"] = m.entryLipHeight;
        s["exit_lip_height"] = m.exitLipHeight;
        s["broken_pairs"] = sim.brokenPairs();
        s["edge_damping"] = kappa_;
    }
    PenetrationProbe& probe() { return probe_; }

private:
    PenetrationProbe probe_;
    double kappa_;
};

// automata.csv: the per-automaton fields of a 2D run's final state (docs/results.md).
void writeAutomata(const fs::path& path, Simulation& sim) {
    sim.homogeniseStress();
    PartialFile f;
    f.open(path);
    std::fputs("automaton,body,material,x_m,y_m,vx_m_s,vy_m_s,speed_m_s,pressure_Pa,von_mises_Pa,"
               "plastic_strain,damage\n",
               f.get());
    const auto& a = sim.automata;
    for (std::size_t k = 0; k < a.size(); ++k) {
        const double damage = a.linked0[k] ? double(a.broken[k]) / a.linked0[k] : 0.0;
        std::fprintf(f.get(), "%zu,%s,%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,%.4g\n", k,
                     sim.bodyNames[a.body[k]].c_str(), sim.materials[a.material[k]].name.c_str(),
                     a.x[k], a.y[k], a.vx[k], a.vy[k], std::hypot(a.vx[k], a.vy[k]), -a.sigmaM[k],
                     a.vonMises[k], a.epsP[k], damage);
    }
    f.commit();
}

std::unique_ptr<Scenario> makeScenario(const SceneDesc& scene, const Simulation& sim,
                                       std::int64_t expectedSteps) {
    switch (scene.type) {
    case SceneType::Chain: return std::make_unique<ChainScenario>(scene, sim, expectedSteps);
    case SceneType::Compression: return std::make_unique<CompressionScenario>(scene, sim);
    case SceneType::Penetration: return std::make_unique<PenetrationScenario>(scene, sim);
    }
    return nullptr;
}

} // namespace

void prepareOutputDir(const std::string& outDir, bool overwrite) {
    if (outDir.empty()) return;
    const fs::path dir(outDir);
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
        throw RunSetupError("--out " + outDir + ": exists and is not a directory");
    for (const char* name : kResultFiles) {
        if (fs::exists(dir / name, ec) && !overwrite)
            throw RunSetupError("--out " + outDir + ": already holds results (" + name +
                                "); pass --overwrite to replace them, or choose another directory");
    }
    fs::create_directories(dir, ec);
    if (ec) throw RunSetupError("--out " + outDir + ": cannot create the directory: " + ec.message());
    // The old summary goes first, so that nothing in the directory looks complete mid-run.
    for (const char* name : kResultFiles) fs::remove(dir / name, ec);
}

RunReport runScene(const SceneDesc& scene, const RunOptions& options) {
    using Clock = std::chrono::steady_clock;
    const auto wallStart = Clock::now();
    prepareOutputDir(options.outDir, options.overwrite);

    std::unique_ptr<Simulation> sim;
    try {
        sim = buildSimulation(scene);
    } catch (const std::invalid_argument& e) { // a valid scene the lattice cannot hold
        throw RunSetupError(e.what());
    }
    const double endTime = scene.solver.endTime;
    const double estimatedSteps = endTime / sim->dt();
    if (estimatedSteps > scene.solver.maxStepsGuard) {
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "solver.end_time = %g s needs about %.3g steps at dt = %.3g s, more than "
                      "solver.max_steps = %.3g",
                      endTime, estimatedSteps, sim->dt(), scene.solver.maxStepsGuard);
        throw RunSetupError(buf);
    }

    const fs::path dir(options.outDir);
    const bool files = !options.outDir.empty();
    if (files) writeWholeFile(dir / "scene.json", sceneToJson(scene));

    auto scenario = makeScenario(scene, *sim, static_cast<std::int64_t>(estimatedSteps));

    PartialFile history, profiles;
    std::int64_t lastRowStep = -1;
    // The energy balance of the last state known to be whole, for the summary of a run stopped by
    // a non-finite value (whose state is then half-updated).
    EnergyBalance lastEnergy = sim->energy();
    auto writeHistoryRow = [&] {
        if (!history.isOpen() || lastRowStep == sim->steps()) return;
        lastRowStep = sim->steps();
        lastEnergy = sim->energy();
        std::fprintf(history.get(), "%.9g,%lld,%.9g", sim->time(),
                     static_cast<long long>(sim->steps()), sim->dt());
        scenario->writeHistory(history.get(), *sim);
        std::fputc('\n', history.get());
    };
    if (files) {
        history.open(dir / "history.csv");
        std::fprintf(history.get(), "time_s,step,dt_s,%s\n", scenario->historyHeader().c_str());
        if (!scene.output.profileTimes.empty() && scenario->profileHeader()) {
            profiles.open(dir / "profiles.csv");
            std::fprintf(profiles.get(), "%s\n", scenario->profileHeader());
        }
    }
    std::vector<double> profileTimes = scene.output.profileTimes;
    std::sort(profileTimes.begin(), profileTimes.end());
    std::size_t nextProfile = 0;
    auto profilesDue = [&] {
        while (nextProfile < profileTimes.size() && sim->time() >= profileTimes[nextProfile]) {
            if (profiles.isOpen()) scenario->writeProfile(profiles.get(), *sim);
            ++nextProfile;
        }
    };

    writeHistoryRow();
    profilesDue();
    double nextHistory = scene.output.historyInterval;
    const double dtInitial = sim->dt();
    bool warned = false;
    auto lastProgress = Clock::now();
    const auto automata = static_cast<double>(sim->automata.size());
    auto progress = [&](bool force) {
        if (!options.onProgress) return;
        const auto now = Clock::now();
        if (!force && now - lastProgress < std::chrono::milliseconds(200)) return;
        lastProgress = now;
        RunProgress p;
        p.time = sim->time();
        p.endTime = endTime;
        p.steps = sim->steps();
        p.wallSeconds = std::chrono::duration<double>(now - wallStart).count();
        p.automatonStepsPerSecond =
            p.wallSeconds > 0 ? automata * static_cast<double>(p.steps) / p.wallSeconds : 0;
        options.onProgress(p);
    };

    const auto loopStart = Clock::now();
    while (sim->time() + 0.5 * sim->dt() < endTime && !sim->stopped()) {
        sim->step();
        if (sim->stopped()) break;
        scenario->everyStep(*sim);
        if (sim->time() >= nextHistory) {
            writeHistoryRow();
            nextHistory += scene.output.historyInterval;
            if (nextHistory <= sim->time()) nextHistory = sim->time() + scene.output.historyInterval;
        }
        profilesDue();
        if (!warned && !sim->cappedWarning().empty()) {
            warned = true;
            if (options.onWarning) options.onWarning(sim->cappedWarning());
        }
        if ((sim->steps() & 63) == 0) progress(false);
    }
    const double loopSeconds = std::chrono::duration<double>(Clock::now() - loopStart).count();
    // The final state is always in the history, unless a non-finite value stopped the run inside a
    // step: that state is half-updated, and the last row written (finite) stays the last one.
    const bool brokenState =
        sim->stopped() && sim->instability()->kind == Instability::Kind::NonFinite;
    if (!brokenState) writeHistoryRow();
    progress(true);

    RunReport report;
    nlohmann::json& s = report.summary;
    s["scene"] = scene.name;
    s["type"] = toString(scene.type);
    if (sim->stopped()) {
        report.status = RunReport::Status::Unstable;
        report.message = sim->instability()->message();
        const Instability& in = *sim->instability();
        s["status"] = "unstable";
        s["message"] = report.message;
        s["instability"] = {{"automaton", in.automaton}, {"time", in.time}, {"step", in.step},
                            {"quantity", in.quantity}, {"value", in.value}};
    } else {
        s["status"] = "completed";
    }
    s["end_time"] = endTime;
    s["final_time"] = sim->time();
    const auto steps = sim->steps();
    s["steps"] = steps;
    s["automata"] = sim->automata.size();
    s["pairs"] = sim->pairs.size();
    const double wall = std::chrono::duration<double>(Clock::now() - wallStart).count();
    s["wall_seconds"] = wall;
    s["automaton_steps_per_second"] =
        loopSeconds > 0 ? automata * static_cast<double>(steps) / loopSeconds : 0.0;
    s["time_step_initial"] = dtInitial;
    s["time_step_final"] = sim->dt();
    nlohmann::json stageSeconds = nlohmann::json::object();
    for (const auto& st : sim->stages) stageSeconds[st.name] = st.seconds;
    s["stage_seconds"] = stageSeconds;

    s["automaton_size"] = scene.solver.automatonSize;
    s["time_step_factor"] = scene.solver.timeStepFactor;
    s["seed"] = scene.solver.seed;
    scenario->summarize(s, *sim);
    s["capped_automata"] = sim->cappedAutomata();
    summarizeEnergy(s, brokenState ? lastEnergy : sim->energy());

    if (files) {
        history.commit();
        profiles.commit();
        if (scene.type != SceneType::Chain && !brokenState)
            writeAutomata(dir / "automata.csv", *sim);
        writeWholeFile(dir / "summary.json", s.dump(2) + "\n");
    }
    return report;
}

} // namespace mca

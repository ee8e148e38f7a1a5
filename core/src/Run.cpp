// Run: the batch driver of one scene, with its history, profiles and summary files.
#include "mca/Run.hpp"

#include "mca/Measures.hpp"
#include "mca/SceneBuilder.hpp"
#include "mca/SceneIO.hpp"
#include "mca/SceneKind.hpp"
#include "mca/Simulation.hpp"
#include "mca/Snapshot.hpp"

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

constexpr const char* kResultFiles[] = {"summary.json", "history.csv", "profiles.csv",
                                        "automata.csv", "scene.json"};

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

void summarizeEnergy(nlohmann::json& s, const EnergyBalance& e) {
    s["energy"] = {{"kinetic", e.kinetic},
                   {"elastic", e.elastic},
                   {"side_path", e.sidePath},
                   {"viscous_dissipation", e.viscous},
                   {"plastic_dissipation", e.plastic},
                   {"fracture_dissipation", e.fracture},
                   {"friction_dissipation", e.friction},
                   {"edge_damping", e.damping},
                   {"boundary_work", e.boundaryWork},
                   {"initial", e.initial}};
    s["energy_balance_error"] = e.relativeError();
}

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
        std::fprintf(f.get(), "%zu,%s,%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,%.4g\n", k,
                     sim.bodyNames[a.body[k]].c_str(), sim.materials[a.material[k]].name.c_str(),
                     a.x[k], a.y[k], a.vx[k], a.vy[k], std::hypot(a.vx[k], a.vy[k]), -a.sigmaM[k],
                     a.vonMises[k], a.epsP[k], automatonDamage(a, k));
    }
    f.commit();
}

// What a run writes as it goes: history.csv (from the scene's SeriesSampler, the GUI's series)
// and profiles.csv (the chain's velocity profiles at output.profile_times). Without files, no
// history row is sampled (so a recorder that samples at rows, the penetration's, sees none).
class RunRecords {
public:
    RunRecords(const SceneDesc& scene, const Simulation& sim, const fs::path& dir, bool files)
        : series_(scene, sim, static_cast<std::int64_t>(estimatedSteps(scene, sim))),
          lastEnergy_(sim.energy()), profileTimes_(scene.output.profileTimes) {
        std::sort(profileTimes_.begin(), profileTimes_.end());
        if (!files) return;
        history_.open(dir / "history.csv");
        std::fprintf(history_.get(), "%s\n", series_.header().c_str());
        if (!profileTimes_.empty() && recorder().profileHeader()) {
            profiles_.open(dir / "profiles.csv");
            std::fprintf(profiles_.get(), "%s\n", recorder().profileHeader());
        }
    }
    SceneRecorder& recorder() { return series_.recorder(); }
    // A row of the state now, once per step: sampled on the history's cadence whether or not
    // history.csv is written, so that what the recorder measures from its rows (the penetration's
    // largest deflection) does not depend on the outputs asked for.
    void historyRow(const Simulation& sim) {
        if (lastRowStep_ == sim.steps()) return;
        lastRowStep_ = sim.steps();
        lastEnergy_ = sim.energy();
        row_.clear();
        series_.sample(sim, row_);
        if (!history_.isOpen()) return;
        series_.writeRow(history_.get(), row_.data());
        std::fputc('\n', history_.get());
    }
    // The profiles whose time has come.
    void profilesDue(const Simulation& sim) {
        while (nextProfile_ < profileTimes_.size() && sim.time() >= profileTimes_[nextProfile_]) {
            if (profiles_.isOpen()) recorder().writeProfile(profiles_.get(), sim);
            ++nextProfile_;
        }
    }
    // The energy balance of the last row, a state known to be whole (for the summary of a run
    // stopped by a non-finite value, whose state is then half-updated).
    const EnergyBalance& lastEnergy() const { return lastEnergy_; }
    void commit() {
        history_.commit();
        profiles_.commit();
    }

private:
    SeriesSampler series_;
    PartialFile history_, profiles_;
    std::vector<double> row_;
    std::int64_t lastRowStep_ = -1;
    EnergyBalance lastEnergy_;
    std::vector<double> profileTimes_;
    std::size_t nextProfile_ = 0;
};

struct RunTimes {
    double dtInitial = 0.0, loopSeconds = 0.0, wallSeconds = 0.0;
};

// The summary fields every scene has: status, counts, cost and the solver settings.
void summarizeRun(RunReport& report, const SceneDesc& scene, const Simulation& sim,
                  const RunTimes& times) {
    nlohmann::json& s = report.summary;
    s["scene"] = scene.name;
    s["type"] = toString(scene.type);
    if (sim.stopped()) {
        report.status = RunReport::Status::Unstable;
        report.message = sim.instability()->message();
        const Instability& in = *sim.instability();
        s["status"] = "unstable";
        s["message"] = report.message;
        s["instability"] = {{"automaton", in.automaton},
                            {"time", in.time},
                            {"step", in.step},
                            {"quantity", in.quantity},
                            {"value", in.value}};
    } else {
        s["status"] = "completed";
    }
    s["end_time"] = scene.solver.endTime;
    s["final_time"] = sim.time();
    const auto steps = sim.steps();
    s["steps"] = steps;
    s["automata"] = sim.automata.size();
    s["pairs"] = sim.pairs.size();
    s["wall_seconds"] = times.wallSeconds;
    const auto automata = static_cast<double>(sim.automata.size());
    s["automaton_steps_per_second"] =
        times.loopSeconds > 0 ? automata * static_cast<double>(steps) / times.loopSeconds : 0.0;
    s["time_step_initial"] = times.dtInitial;
    s["time_step_final"] = sim.dt();
    nlohmann::json stageSeconds = nlohmann::json::object();
    for (const auto& st : sim.stages) stageSeconds[st.name] = st.seconds;
    s["stage_seconds"] = stageSeconds;
    s["automaton_size"] = scene.solver.automatonSize;
    s["time_step_factor"] = scene.solver.timeStepFactor;
    s["seed"] = scene.solver.seed;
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
    if (ec)
        throw RunSetupError("--out " + outDir + ": cannot create the directory: " + ec.message());
    // The old summary goes first, so that nothing in the directory looks complete mid-run.
    for (const char* name : kResultFiles) fs::remove(dir / name, ec);
}

void summarizeResults(nlohmann::json& s, SceneRecorder& recorder, const Simulation& sim,
                      const EnergyBalance& energy) {
    recorder.summarize(s, sim);
    s["capped_automata"] = sim.cappedAutomata();
    summarizeEnergy(s, energy);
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
    if (const auto problem = stepBudgetProblem(scene, *sim)) throw RunSetupError(*problem);

    const fs::path dir(options.outDir);
    const bool files = !options.outDir.empty();
    if (files) writeWholeFile(dir / "scene.json", sceneToJson(scene));
    RunRecords records(scene, *sim, dir, files);
    SceneRecorder& scenario = records.recorder();

    records.historyRow(*sim);
    records.profilesDue(*sim);
    double nextHistory = scene.output.historyInterval;
    RunTimes times;
    times.dtInitial = sim->dt();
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
    while (!reachedEndTime(*sim, endTime) && !sim->stopped()) {
        sim->step();
        if (sim->stopped()) break;
        scenario.everyStep(*sim);
        if (sim->time() >= nextHistory) {
            records.historyRow(*sim);
            nextHistory += scene.output.historyInterval;
            if (nextHistory <= sim->time())
                nextHistory = sim->time() + scene.output.historyInterval;
        }
        records.profilesDue(*sim);
        if (!warned && !sim->cappedWarning().empty()) {
            warned = true;
            if (options.onWarning) options.onWarning(sim->cappedWarning());
        }
        if ((sim->steps() & 63) == 0) progress(false);
    }
    times.loopSeconds = std::chrono::duration<double>(Clock::now() - loopStart).count();
    // The final state is always in the history, unless a non-finite value stopped the run inside a
    // step: that state is half-updated, and the last row written (finite) stays the last one.
    const bool brokenState =
        sim->stopped() && sim->instability()->kind == Instability::Kind::NonFinite;
    if (!brokenState) records.historyRow(*sim);
    progress(true);

    RunReport report;
    nlohmann::json& s = report.summary;
    times.wallSeconds = std::chrono::duration<double>(Clock::now() - wallStart).count();
    summarizeRun(report, scene, *sim, times);
    summarizeResults(s, scenario, *sim, brokenState ? records.lastEnergy() : sim->energy());

    if (files) {
        records.commit();
        if (sceneKind(scene.type).twoD && !brokenState) writeAutomata(dir / "automata.csv", *sim);
        writeWholeFile(dir / "summary.json", s.dump(2) + "\n");
    }
    return report;
}

} // namespace mca

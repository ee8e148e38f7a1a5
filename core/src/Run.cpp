// Run: the batch driver of one scene, with its history, profiles and summary files.
#include "mca/Run.hpp"

#include "mca/ChainProbe.hpp"
#include "mca/SceneBuilder.hpp"
#include "mca/SceneIO.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

namespace mca {

namespace fs = std::filesystem;

namespace {

constexpr const char* kResultFiles[] = {"summary.json", "history.csv", "profiles.csv", "scene.json"};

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

    auto sim = buildSimulation(scene);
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

    const auto& chain = scene.chain;
    const double d = scene.solver.automatonSize;
    const double length0 = static_cast<double>(chain.automata - 1) * d;
    ChainProbe probe(*sim, chain.drivenVelocity, d, static_cast<std::int64_t>(estimatedSteps));

    PartialFile history, profiles;
    std::int64_t lastRowStep = -1;
    auto writeHistoryRow = [&] {
        if (!history.isOpen() || lastRowStep == sim->steps()) return;
        lastRowStep = sim->steps();
        const EnergyBalance e = sim->energy();
        const double length = sim->automata.x.back() - sim->automata.x.front();
        std::fprintf(history.get(), "%.9g,%lld,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,%lld\n",
                     sim->time(), static_cast<long long>(sim->steps()), sim->dt(),
                     ChainProbe::drivenEndStress(*sim), (length0 - length) / length0, length,
                     e.kinetic, e.elastic, e.viscous, e.boundaryWork, e.relativeError(),
                     static_cast<long long>(sim->cappedAutomata()));
    };
    auto writeProfile = [&] {
        if (!profiles.isOpen()) return;
        for (std::size_t k = 0; k < sim->automata.size(); ++k)
            std::fprintf(profiles.get(), "%.9g,%zu,%.9g,%.9g,%.9g,%.9g,%.9g\n", sim->time(), k,
                         sim->automata.x0[k], sim->automata.x[k], sim->automata.vx[k],
                         chainAutomatonStrain(*sim, k), chainAutomatonPressure(*sim, k));
    };
    if (files) {
        history.open(dir / "history.csv");
        std::fputs("time_s,step,dt_s,driven_end_compressive_stress_Pa,deformation,chain_length_m,"
                   "kinetic_energy_J,elastic_energy_J,viscous_dissipation_J,boundary_work_J,"
                   "energy_balance_error,capped_automata\n",
                   history.get());
        if (!scene.output.profileTimes.empty()) {
            profiles.open(dir / "profiles.csv");
            std::fputs("time_s,automaton,x0_m,x_m,velocity_m_s,volumetric_strain,"
                       "compressive_stress_Pa\n",
                       profiles.get());
        }
    }
    std::vector<double> profileTimes = scene.output.profileTimes;
    std::sort(profileTimes.begin(), profileTimes.end());
    std::size_t nextProfile = 0;
    auto profilesDue = [&] {
        while (nextProfile < profileTimes.size() && sim->time() >= profileTimes[nextProfile]) {
            writeProfile();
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
        p.automatonStepsPerSecond = p.wallSeconds > 0 ? automata * static_cast<double>(p.steps) / p.wallSeconds : 0;
        options.onProgress(p);
    };

    const auto loopStart = Clock::now();
    while (sim->time() + 0.5 * sim->dt() < endTime && !sim->stopped()) {
        sim->step();
        if (sim->stopped()) break;
        probe.record(*sim);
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
    writeHistoryRow(); // the final state is always in the history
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

    const ChainMeasures m = probe.analyse();
    // Unmeasurable values are NaN, which nlohmann writes as null.
    s["first_plateau_stress"] = m.firstPlateauStress;
    s["wave_speed"] = m.waveSpeed;
    s["stair_period"] = m.stairPeriod;
    s["stair_levels"] = toJsonArray(m.stairLevels);
    s["stair_jump_times"] = toJsonArray(m.jumpTimes);
    s["stair_durations"] = toJsonArray(m.stairDurations);
    const double length = sim->automata.x.back() - sim->automata.x.front();
    s["final_deformation"] = (length0 - length) / length0;
    s["capped_automata"] = sim->cappedAutomata();
    const EnergyBalance e = sim->energy();
    s["energy"] = {{"kinetic", e.kinetic}, {"elastic", e.elastic}, {"viscous_dissipation", e.viscous},
                   {"boundary_work", e.boundaryWork}, {"initial", e.initial}};
    s["energy_balance_error"] = e.relativeError();

    if (files) {
        history.commit();
        profiles.commit();
        writeWholeFile(dir / "summary.json", s.dump(2) + "\n");
    }
    return report;
}

} // namespace mca

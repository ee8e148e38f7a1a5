// Run: the batch driver of one scene, with its history, profiles and summary files.
#include "mca/Run.hpp"

#include "mca/Measures.hpp"
#include "mca/SceneBuilder.hpp"
#include "mca/SceneIO.hpp"
#include "mca/SceneKind.hpp"
#include "mca/Simulation.hpp"
#include "mca/Snapshot.hpp"
#include "mca/StateArchive.hpp"
#include "mca/ThreadWait.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <omp.h>
#include <unistd.h>

namespace mca {

namespace fs = std::filesystem;

namespace {

// Every file a run may write (results.h5, its .xdmf and the checkpoints come from the results
// library through RunOptions::output): an earlier run's are refused without --overwrite.
constexpr const char* kResultFiles[] = {"summary.json", "history.csv",     "profiles.csv",
                                        "automata.csv", "scene.json",      "results.h5",
                                        "results.xdmf", "checkpoint-a.h5", "checkpoint-b.h5"};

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
        if (!f_)
            throw RunIoError("cannot write " + partial_.string() + ": " + std::strerror(errno));
    }
    // A resumed run: the partial file (or the final one of a run that got that far) cut back to
    // its first `bytes` bytes, written on from there.
    void reopen(const fs::path& finalPath, long bytes) {
        final_ = finalPath;
        partial_ = finalPath;
        partial_ += ".partial";
        std::error_code ec;
        if (!fs::exists(partial_, ec) && fs::exists(final_, ec)) fs::rename(final_, partial_);
        f_ = std::fopen(partial_.c_str(), "r+");
        if (!f_)
            throw RunSetupError("cannot resume: " + partial_.string() +
                                " is missing or cannot be written");
        if (ftruncate(fileno(f_), bytes) != 0 || std::fseek(f_, bytes, SEEK_SET) != 0)
            throw RunSetupError("cannot resume: cannot cut " + partial_.string() + " back to " +
                                std::to_string(bytes) + " bytes");
    }
    // Bytes written so far (flushed), for a checkpoint; -1 when not open.
    long tell() {
        if (!f_) return -1;
        std::fflush(f_);
        return std::ftell(f_);
    }
    bool isOpen() const { return f_ != nullptr; }
    std::FILE* get() { return f_; }
    // What went wrong writing it (a full disk, a file-size limit), or "" while every write has
    // succeeded. A buffered write fails only when its buffer is flushed: flushed here.
    std::string failure() {
        if (!f_) return {};
        errno = 0;
        if (std::fflush(f_) == 0 && !std::ferror(f_)) return {};
        return "cannot write " + partial_.string() + ": " +
               (errno != 0 ? std::strerror(errno) : "write error");
    }
    // Closes it and gives it its final name; RunIoError (the file left .partial) when a write,
    // the close or the rename fails.
    void commit() {
        if (!f_) return;
        std::string problem = failure();
        std::FILE* f = f_;
        f_ = nullptr;
        errno = 0;
        if (std::fclose(f) != 0 && problem.empty())
            problem = "cannot write " + partial_.string() + ": " + std::strerror(errno);
        if (!problem.empty()) throw RunIoError(problem);
        std::error_code ec;
        fs::rename(partial_, final_, ec);
        if (ec)
            throw RunIoError("cannot rename " + partial_.string() + " to " +
                             final_.filename().string() + ": " + ec.message());
    }

private:
    std::FILE* f_ = nullptr;
    fs::path final_, partial_;
};

// "1.42e-06 s" for a message.
std::string timeText(double t) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g s", t);
    return buf;
}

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
void writeAutomata(const fs::path& path, const Simulation& sim) {
    std::vector<double> vonMises;
    sim.vonMisesFromPairs(vonMises);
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
                     vonMises[k], a.epsP[k], automatonDamage(a, k));
    }
    f.commit();
}

// What a run writes as it goes: history.csv (from the scene's SeriesSampler, the GUI's series)
// and profiles.csv (the chain's velocity profiles at output.profile_times). Without files, no
// history row is sampled (so a recorder that samples at rows, the penetration's, sees none).
class RunRecords {
public:
    RunRecords(const SceneDesc& scene, const Simulation& sim, const fs::path& dir, bool files,
               bool resuming)
        : series_(scene, sim, static_cast<std::int64_t>(estimatedSteps(scene, sim))),
          lastEnergy_(sim.energy()), profileTimes_(scene.output.profileTimes) {
        std::sort(profileTimes_.begin(), profileTimes_.end());
        if (!files) return;
        if (resuming) return; // visitState reopens the files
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
    // largest deflection) does not depend on the outputs asked for. Returns whether a row was
    // written to history.csv.
    bool historyRow(const Simulation& sim) {
        if (lastRowStep_ == sim.steps()) return false;
        lastRowStep_ = sim.steps();
        lastEnergy_ = sim.energy(&bodies_);
        row_.clear();
        series_.sample(sim, lastEnergy_, bodies_, row_);
        if (!history_.isOpen()) return false;
        series_.writeRow(history_.get(), row_.data());
        std::fputc('\n', history_.get());
        return true;
    }
    const std::vector<std::string>& columns() const { return series_.columns(); }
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
    // The row just written (historyRow), for the results file.
    const std::vector<double>& lastRow() const { return row_; }
    std::int64_t lastRowStep() const { return lastRowStep_; }
    // What the records keep between steps, and where their files stand, for a checkpoint. On
    // load the files are cut back to where they stood.
    void visitState(StateArchive& ar, const fs::path& dir) {
        {
            StateArchive::Scope s(ar, "recorder");
            recorder().visitState(ar);
        }
        StateArchive::Scope s(ar, "records");
        ar("last_row_step", lastRowStep_);
        ar("next_profile", nextProfile_);
        {
            StateArchive::Scope e(ar, "last_energy");
            visitEnergyBalance(ar, lastEnergy_);
        }
        std::int64_t historyBytes = history_.tell(), profileBytes = profiles_.tell();
        ar("history_bytes", historyBytes);
        ar("profile_bytes", profileBytes);
        if (ar.saving()) return;
        if (historyBytes >= 0) history_.reopen(dir / "history.csv", historyBytes);
        if (profileBytes >= 0) profiles_.reopen(dir / "profiles.csv", profileBytes);
    }
    void commit() {
        history_.commit();
        profiles_.commit();
    }
    // A failed write of history.csv or profiles.csv, or "".
    std::string failure() {
        std::string f = history_.failure();
        return f.empty() ? profiles_.failure() : f;
    }

private:
    SeriesSampler series_;
    PartialFile history_, profiles_;
    std::vector<double> row_;
    std::int64_t lastRowStep_ = -1;
    EnergyBalance lastEnergy_;
    BodyEnergies bodies_; // the row's energies per body (scratch kept between rows)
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
    s["threads"] = omp_get_max_threads();   // the solver's, for this run
    s["thread_wait"] = threadWaitSetting(); // what they do at a barrier (mca/ThreadWait.hpp)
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
    // The failure strain each material's pairs use at this d: failure_strain plus the crack
    // band's share of fracture_energy (docs/formulation.md 3.2).
    nlohmann::json failureStrains = nlohmann::json::object();
    for (const auto& m : sim.materials)
        if (m.failureStrain > 0.0) failureStrains[m.name] = m.failureStrain;
    if (!failureStrains.empty()) s["failure_strain_at_d"] = failureStrains;
}

// The frame of the state now: the fields of automata.csv, float32.
FrameData captureFrame(const Simulation& sim) {
    const Automata& a = sim.automata;
    const std::size_t n = a.size();
    FrameData f;
    f.step = sim.steps();
    f.time = sim.time();
    f.fields.reserve(6); // field() hands out references into it
    auto field = [&](const char* name, const char* unit, int components) -> std::vector<float>& {
        FrameField& ff = f.fields.emplace_back();
        ff.name = name;
        ff.unit = unit;
        ff.components = components;
        ff.values.resize(n * static_cast<std::size_t>(components));
        return ff.values;
    };
    // The von Mises stress as the pairs transmit it, as automata.csv has it (not the step's own,
    // the return's, which leaves the geometric part out at surfaces and broken pairs).
    const bool twoD = !sim.config.oneDimensional;
    std::vector<double> vonMises;
    if (twoD) sim.vonMisesFromPairs(vonMises);
    std::vector<double> pressure;
    if (!twoD) pairPressure(sim, pressure);
    auto& pos = field("position", "m", 2);
    auto& vel = field("velocity", "m/s", 2);
    auto& p = field("pressure", "Pa", 1);
    auto& vm = field("von_mises", "Pa", 1);
    auto& ep = field("plastic_strain", "", 1);
    auto& dm = field("damage", "", 1);
    // The chain has no response state of its own (its arrays of the 2D fields are empty): 0.
    auto at = [n](const std::vector<double>& v, std::size_t k) {
        return static_cast<float>(v.size() == n ? v[k] : 0.0);
    };
    for (std::size_t k = 0; k < n; ++k) {
        pos[2 * k] = at(a.x, k);
        pos[2 * k + 1] = at(a.y, k);
        vel[2 * k] = at(a.vx, k);
        vel[2 * k + 1] = at(a.vy, k);
        p[k] = twoD ? -at(a.sigmaM, k) : static_cast<float>(pressure[k]);
        vm[k] = at(vonMises, k);
        ep[k] = at(a.epsP, k);
        dm[k] = static_cast<float>(twoD ? automatonDamage(a, k) : 0.0);
    }
    return f;
}

RunStatic captureStatic(const Simulation& sim, const std::string& sceneJson,
                        const std::vector<std::string>& columns) {
    RunStatic st;
    st.sceneJson = sceneJson;
    st.version = solverVersion();
    const Automata& a = sim.automata;
    st.body.assign(a.body.begin(), a.body.end());
    st.material.assign(a.material.begin(), a.material.end());
    st.radius.assign(a.size(), 0.5 * sim.config.referenceSize);
    st.bodyNames = sim.bodyNames;
    for (const MaterialModel& m : sim.materials) st.materialNames.push_back(m.name);
    const std::size_t lattice = sim.pairs.size() - sim.contactPairs();
    st.pairI.assign(sim.pairs.i.begin(),
                    sim.pairs.i.begin() + static_cast<std::ptrdiff_t>(lattice));
    st.pairJ.assign(sim.pairs.j.begin(),
                    sim.pairs.j.begin() + static_cast<std::ptrdiff_t>(lattice));
    st.historyColumns = columns;
    return st;
}

// A resumed run's directory: it must hold the run's scene; the files of its end (the summary,
// automata.csv) go first, so that nothing looks complete mid-run.
void prepareResumeDir(const std::string& outDir) {
    const fs::path dir(outDir);
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw RunSetupError("--resume " + outDir + ": not a directory");
    fs::remove(dir / "summary.json", ec);
    fs::remove(dir / "automata.csv", ec);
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
    // Writable? (Checked by writing: permissions alone do not say it for root or a read-only
    // mount.)
    {
        const fs::path probe = dir / ".mca-write-test.partial";
        std::FILE* f = std::fopen(probe.c_str(), "w");
        if (!f)
            throw RunSetupError("--out " + outDir +
                                ": cannot write into the directory: " + std::strerror(errno));
        std::fclose(f);
        fs::remove(probe, ec);
    }
    // The old summary goes first, so that nothing in the directory looks complete mid-run.
    for (const char* name : kResultFiles) fs::remove(dir / name, ec);
}

void summarizeResults(nlohmann::json& s, SceneRecorder& recorder, const Simulation& sim,
                      const EnergyBalance& energy) {
    recorder.summarize(s, sim);
    // Why the run ended: at its end time, or earlier once its outcome was decided (a scene that
    // asks for it, penetration.stop_when_decided), or unstable.
    const std::string why = recorder.decided();
    s["ended_by"] = sim.stopped() ? "instability" : why.empty() ? "end_time" : why;
    s["capped_automata"] = sim.cappedAutomata();
    summarizeEnergy(s, energy);
}

bool isMachineSummaryKey(std::string_view key) {
    return key == "wall_seconds" || key == "automaton_steps_per_second" || key == "stage_seconds" ||
           key.starts_with("stage_seconds.") || key == "threads" || key == "thread_wait";
}

RunReport runScene(const SceneDesc& scene, const RunOptions& options) {
    using Clock = std::chrono::steady_clock;
    const auto wallStart = Clock::now();
    const bool resuming = options.resume != nullptr;
    if (resuming)
        prepareResumeDir(options.outDir);
    else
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
    RunOutput* output = files ? options.output : nullptr;
    const std::string sceneJson = sceneToJson(scene);
    if (files && !resuming) writeWholeFile(dir / "scene.json", sceneJson);
    RunRecords records(scene, *sim, dir, files, resuming);
    SceneRecorder& scenario = records.recorder();

    double nextHistory = scene.output.historyInterval;
    const double frameInterval = scene.output.frameIntervalFor(endTime);
    double nextFrame = frameInterval;
    std::int64_t frames = 0, historyRows = 0, brokenEvents = 0, lastFrameStep = -1;
    RunTimes times;
    times.dtInitial = sim->dt();
    double loopBefore = 0.0, wallBefore = 0.0; // of the run before a resume
    bool warned = false;

    // Everything a checkpoint holds, saved and loaded by the same list: the scene it is of, the
    // solver's state, the records' and this loop's.
    auto visitRun = [&](StateArchive& ar) {
        std::string json = sceneJson;
        ar("scene_json", json);
        if (!ar.saving() && json != sceneJson)
            throw RunSetupError("cannot resume: the checkpoint in " + options.outDir +
                                " is of another scene");
        sim->visitState(ar);
        // The loaded state's bits must be the saved state's (a damaged or misread checkpoint).
        std::uint64_t hash = sim->stateHash();
        ar("state_hash", hash);
        if (!ar.saving() && hash != sim->stateHash())
            throw RunSetupError("cannot resume: the state loaded from the checkpoint in " +
                                options.outDir + " is not the state saved (its hash differs)");
        records.visitState(ar, dir);
        StateArchive::Scope s(ar, "run");
        ar("next_history", nextHistory);
        ar("next_frame", nextFrame);
        ar("last_frame_step", lastFrameStep);
        ar("warned", warned);
        ar("time_step_initial", times.dtInitial);
        ar("loop_seconds", loopBefore);
        ar("wall_seconds", wallBefore);
        ar("frames", frames);
        ar("history_rows", historyRows);
        ar("broken_events", brokenEvents);
    };

    // The lattice pairs that broke, as events with their step (scanned only in a step that
    // broke some).
    const std::size_t latticePairs = sim->pairs.size() - sim->contactPairs();
    std::vector<std::uint8_t> knownBroken;
    std::int64_t brokenSoFar = 0;
    std::vector<std::int32_t> brokeNow;
    auto noteBroken = [&]() {
        if (!output || sim->brokenPairs() == brokenSoFar) return;
        const auto count = static_cast<std::size_t>(sim->brokenPairs() - brokenSoFar);
        brokenSoFar = sim->brokenPairs();
        brokeNow.clear();
        // The step's own list where it holds every new break (always, after each step); a scan
        // of all lattice pairs otherwise. In pair order either way.
        const std::vector<std::int32_t>& inStep = sim->brokenInStep();
        if (inStep.size() == count) {
            for (const std::int32_t k : inStep)
                if (!knownBroken[static_cast<std::size_t>(k)]) {
                    knownBroken[static_cast<std::size_t>(k)] = 1;
                    brokeNow.push_back(k);
                }
        } else {
            for (std::size_t k = 0; k < latticePairs; ++k)
                if (!knownBroken[k] && sim->pairs.state[k] == PairState::Unlinked) {
                    knownBroken[k] = 1;
                    brokeNow.push_back(static_cast<std::int32_t>(k));
                }
        }
        if (brokeNow.empty()) return;
        output->broken(brokeNow, sim->steps(), sim->time());
        brokenEvents += static_cast<std::int64_t>(brokeNow.size());
    };
    auto frame = [&]() {
        if (!output || lastFrameStep == sim->steps()) return;
        lastFrameStep = sim->steps();
        output->frame(captureFrame(*sim));
        ++frames;
    };
    auto historyRow = [&]() {
        if (!records.historyRow(*sim)) return;
        ++historyRows;
        if (output) output->historyRow(records.lastRow());
    };
    auto checkpoint = [&]() {
        if (!output) return;
        StateImage image;
        StateArchive ar(StateArchive::Mode::Save, image);
        visitRun(ar);
        output->checkpoint(std::move(image), sim->steps(), sim->time());
    };

    if (resuming) {
        if (output) output->resume(*options.resume, records.columns());
        StateImage& image = const_cast<StateImage&>(*options.resume); // Load only reads it
        StateArchive ar(StateArchive::Mode::Load, image);
        try {
            visitRun(ar);
        } catch (const StateArchiveError& e) {
            throw RunSetupError("cannot resume from the checkpoint in " + options.outDir + ": " +
                                e.what());
        }
    } else {
        historyRow();
        if (output) {
            RunStatic st = captureStatic(*sim, sceneJson, records.columns());
            st.firstFrame = captureFrame(*sim);
            output->begin(std::move(st));
            lastFrameStep = sim->steps();
            frames = 1;
        }
        records.profilesDue(*sim);
    }
    if (output) {
        knownBroken.assign(latticePairs, 0);
        for (std::size_t k = 0; k < latticePairs; ++k)
            knownBroken[k] = sim->pairs.state[k] == PairState::Unlinked;
        brokenSoFar = sim->brokenPairs();
    }
    const double loopSecondsBefore = loopBefore, wallSecondsBefore = wallBefore;
    const auto checkpointEvery = std::chrono::duration<double>(scene.output.checkpointInterval);
    auto nextCheckpoint = Clock::now() + checkpointEvery;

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

    std::string failure;
    bool interrupted = false;
    const auto loopStart = Clock::now();
    while (!reachedEndTime(*sim, endTime) && !sim->stopped() && scenario.decided().empty()) {
        sim->step();
        if (sim->stopped()) break;
        scenario.everyStep(*sim);
        noteBroken();
        if (sim->time() >= nextHistory) {
            historyRow();
            nextHistory += scene.output.historyInterval;
            if (nextHistory <= sim->time())
                nextHistory = sim->time() + scene.output.historyInterval;
        }
        if (sim->time() >= nextFrame) {
            frame();
            nextFrame += frameInterval;
            if (nextFrame <= sim->time()) nextFrame = sim->time() + frameInterval;
        }
        records.profilesDue(*sim);
        if (!warned && !sim->cappedWarning().empty()) {
            warned = true;
            if (options.onWarning) options.onWarning(sim->cappedWarning());
        }
        if ((sim->steps() & 63) == 0) {
            progress(false);
            if (files) failure = records.failure();
            if (output && failure.empty()) failure = output->failure();
            if (!failure.empty()) break;
        }
        if (output && scene.output.checkpointInterval > 0 && Clock::now() >= nextCheckpoint) {
            loopBefore =
                loopSecondsBefore + std::chrono::duration<double>(Clock::now() - loopStart).count();
            wallBefore =
                wallSecondsBefore + std::chrono::duration<double>(Clock::now() - wallStart).count();
            checkpoint();
            nextCheckpoint = Clock::now() + checkpointEvery;
        }
        if (options.stopRequested && options.stopRequested() && !reachedEndTime(*sim, endTime) &&
            scenario.decided().empty()) {
            interrupted = true;
            break;
        }
    }
    times.loopSeconds =
        loopSecondsBefore + std::chrono::duration<double>(Clock::now() - loopStart).count();
    // The final state is always in the history, unless a non-finite value stopped the run inside a
    // step: that state is half-updated, and the last row written (finite) stays the last one.
    const bool brokenState =
        sim->stopped() && sim->instability()->kind == Instability::Kind::NonFinite;
    if (interrupted && !sim->stopped()) {
        // Stopped on request after a whole step: a checkpoint of it, and the files as a killed
        // run leaves them (no extra history row or frame, so that --resume gives the bits and
        // the files of the uninterrupted run); no summary.json, nothing looks complete.
        progress(true);
        if (files && failure.empty()) failure = records.failure();
        if (output && failure.empty()) {
            loopBefore = times.loopSeconds;
            wallBefore =
                wallSecondsBefore + std::chrono::duration<double>(Clock::now() - wallStart).count();
            checkpoint();
            output->finish(false, sim->stateHash());
            failure = output->failure();
        }
        if (!failure.empty())
            throw RunIoError("the run was interrupted at t = " + timeText(sim->time()) +
                             " and could not write its checkpoint: " + failure);
        RunReport report;
        times.wallSeconds =
            wallSecondsBefore + std::chrono::duration<double>(Clock::now() - wallStart).count();
        summarizeRun(report, scene, *sim, times);
        report.status = RunReport::Status::Interrupted;
        report.summary["status"] = "interrupted";
        return report;
    }
    if (!brokenState && failure.empty()) historyRow();
    if (files && failure.empty()) failure = records.failure();
    progress(true);
    if (output && failure.empty()) {
        if (!sim->stopped()) { // the end: resumable (to nothing) and the last frame
            loopBefore = times.loopSeconds;
            wallBefore =
                wallSecondsBefore + std::chrono::duration<double>(Clock::now() - wallStart).count();
            checkpoint();
        }
        if (!brokenState) {
            frame();
        }
        output->finish(true, sim->stateHash());
        failure = output->failure();
    }
    if (!failure.empty())
        throw RunIoError("the run stopped at t = " + timeText(sim->time()) + ": " + failure +
                         " (the files are left under their .partial names; the last complete "
                         "checkpoint can be resumed)");

    RunReport report;
    nlohmann::json& s = report.summary;
    times.wallSeconds =
        wallSecondsBefore + std::chrono::duration<double>(Clock::now() - wallStart).count();
    summarizeRun(report, scene, *sim, times);
    summarizeResults(s, scenario, *sim, brokenState ? records.lastEnergy() : sim->energy());

    if (files) {
        records.commit();
        if (sceneKind(scene.type).twoD && !brokenState) writeAutomata(dir / "automata.csv", *sim);
        writeWholeFile(dir / "summary.json", s.dump(2) + "\n");
    }
    return report;
}

const char* solverVersion() {
    return MCA_VERSION;
}

} // namespace mca

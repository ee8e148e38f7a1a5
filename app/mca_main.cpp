// mca: the command-line solver (docs/architecture.md "Command-line contract").
//
//   mca run SCENE.json [--out DIR] [--set KEY=VALUE ...] [--threads N] [--profile-times T,...]
//           [--image FILE.png [--image-field NAME]] [--max-memory SIZE]
//   mca run [SCENE.json] --resume DIR      continue a stopped or killed run from its checkpoint
//   mca export DIR [--vtp OUTDIR] [--xdmf]  results.h5 as VTK XML PolyData + .pvd, or its .xdmf
//   mca validate SCENE.json [--set KEY=VALUE ...]
//   mca bench [NAME] [--csv FILE] [--quick] [--out DIR]
//   mca study STUDY.json --out DIR [--jobs N] [--set KEY=VALUE ...] [--mpi]   (docs/studies.md)
//
// Exit codes: 0 success, 2 invalid input (the message names the field; also a scene that needs more
// memory than the machine has or --max-memory allows), 3 the run became unstable (the message says
// where and when; the files written so far stay valid); for a study, 3 when some of its runs failed
// or became unstable; 1 the run's files could not be written (a full disk, the directory gone;
// nothing is left looking complete), 130/143 stopped by SIGINT/SIGTERM after a whole step (a
// checkpoint of it written: --resume continues).
#include "Bench.hpp"
#include "Mpi.hpp"
#include "RunImage.hpp"
#include "Runner.hpp"

#include "mca/Measures.hpp"
#include "mca/Resources.hpp"
#include "mca/Run.hpp"
#include "mca/SceneBuilder.hpp"
#include "mca/SceneIO.hpp"
#include "mca/ThreadWait.hpp"

#include "Results.hpp"

#include <CLI/CLI.hpp>
#include <omp.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

constexpr int kExitOk = 0;
constexpr int kExitInvalid = 2;
constexpr int kExitIo = 1;

// The signal that asked the run to stop (SIGINT, SIGTERM), 0 while none has. The first one stops
// the run after its current step; the handler is reset, so a second one ends the process at once.
volatile std::sig_atomic_t gStopSignal = 0;

extern "C" void onStopSignal(int sig) {
    gStopSignal = sig;
}

void installStopHandlers() {
    struct sigaction sa {};
    sa.sa_handler = onStopSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
}

// A scene given by the name of a shipped one ("penetration", "chain-linear.json") that is not a
// file here: the shipped file (mca::resourceDir(): the installed package's or the source tree's).
std::string resolveScene(const std::string& path) {
    std::error_code ec;
    if (path.empty() || path.find('/') != std::string::npos || std::filesystem::exists(path, ec))
        return path;
    for (const std::string& name : {path, path + ".json"}) {
        const auto shipped = std::filesystem::path(mca::resourceDir()) / "scenes" / name;
        if (std::filesystem::is_regular_file(shipped, ec)) return shipped.string();
    }
    return path;
}

// Whether the scene fits in memory (--max-memory, else what the machine has); says why not.
bool memoryFits(const std::string& scenePath, const mca::SceneDesc& scene, double maxMemory) {
    const auto problem = mca::memoryProblem(scene, maxMemory);
    if (problem) std::fprintf(stderr, "mca: %s: %s\n", scenePath.c_str(), problem->c_str());
    return !problem;
}

std::string formatDuration(double s) {
    char buf[32];
    if (!std::isfinite(s) || s < 0) return "?";
    if (s < 60) std::snprintf(buf, sizeof buf, "%.0f s", s);
    else if (s < 3600) std::snprintf(buf, sizeof buf, "%dm%02ds", int(s) / 60, int(s) % 60);
    else std::snprintf(buf, sizeof buf, "%dh%02dm", int(s) / 3600, (int(s) / 60) % 60);
    return buf;
}

// A bar with ETA on a terminal; a plain line every 10 % of the simulated time otherwise.
class ProgressPrinter {
public:
    ProgressPrinter() : tty_(isatty(fileno(stderr)) != 0) {}
    void operator()(const mca::RunProgress& p) {
        last_ = p;
        haveLast_ = true;
        show(p, p.endTime > 0 ? std::min(1.0, p.time / p.endTime) : 1.0);
    }
    // The run completed: the solver stops within half a time step of the end time, so the last
    // report may fall just short of it; say 100 % all the same.
    void completed() {
        if (haveLast_) show(last_, 1.0);
    }
    void finish() {
        if (dirty_) std::fputc('\n', stderr);
        dirty_ = false;
    }

private:
    void show(const mca::RunProgress& p, double frac) {
        const double eta = frac > 0 ? p.wallSeconds * (1 - frac) / frac : NAN;
        if (tty_) {
            constexpr int width = 30;
            const int filled = static_cast<int>(frac * width);
            std::fprintf(stderr, "\r[%.*s%.*s] %5.1f%%  t = %.4g s  step %lld  %.3g Mas/s  ETA %s   ",
                         filled, "##############################", width - filled,
                         "..............................", 100 * frac, p.time,
                         static_cast<long long>(p.steps), p.automatonStepsPerSecond / 1e6,
                         formatDuration(eta).c_str());
            dirty_ = true;
        } else {
            const int decile = static_cast<int>(frac * 10 + 1e-9);
            if (decile <= lastDecile_) return;
            lastDecile_ = decile;
            std::fprintf(stderr, "progress %3d%%  t = %.6g s  step %lld  %.3g Mas/s  ETA %s\n",
                         decile * 10, p.time, static_cast<long long>(p.steps),
                         p.automatonStepsPerSecond / 1e6, formatDuration(eta).c_str());
        }
    }

    bool tty_;
    bool dirty_ = false;
    int lastDecile_ = -1;
    mca::RunProgress last_;
    bool haveLast_ = false;
};

std::string joinTimes(const std::vector<double>& t) {
    std::string s = "[";
    for (std::size_t k = 0; k < t.size(); ++k) {
        char buf[40];
        std::snprintf(buf, sizeof buf, "%s%.17g", k ? "," : "", t[k]);
        s += buf;
    }
    return s + "]";
}

int cmdRun(std::string scenePath, std::vector<std::string> overrides, std::string out,
           bool overwrite, const std::vector<double>& profileTimes, const std::string& image,
           const std::string& imageField, const std::string& resumeDir, double maxMemory) {
    if (!profileTimes.empty()) overrides.push_back("output.profile_times=" + joinTimes(profileTimes));
    // --resume DIR: the run of DIR, from its newest checkpoint, with its own scene unless one is
    // given (which must then be the same scene, resolved).
    std::optional<mca::results::Checkpoint> checkpoint;
    if (!resumeDir.empty()) {
        if (!out.empty() && out != resumeDir) {
            std::fprintf(stderr,
                         "mca: --resume %s continues that run in that directory; "
                         "--out %s cannot be another one\n",
                         resumeDir.c_str(), out.c_str());
            return kExitInvalid;
        }
        out = resumeDir;
        if (scenePath.empty()) scenePath = resumeDir + "/scene.json";
        checkpoint = mca::results::loadCheckpoint(resumeDir);
    } else if (scenePath.empty()) {
        std::fprintf(stderr, "mca: run: a scene file is required (or --resume DIR)\n");
        return kExitInvalid;
    } else {
        scenePath = resolveScene(scenePath);
    }
    const mca::SceneDesc scene = mca::loadScene(scenePath, overrides);
    if (checkpoint && checkpoint->sceneJson != mca::sceneToJson(scene)) {
        std::fprintf(stderr,
                     "mca: --resume %s: its checkpoint (%s, step %lld) is of another scene than "
                     "%s; resume it with its own scene (%s/scene.json, the default)\n",
                     resumeDir.c_str(), checkpoint->path.c_str(),
                     static_cast<long long>(checkpoint->step), scenePath.c_str(),
                     resumeDir.c_str());
        return kExitInvalid;
    }
    if (!memoryFits(scenePath, scene, maxMemory)) return kExitInvalid;
    // --image: checked before the run (no long run for a picture that cannot be made), drawn by
    // mca-studio's offscreen mode after it (RunImage.hpp).
    mca::cli::ImageCheck imageCheck;
    if (!image.empty()) {
        imageCheck = mca::cli::checkImageRequest(image, imageField, overwrite);
        if (imageCheck.exitCode != 0) {
            std::fprintf(stderr, "mca: %s\n", imageCheck.message.c_str());
            return imageCheck.exitCode;
        }
    }
    auto renderImage = [&](int runCode) {
        if (image.empty()) return runCode;
        const int rc = mca::cli::renderRunImage(imageCheck, scene, out.empty() ? "" : out + "/scene.json",
                                                image, imageField, overwrite);
        return runCode != kExitOk ? runCode : rc;
    };
    ProgressPrinter printer;
    mca::RunOptions options;
    options.outDir = out;
    options.overwrite = overwrite;
    std::unique_ptr<mca::results::ResultsWriter> writer;
    if (!out.empty()) {
        writer = std::make_unique<mca::results::ResultsWriter>(out);
        options.output = writer.get();
    }
    if (checkpoint) {
        options.resume = &checkpoint->image;
        std::fprintf(stderr, "mca: resuming %s from %s: step %lld, t = %.6g s\n", out.c_str(),
                     checkpoint->path.c_str(), static_cast<long long>(checkpoint->step),
                     checkpoint->time);
    }
    options.onProgress = [&](const mca::RunProgress& p) { printer(p); };
    options.onWarning = [&](const std::string& w) {
        printer.finish();
        std::fprintf(stderr, "%s\n", w.c_str());
    };
    options.stopRequested = [] { return gStopSignal != 0; };
    installStopHandlers();
    const mca::RunReport report = mca::runScene(scene, options);
    writer.reset(); // results.h5 closed
    if (report.status == mca::RunReport::Status::Interrupted) {
        printer.finish();
        const int sig = gStopSignal;
        const auto& s = report.summary;
        std::fprintf(
            stderr, "mca: %s: stopped by %s at t = %.6g s (step %lld of about %.3g s)\n",
            scenePath.c_str(), sig == SIGINT ? "SIGINT" : "SIGTERM", s["final_time"].get<double>(),
            static_cast<long long>(s["steps"].get<std::int64_t>()), s["end_time"].get<double>());
        if (!out.empty())
            std::fprintf(stderr,
                         "mca: the results up to that step are in %s (a checkpoint of it; "
                         "history.csv.partial, results.h5; no summary.json: the run is not "
                         "finished); continue it with: mca run --resume %s\n",
                         out.c_str(), out.c_str());
        return 128 + (sig == SIGINT ? SIGINT : SIGTERM);
    }
    if (report.status == mca::RunReport::Status::Completed) printer.completed();
    printer.finish();
    if (!out.empty()) { // ParaView's view of results.h5, beside it
        const std::string h5 = out + "/" + mca::results::kResultsFile;
        mca::results::writeXdmf(h5, out + "/" + mca::results::kXdmfFile);
    }
    const auto& s = report.summary;
    if (report.status == mca::RunReport::Status::Unstable) {
        std::fprintf(stderr, "mca: %s: %s\n", scenePath.c_str(), report.message.c_str());
        if (!out.empty()) std::fprintf(stderr, "mca: results up to the stop are in %s\n", out.c_str());
        return renderImage(report.exitCode());
    }
    std::printf("%s: completed %lld steps, %zu automata, %.3g s wall, %.3g automaton-steps/s\n",
                scenePath.c_str(), static_cast<long long>(s["steps"].get<std::int64_t>()),
                s["automata"].get<std::size_t>(), s["wall_seconds"].get<double>(),
                s["automaton_steps_per_second"].get<double>());
    auto num = [&](const char* key) {
        return s[key].is_number() ? s[key].get<double>() : NAN;
    };
    // The scene type's key results, as they are named in summary.json.
    const char* keys[] = {"wave_speed", "first_plateau_stress", "stair_period", "driven_end_stress",
                          "velocity_drop_ratio", "length_loss_ratio", "residual_velocity",
                          "residual_length", "max_lateral_deflection", "entry_lip_height",
                          "exit_lip_height", "tate_residual_velocity", "tate_residual_length",
                          "energy_balance_error"};
    std::string line;
    for (const char* k : keys) {
        if (!s.contains(k)) continue;
        char buf[96];
        std::snprintf(buf, sizeof buf, "%s%s %.6g", line.empty() ? "  " : ", ", k, num(k));
        line += buf;
    }
    if (s.contains("perforated")) line += s["perforated"].get<bool>() ? ", perforated" : ", not perforated";
    std::printf("%s\n", line.c_str());
    if (!out.empty()) std::printf("  results in %s\n", out.c_str());
    std::fflush(stdout);
    return renderImage(kExitOk);
}

int cmdExport(const std::string& dir, const std::string& vtpDir, bool xdmf) {
    const std::string h5 = dir + "/" + mca::results::kResultsFile;
    if (vtpDir.empty() && !xdmf) {
        std::fprintf(stderr, "mca: export: say what to write: --vtp OUTDIR or --xdmf\n");
        return kExitInvalid;
    }
    if (xdmf) {
        mca::results::writeXdmf(h5, dir + "/" + mca::results::kXdmfFile);
        std::printf("%s/%s\n", dir.c_str(), mca::results::kXdmfFile);
    }
    if (!vtpDir.empty()) {
        const std::size_t n = mca::results::exportVtp(h5, vtpDir);
        std::printf("%zu frames in %s (results.pvd)\n", n, vtpDir.c_str());
    }
    return kExitOk;
}

int cmdValidate(const std::string& scenePath, const std::vector<std::string>& overrides,
                double maxMemory) {
    const mca::SceneDesc scene = mca::loadScene(resolveScene(scenePath), overrides);
    if (!memoryFits(scenePath, scene, maxMemory)) return kExitInvalid;
    const auto sim = mca::buildSimulation(scene);
    const double steps = mca::estimatedSteps(scene, *sim);
    std::printf("%s: valid %s scene \"%s\": %zu automata, %zu pairs, dt = %.4g s, about %.3g steps, "
                "about %s of memory\n",
                scenePath.c_str(), mca::toString(scene.type), scene.name.c_str(),
                sim->automata.size(), sim->pairs.size(), sim->dt(), steps,
                mca::formatBytes(mca::estimateMemory(scene).bytes).c_str());
    if (const auto problem = mca::stepBudgetProblem(scene, *sim)) {
        std::fprintf(stderr, "mca: %s: %s\n", scenePath.c_str(), problem->c_str());
        return kExitInvalid;
    }
    return kExitOk;
}

} // namespace

int main(int argc, char** argv) {
    mca::boundThreadSpinning(argv); // before anything else: it may execute the program again
    CLI::App app{"mca: Movable Cellular Automaton solver for high-rate loading (MCA Studio)"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "mca 0.1.0");

    std::string scenePath, outDir, csvPath, benchName, image, imageField = "pressure";
    std::string resumeDir, exportDir, vtpDir;
    bool xdmf = false;
    std::vector<std::string> overrides;
    std::vector<double> profileTimes;
    bool overwrite = false, quick = false;
    int threads = 0;

    CLI::App* run = app.add_subcommand("run", "Run a scene to its end time");
    run->add_option("scene", scenePath,
                    "Scene file (JSON), or the name of a shipped scene (penetration, ...); with "
                    "--resume, DIR/scene.json by default");
    run->add_option("--resume", resumeDir,
                    "Continue the run in DIR from its newest checkpoint (bit for bit)");
    run->add_option("--out", outDir, "Directory for scene.json, summary.json, history.csv");
    run->add_option("--set", overrides, "Override a scene field by dotted path: KEY=VALUE")
        ->allow_extra_args(false);
    run->add_option("--threads", threads, "Solver threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    run->add_option("--profile-times", profileTimes,
                    "Write the chain's velocity profile at these times (s) to profiles.csv")
        ->delimiter(',')
        ->check(CLI::Range(0.0, 1e3));
    run->add_flag("--overwrite", overwrite, "Replace the results of an earlier run in --out");
    run->add_option("--image", image, "Also write a PNG of the final state (drawn by mca-studio)");
    run->add_option("--image-field", imageField, "Field the --image is coloured by (default: pressure)");
    std::string maxMemoryText;
    auto checkSize = [](const std::string& t) -> std::string {
        return mca::parseByteSize(t) ? ""
                                     : "not a size: " + t + " (expected e.g. 512M, 4G, 1.5GiB)";
    };
    run->add_option("--max-memory", maxMemoryText,
                    "Refuse a scene whose memory estimate exceeds SIZE (e.g. 4G; default: what "
                    "the machine has available)")
        ->check(checkSize);

    CLI::App* validate = app.add_subcommand("validate", "Check a scene without running it");
    validate->add_option("scene", scenePath, "Scene file (JSON)")->required();
    validate->add_option("--set", overrides, "Override a scene field by dotted path: KEY=VALUE")
        ->allow_extra_args(false);
    validate->add_option("--max-memory", maxMemoryText, "As mca run --max-memory")
        ->check(checkSize);

    CLI::App* exp = app.add_subcommand("export", "Export a run's results.h5 (ParaView, OVITO)");
    exp->add_option("dir", exportDir, "Run directory (holding results.h5)")->required();
    exp->add_option("--vtp", vtpDir, "Write VTK XML PolyData per frame and results.pvd here");
    exp->add_flag("--xdmf", xdmf, "(Re)write DIR/results.xdmf");

    CLI::App* bench = app.add_subcommand("bench", "Run benchmark suites and print their tables");
    bench->add_option("name", benchName, "Suite: " + mca::bench::suiteNames() + " (default: all)");
    bench->add_option("--csv", csvPath, "Also write the table as CSV to this file");
    bench->add_flag("--quick", quick, "Fewer and smaller cases (a smoke run)");
    bench->add_option("--threads", threads, "Solver threads")->check(CLI::Range(1, 1024));
    mca::bench::Options benchOptions;
    bench->add_option(
        "--scene", benchOptions.scene,
        "table1, sensitivity, work-precision: base penetration scene (default: the shipped one)");
    bench->add_option("--set", benchOptions.overrides,
                      "table1, sensitivity, work-precision: override a field of the base scene");
    bench
        ->add_option("--seeds", benchOptions.seeds,
                     "table1, sensitivity, work-precision: scatter seeds per case")
        ->check(CLI::Range(1, 1000));
    bench
        ->add_option(
            "--jobs", benchOptions.jobs,
            "table1, sensitivity, work-precision: runs in parallel (default: one per core)")
        ->check(CLI::Range(1, 256));
    bench->add_option("--out", benchOptions.outDir,
                      "table1, sensitivity, work-precision, stability: directory for each run's "
                      "files (default out/bench-NAME)");
    bench->add_option("--scenes", benchOptions.randomScenes,
                      "stability: random scenes (default 1000, 50 with --quick)")
        ->check(CLI::Range(1, 10000000));
    bench->add_option("--steps", benchOptions.steps, "throughput: steps per case (default: per scene)")
        ->check(CLI::Range(1LL, 100000000LL));
    bench
        ->add_option("--cases", benchOptions.cases,
                     "work-precision: the cases to run, of chain, plate-impact, penetration "
                     "(default: all)")
        ->delimiter(',');
    bench->add_flag("--scaling", benchOptions.scaling,
                    "throughput: the scaling table instead (automata 1e4 to 1e6, 1 and 2 threads)");

    CLI::App* studyCmd =
        app.add_subcommand("study", "Run a study: a sweep, seeds, a ballistic limit");
    mca::study::StudyOptions studyOptions;
    bool mpi = false;
    studyCmd->add_option("study", studyOptions.studyFile, "Study file (JSON, docs/studies.md)")
        ->required();
    studyCmd
        ->add_option("--out", studyOptions.outDir,
                     "Directory of the study (a rerun keeps its finished runs)")
        ->required();
    studyCmd
        ->add_option("--jobs", studyOptions.jobs, "Runs at once, one core each (default: cores)")
        ->check(CLI::Range(1, 4096));
    studyCmd
        ->add_option("--threads", studyOptions.threads, "Solver threads of each run (default 1)")
        ->check(CLI::Range(1, 1024));
    studyCmd
        ->add_option("--set", studyOptions.sets, "Override a field of the base scene: KEY=VALUE")
        ->allow_extra_args(false);
    studyCmd->add_flag("--mpi", mpi, "Hand the runs out over MPI (under mpirun; rank 0 leads)");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        return rc == 0 ? kExitOk : kExitInvalid;
    }
    if (threads > 0) omp_set_num_threads(threads);
    // A file-size limit (ulimit -f) makes a write fail with EFBIG, reported like a full disk,
    // instead of killing the process.
    std::signal(SIGXFSZ, SIG_IGN);
    const double maxMemory = maxMemoryText.empty() ? 0.0 : *mca::parseByteSize(maxMemoryText);

    try {
        if (*run)
            return cmdRun(scenePath, overrides, outDir, overwrite, profileTimes, image, imageField,
                          resumeDir, maxMemory);
        if (*exp) return cmdExport(exportDir, vtpDir, xdmf);
        if (*studyCmd) {
            const auto callbacks = mca::study::terminalCallbacks();
            return mpi ? mca::study::runStudyMpi(studyOptions, callbacks)
                       : mca::study::runStudy(studyOptions, callbacks);
        }
        if (*validate) return cmdValidate(scenePath, overrides, maxMemory);
        if (*bench) {
            benchOptions.name = benchName;
            benchOptions.csvPath = csvPath;
            benchOptions.quick = quick;
            benchOptions.threads = threads;
            return mca::bench::run(benchOptions);
        }
    } catch (const mca::study::StudyError& e) {
        std::fprintf(stderr, "mca: %s\n", e.what());
        return kExitInvalid;
    } catch (const mca::SceneError& e) {
        std::fprintf(stderr, "mca: %s\n", e.what());
        return kExitInvalid;
    } catch (const mca::results::ResultsError& e) {
        std::fprintf(stderr, "mca: %s\n", e.what());
        return kExitInvalid;
    } catch (const mca::RunSetupError& e) {
        std::fprintf(stderr, "mca: %s\n", e.what());
        return kExitInvalid;
    } catch (const mca::RunIoError& e) {
        std::fprintf(stderr, "mca: %s\n", e.what());
        return kExitIo;
    } catch (const std::invalid_argument& e) { // a valid scene the lattice builder cannot hold
        std::fprintf(stderr, "mca: %s\n", e.what());
        return kExitInvalid;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "mca: internal error: %s\n", e.what());
        return 1;
    }
    return kExitOk;
}

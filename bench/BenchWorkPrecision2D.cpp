// The 2D rows of `mca bench work-precision` (issue 17): error against run time at several
// automaton sizes for
// - the plate impact (resources/scenes/plate-impact.json, run in this process on --threads
//   threads, 1 by default): the elastic precursor's speed from its arrival at the target's free
//   face, against c_L = sqrt((K + 4G/3)/rho0); the HEL of the summary against its closed form; the
//   spall strength of the summary (the pull-back's acoustic estimate), the mean over 5 runs with
//   the flyer moved by -2..+2 rows (kFlyerRowOffsets), against none;
// - the penetration at 25 and 40 mm (table1's study with --scene and --set, one `mca run` per run,
//   --jobs at a time; 25 mm only with --quick): dU/U0 and dl/l0, the mean over --seeds seeds (1
//   with --quick);
// each also against the finest size of its case. The plate impact at 0.5-0.05 mm (0.5-0.15 with
// --quick); the penetration at 1, 0.5, 0.35 and 0.25 mm, the grid of
// resources/studies/convergence.json (1 and 0.5 mm, 5 us, with --quick). Prints the
// table and writes it as <out>/work-precision-2d.csv (--cases: a subset of chain, plate-impact,
// penetration) (default out/bench-work-precision), each run's
// files below <out>. scripts/plot-work-precision.py draws it (docs/images/work-precision.png).
#include "Bench.hpp"

#include "PenetrationRuns.hpp"

#include "mca/Resources.hpp"
#include "mca/Run.hpp"
#include "mca/SceneIO.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace mca::bench {

namespace {

namespace fs = std::filesystem;

struct Row {
    std::string caseName, measure, unit;
    double d = NAN;
    double automata = NAN, steps = NAN;
    double wall = NAN; // s, one run (the mean over the seeds for the penetration)
    int seeds = 1;
    double value = NAN, se = NAN; // se: over the seeds (0 for one run)
    double closedForm = NAN;      // NaN: none
    double reference = NAN;       // the finest size's value
    double closedFormError() const { return std::abs(value / closedForm - 1.0); }
    double referenceError() const { return std::abs(value / reference - 1.0); }
};

// The time at which the free-surface velocity of history.csv first reaches `level`, linear
// between rows; NaN if it never does.
double arrivalTime(const fs::path& history, double level) {
    std::vector<double> t, u;
    readHistoryColumn(history, "free_surface_velocity_m_s", t, u);
    for (std::size_t k = 0; k < u.size(); ++k)
        if (u[k] >= level)
            return k == 0 ? t[0]
                          : t[k - 1] + (level - u[k - 1]) / (u[k] - u[k - 1]) * (t[k] - t[k - 1]);
    return NAN;
}

double number(const nlohmann::json& j, const char* key) {
    const auto it = j.find(key);
    return it != j.end() && it->is_number() ? it->get<double>() : NAN;
}

// The flyer's thickness is moved by these whole rows of the lattice, so that the spall plane (as
// deep below the free face as the flyer is thick) falls at each of several places among the rows:
// where it falls moves a run's spall estimate by 5-10 % at any d (docs/performance.md,
// "Work-precision in 2D"), so the spall row is the mean over these runs, with its standard error,
// as the penetration's are over seeds. The offsets are whole rows, 1.7 d on either side at most, so
// the mean flyer is the scene's and the spread vanishes with d. The precursor and the HEL are
// the nominal run's (0): the flyer's thickness does not change them.
constexpr std::array<int, 5> kFlyerRowOffsets{-2, -1, 0, 1, 2};

std::vector<Row> plateImpactRows(const Options& o, const std::string& outDir) {
    const std::vector<double> sizes =
        o.quick ? std::vector<double>{0.5e-3, 0.35e-3, 0.25e-3, 0.15e-3}
                : std::vector<double>{0.5e-3, 0.35e-3, 0.25e-3, 0.15e-3, 0.1e-3, 0.07e-3, 0.05e-3};
    const std::string path = mca::resourceDir() + "/scenes/plate-impact.json";
    omp_set_num_threads(o.threads > 0 ? o.threads : 1);
    std::vector<Row> rows;
    for (double d : sizes) {
        const SceneDesc nominal = loadScene(path);
        // The distance between rows along y (Lattice2D's fillPeriodic): close-packed rows along
        // the faces at 0 degrees, zigzag rows at 30.
        const double pitch =
            nominal.plateImpact.orientation == 0.0 ? 0.5 * std::sqrt(3.0) * d : 0.5 * d;
        std::vector<double> spall, wall;
        Row base, a, h;
        bool ok = true;
        std::string failure;
        for (int k : kFlyerRowOffsets) {
            SceneDesc s = nominal;
            s.solver.automatonSize = d;
            s.output.historyInterval = 0.0; // every step: the arrival to within a step
            s.plateImpact.flyer.thickness += k * pitch;
            char name[80];
            std::snprintf(name, sizeof name,
                          k == 0 ? "plate-impact-d=%gmm" : "plate-impact-d=%gmm-flyer%+drows",
                          d * 1e3, k);
            RunOptions ro;
            ro.outDir = (fs::path(outDir) / name).string();
            ro.overwrite = true;
            const RunReport r = runScene(s, ro);
            const nlohmann::json& j = r.summary;
            const bool done = r.status == RunReport::Status::Completed;
            if (!done && ok) failure = r.message;
            ok = ok && done;
            spall.push_back(done ? number(j, "spall_strength") : NAN);
            wall.push_back(number(j, "wall_seconds"));
            if (k != 0) continue;
            const MaterialDesc& m = s.material(s.plateImpact.target.material);
            const double cL = std::sqrt((m.bulkModulus() + 4.0 * m.shearModulus / 3.0) / m.density);
            const double helClosed = number(j, "hel_closed_form");
            // The precursor's arrival: the free face at half the velocity the precursor gives it
            // (2 HEL / (rho0 c_L), the closed forms'), after the impact at gap / velocity; the
            // path from the impact face to the centres of the free-face row,
            // target_thickness - d/2.
            const double impact = 0.1 * d / s.plateImpact.velocity;
            const double arrival =
                arrivalTime(fs::path(ro.outDir) / "history.csv", helClosed / (m.density * cL));
            const double speed = (number(j, "target_thickness") - 0.5 * d) / (arrival - impact);
            base.caseName = "plate-impact";
            base.d = d;
            base.automata = number(j, "automata");
            base.steps = number(j, "steps");
            base.wall = number(j, "wall_seconds");
            base.se = 0.0;
            a = h = base;
            a.measure = "precursor_speed";
            a.unit = "m/s";
            a.value = done ? speed : NAN;
            a.closedForm = cL;
            h.measure = "hel";
            h.unit = "GPa";
            h.value = done ? number(j, "hel") : NAN; // 0: no precursor apart from the plastic wave
            h.closedForm = helClosed;
        }
        Row sp = base;
        sp.measure = "spall_strength";
        sp.unit = "GPa";
        sp.seeds = static_cast<int>(spall.size());
        sp.wall = statOf(wall).mean;
        sp.value = ok ? statOf(spall).mean : NAN;
        sp.se = ok ? statOf(spall).se : NAN;
        for (Row* row : {&a, &h, &sp}) rows.push_back(*row);
        std::printf(
            "  plate impact d %.3g mm: %s, %.0f automata, %.0f steps, %.2f s: c_L %.0f m/s, "
            "HEL %.3f GPa, spall %.3f +- %.3f GPa (flyer -2..+2 rows:",
            d * 1e3, ok ? "completed" : failure.c_str(), base.automata, base.steps, base.wall,
            a.value, h.value / 1e9, sp.value / 1e9, sp.se / 1e9);
        for (double v : spall) std::printf(" %.3f", v / 1e9);
        std::printf(")\n");
        std::fflush(stdout);
    }
    return rows;
}

std::vector<Row> penetrationRows(const Options& o, const std::string& outDir) {
    study::StudySpec spec = penetrationStudy(o);
    if (o.quick) {
        spec.seeds = {1};
        for (const char* s : {"solver.end_time=5e-6", "output.frame_interval=5e-6"})
            spec.sets.emplace_back(s);
    }
    // The grid of resources/studies/convergence.json (the same run directories and scenes, so a
    // convergence study's finished runs can be kept: copy them into <out>/penetration).
    std::vector<nlohmann::json> sizes = {nlohmann::json(1e-3), nlohmann::json(0.5e-3)};
    std::vector<nlohmann::json> plates = {nlohmann::json(0.025)};
    if (!o.quick) {
        sizes.emplace_back(0.35e-3);
        sizes.emplace_back(0.25e-3);
        plates.emplace_back(0.04);
    }
    spec.vary = {study::Varied{"solver.automaton_size", sizes},
                 study::Varied{"penetration.plates.0.thickness", plates}};
    const int seeds = static_cast<int>(spec.seeds.size());
    std::printf("  penetration %s mm: d 1, 0.5%s mm x %d seeds, %u at a time\n",
                o.quick ? "25" : "25 and 40", o.quick ? "" : ", 0.35, 0.25", seeds, benchJobs(o));
    std::fflush(stdout);
    const std::vector<PenetrationRun> runs =
        runPenetrationStudy(std::move(spec), (fs::path(outDir) / "penetration").string(),
                            benchJobs(o), o.threads, false, "penetration ");
    std::vector<Row> rows;
    for (const auto& hj : plates) {
        const double h = hj.get<double>();
        for (const auto& dj : sizes) {
            const double d = dj.get<double>();
            std::vector<double> dU, dl, wall, automata, steps;
            for (const PenetrationRun& c : runs) {
                if (c.automatonSize != d || c.thickness != h || !c.ok) continue;
                dU.push_back(c.dU);
                dl.push_back(c.dl);
                wall.push_back(c.wall);
                automata.push_back(c.automata);
                steps.push_back(c.steps);
            }
            Row base;
            base.caseName =
                "penetration-" + std::to_string(static_cast<int>(std::lround(h * 1e3))) + "mm";
            base.d = d;
            base.automata = statOf(automata).mean;
            base.steps = statOf(steps).mean;
            base.wall = statOf(wall).mean;
            base.seeds = static_cast<int>(dU.size());
            Row u = base, l = base;
            u.measure = "velocity_drop_ratio";
            u.value = statOf(dU).mean;
            u.se = statOf(dU).se;
            l.measure = "length_loss_ratio";
            l.value = statOf(dl).mean;
            l.se = statOf(dl).se;
            rows.push_back(u);
            rows.push_back(l);
        }
    }
    return rows;
}

} // namespace

int workPrecision2D(const Options& options) {
    Options o = options;
    if (o.outDir.empty()) o.outDir = "out/bench-work-precision";
    auto wanted = [&](const char* c) {
        return o.cases.empty() || std::count(o.cases.begin(), o.cases.end(), c) > 0;
    };
    if (!wanted("plate-impact") && !wanted("penetration")) return 0;
    fs::create_directories(o.outDir);
    std::printf("\nwork-precision, 2D: the plate impact (resources/scenes/plate-impact.json) and "
                "the penetration at 25 and 40 mm (table1's scene), files in %s\n",
                o.outDir.c_str());
    std::vector<Row> rows;
    if (wanted("plate-impact")) rows = plateImpactRows(o, o.outDir);
    if (wanted("penetration")) {
        const std::vector<Row> pen = penetrationRows(o, o.outDir);
        rows.insert(rows.end(), pen.begin(), pen.end());
    }
    // The reference of each case and measure: its finest size.
    for (Row& r : rows) {
        double finest = INFINITY;
        for (const Row& q : rows)
            if (q.caseName == r.caseName && q.measure == r.measure && q.d < finest) {
                finest = q.d;
                r.reference = q.value;
            }
    }
    std::printf("\n%-17s %-20s %7s %9s %7s %9s %5s %12s %10s %12s %9s %12s\n", "case", "measure",
                "d mm", "automata", "steps", "wall s", "seeds", "value", "+- se", "closed form",
                "err cf %", "err finest %");
    const fs::path csvPath = fs::path(o.outDir) / "work-precision-2d.csv";
    std::ofstream csv(csvPath);
    csv << "case,measure,automaton_size_m,automata,steps,wall_seconds,seeds,value,value_se,"
           "closed_form,closed_form_rel_error,finest_value,finest_rel_error\n";
    for (const Row& r : rows) {
        const double scale = r.unit == "GPa" ? 1e-9 : 1.0;
        std::printf("%-17s %-20s %7.3f %9.0f %7.0f %9.2f %5d %12.5g %10.2g %12.5g %9.3f %12.3f\n",
                    r.caseName.c_str(), (r.measure + (r.unit.empty() ? "" : " " + r.unit)).c_str(),
                    r.d * 1e3, r.automata, r.steps, r.wall, r.seeds, r.value * scale, r.se * scale,
                    r.closedForm * scale, 100 * r.closedFormError(), 100 * r.referenceError());
        csv << r.caseName << ',' << r.measure << ',' << exact(r.d) << ',' << r.automata << ','
            << r.steps << ',' << exact(r.wall) << ',' << r.seeds << ',' << exact(r.value) << ','
            << exact(r.se) << ',' << exact(r.closedForm) << ',' << exact(r.closedFormError()) << ','
            << exact(r.reference) << ',' << exact(r.referenceError()) << '\n';
    }
    std::printf("errors: |value / closed form - 1| and |value / the finest size's value - 1| (the "
                "penetration's: of the means over the seeds); hel 0: no precursor apart from the "
                "plastic wave at that size\n");
    std::printf("table: %s\n", csvPath.c_str());
    if (!csv) {
        std::fprintf(stderr, "mca bench: cannot write %s\n", csvPath.c_str());
        return 2;
    }
    for (const Row& r : rows)
        if (std::isnan(r.value)) return 3; // a run failed or became unstable
    return 0;
}

} // namespace mca::bench

// Golden results: the guard of every change that must keep the bits (a refactor, a same-bits
// speed-up). Per shipped scene and per bench scene it pins
//   - the state hash (Simulation::stateHash) after a fixed number of steps, on 1 and 2 threads;
//   - a short run through runScene (the CLI's driver): every number of summary.json except the
//     wall-clock ones, and the FNV-1a hash of each file it writes (history.csv, profiles.csv,
//     automata.csv, scene.json).
// The pinned values live in tests/data/golden.json. A failure names the case and the quantity
// that moved, with both values. A change that is meant to change the bits regenerates the file
// (MCA_GOLDEN_WRITE=1 tst_Golden) in the same commit, says so in its message, and reruns Table 1.
// Under AddressSanitizer (the asan preset, where a step costs some 100 times more) the penetration
// and plate-impact cases compare their state hashes only: their runScene runs are left out (the
// exact reference's 100 us of penetration alone took about 250 s there); the chain and
// compression cases run in full (docs/robustness.md "Sanitizers").
#include "Sanitized.hpp"
#include "mca/Run.hpp"
#include "mca/SceneBuilder.hpp"
#include "mca/SceneIO.hpp"

#include <QTemporaryDir>
#include <QtTest>
#include <nlohmann/json.hpp>
#include <omp.h>

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace mca;
using nlohmann::json;

namespace {

const char* const kGoldenPath = MCA_TEST_DATA_DIR "/golden.json";

struct Case {
    const char* name;
    const char* scene; // under resources/scenes
    std::vector<std::string> overrides;
    int steps;                             // steps before the state hash
    std::vector<std::string> runOverrides; // on top of overrides, for the short runScene run
};

// The shipped scenes, and the bench scenes of `mca bench throughput` (chain N=10000, compression
// at 0.25 mm, penetration at 0.5 and 1 mm) and the plate impact (900 steps: past the spall). The
// short runs end early enough to keep the test fast but late enough to reach what each scene
// measures (the chain's reflections, the compression's plastic front, the penetration's impact with
// fracture and contacts).
std::vector<Case> cases() {
    return {
        {"chain-linear", "chain-linear.json", {}, 3000, {}},
        {"chain-hugoniot", "chain-hugoniot.json", {}, 3000, {}},
        {"chain N=10000",
         "chain-hugoniot.json",
         {"chain.automata=10000"},
         200,
         {"solver.end_time=5e-6"}},
        {"compression", "compression.json", {}, 300, {}},
        {"compression d=0.25mm",
         "compression.json",
         {"solver.automaton_size=0.25e-3"},
         50,
         {"solver.end_time=1e-6"}},
        {"penetration d=0.5mm", "penetration.json", {}, 150, {"solver.end_time=3e-6"}},
        {"penetration d=1mm",
         "penetration.json",
         {"solver.automaton_size=1e-3"},
         600,
         {"solver.end_time=1.5e-5"}},
        {"penetration d=1mm exact reference",
         "penetration.json",
         {"solver.automaton_size=1e-3", "solver.exact_reference=true"},
         300,
         {}},
        {"plate-impact", "plate-impact.json", {}, 900, {}},
    };
}

std::string hex(std::uint64_t h) {
    char buf[24];
    std::snprintf(buf, sizeof buf, "%016" PRIx64, h);
    return buf;
}

std::uint64_t fnv1a(const std::string& bytes) {
    std::uint64_t h = 1469598103934665603ull;
    for (const unsigned char c : bytes) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

std::string readFile(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

SceneDesc scene(const Case& c, bool forRun) {
    std::vector<std::string> o = c.overrides;
    if (forRun) o.insert(o.end(), c.runOverrides.begin(), c.runOverrides.end());
    return loadScene(std::string(MCA_SOURCE_DIR) + "/resources/scenes/" + c.scene, o);
}

std::string stateHash(const Case& c, int threads) {
    omp_set_num_threads(threads);
    auto sim = buildSimulation(scene(c, false));
    for (int k = 0; k < c.steps && !sim->stopped(); ++k) sim->step();
    omp_set_num_threads(1);
    return hex(sim->stateHash());
}

// The summary without what depends on the machine (wall time, speed, per-stage seconds, the
// threads and what they do at a barrier), flattened to dotted keys.
void flatten(const json& j, const std::string& prefix, json& out) {
    if (j.is_object()) {
        for (auto it = j.begin(); it != j.end(); ++it) {
            if (prefix.empty() && mca::isMachineSummaryKey(it.key())) continue;
            flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
        }
    } else {
        out[prefix] = j;
    }
}

json withoutDescriptions(json j) {
    if (j.is_object()) {
        j.erase("description");
        // The cadence of results.h5 and its checkpoints, which reach no solver (tst_Results
        // shows that frames leave the bits alone).
        j.erase("frame_interval");
        j.erase("checkpoint_interval");
        for (auto& v : j) v = withoutDescriptions(v);
    } else if (j.is_array()) {
        for (auto& v : j) v = withoutDescriptions(v);
    }
    return j;
}

// Everything pinned for one case (without the short run: the state hashes only).
json measure(const Case& c, bool withRun = true) {
    json g;
    g["steps"] = c.steps;
    g["hash_1_thread"] = stateHash(c, 1);
    g["hash_2_threads"] = stateHash(c, 2);
    if (!withRun) return g;
    QTemporaryDir dir;
    RunOptions options;
    options.outDir = dir.path().toStdString() + "/out";
    const RunReport report = runScene(scene(c, true), options);
    json summary;
    flatten(report.summary, "", summary);
    g["summary"] = summary;
    json files = json::object();
    for (const char* name : {"history.csv", "profiles.csv", "automata.csv", "scene.json"}) {
        const std::filesystem::path p = std::filesystem::path(options.outDir) / name;
        if (!std::filesystem::exists(p)) continue;
        std::string text = readFile(p);
        // The resolved scene without its free text (descriptions of the scene and its materials,
        // which documentation edits may change): every value that reaches the solver.
        if (std::string(name) == "scene.json") text = withoutDescriptions(json::parse(text)).dump();
        files[name] = hex(fnv1a(text));
    }
    g["files"] = files;
    return g;
}

// Differences between a pinned and a measured case, one line each ("" when equal).
std::string differences(const std::string& name, const json& want, const json& got) {
    std::string out;
    auto line = [&](const std::string& what, const json& a, const json& b) {
        out +=
            "  " + name + ": " + what + " moved: golden " + a.dump() + ", now " + b.dump() + "\n";
    };
    for (const char* key : {"steps", "hash_1_thread", "hash_2_threads"})
        if (want.value(key, json()) != got.value(key, json()))
            line(key, want.value(key, json()), got.value(key, json()));
    for (const char* group : {"summary", "files"}) {
        const json& w = want.contains(group) ? want[group] : json::object();
        const json& g = got.contains(group) ? got[group] : json::object();
        std::set<std::string> keys;
        for (auto it = w.begin(); it != w.end(); ++it) keys.insert(it.key());
        for (auto it = g.begin(); it != g.end(); ++it) keys.insert(it.key());
        for (const std::string& k : keys) {
            const json a = w.contains(k) ? w[k] : json("(absent)");
            const json b = g.contains(k) ? g[k] : json("(absent)");
            // Numbers compare by value (JSON keeps every double's 17 digits); the rest as written.
            const bool same =
                a.is_number() && b.is_number() ? a.get<double>() == b.get<double>() : a == b;
            if (!same) line(std::string(group) + "." + k, a, b);
        }
    }
    return out;
}

} // namespace

class tst_Golden : public QObject {
    Q_OBJECT
private slots:
    void sameResultsAsGolden_data();
    void sameResultsAsGolden();
};

void tst_Golden::sameResultsAsGolden_data() {
    QTest::addColumn<int>("index");
    const auto all = cases();
    for (std::size_t k = 0; k < all.size(); ++k) QTest::newRow(all[k].name) << static_cast<int>(k);
}

// Each case against tests/data/golden.json, or, with MCA_GOLDEN_WRITE=1, written into it.
void tst_Golden::sameResultsAsGolden() {
    QFETCH(int, index);
    const Case c = cases()[static_cast<std::size_t>(index)];
    const std::string name = c.name;
    const bool withRun =
        !(MCA_TEST_SANITIZED && (name.rfind("penetration", 0) == 0 || name == "plate-impact"));
    // Through text, as the golden file holds it (a NaN summary value is null there).
    const json got = json::parse(measure(c, withRun).dump());
    // The determinism the golden values rest on: 1 and 2 threads give the same state.
    QVERIFY2(got["hash_1_thread"] == got["hash_2_threads"],
             qPrintable(QString("%1: 2 threads give %2, 1 thread %3")
                            .arg(c.name)
                            .arg(QString::fromStdString(got["hash_2_threads"].get<std::string>()),
                                 QString::fromStdString(got["hash_1_thread"].get<std::string>()))));
    json golden = json::object();
    if (std::ifstream in(kGoldenPath); in) golden = json::parse(in);
    if (std::getenv("MCA_GOLDEN_WRITE")) {
        golden["cases"][c.name] = got;
        std::ofstream(kGoldenPath) << golden.dump(2) << "\n";
        QSKIP("golden.json written for this case");
    }
    QVERIFY2(golden.contains("cases") && golden["cases"].contains(c.name),
             qPrintable(QString("no golden values for case '%1' in %2").arg(c.name, kGoldenPath)));
    json want = golden["cases"][c.name];
    if (!withRun) {
        qInfo("%s: under AddressSanitizer the state hashes only (the run is left out)", c.name);
        want.erase("summary");
        want.erase("files");
    }
    const std::string diff = differences(c.name, want, got);
    QVERIFY2(diff.empty(), qPrintable(QString::fromStdString("\n" + diff)));
}

QTEST_GUILESS_MAIN(tst_Golden)
#include "tst_Golden.moc"

// Study: the study file, its runs and their results (Study.hpp).
#include "Study.hpp"

#include "mca/Run.hpp"
#include "mca/SceneIO.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace mca::study {

namespace {

namespace fs = std::filesystem;
using OJson = nlohmann::ordered_json;

std::string readText(const std::string& path, const std::string& what) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw StudyError(what + ": " + path + " is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw StudyError(what + ": cannot read " + path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string show(const OJson& v) {
    return v.dump();
}

[[noreturn]] void fail(const StudySpec& s, const std::string& key, const OJson& v,
                       const std::string& allowed) {
    throw StudyError(s.file + ": " + key + " = " + show(v) + ": " + allowed);
}

// The last segment of a dotted path that is not an index, for run directory names.
std::string shortName(const std::string& path) {
    std::vector<std::string> seg;
    std::stringstream ss(path);
    for (std::string x; std::getline(ss, x, '.');) seg.push_back(x);
    for (auto it = seg.rbegin(); it != seg.rend(); ++it)
        if (it->find_first_not_of("0123456789") != std::string::npos) return *it;
    return path;
}

std::string valueLabel(const nlohmann::json& v) {
    if (v.is_number()) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.6g", v.get<double>());
        return buf;
    }
    if (v.is_string()) return v.get<std::string>();
    return v.dump();
}

std::string csvCell(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) {
        if (c == '"') q += '"';
        q += c;
    }
    return q + "\"";
}

// The shortest text that reads back as the same double (nlohmann's), "nan"/"inf" otherwise.
std::string numberText(double v) {
    if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
    return nlohmann::json(v).dump();
}

void flatten(const nlohmann::json& j, const std::string& prefix,
             std::vector<std::pair<std::string, std::string>>& out) {
    for (auto it = j.begin(); it != j.end(); ++it) {
        const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
        const auto& v = it.value();
        if (v.is_object())
            flatten(v, key, out);
        else if (v.is_boolean())
            out.emplace_back(key, v.get<bool>() ? "1" : "0");
        else if (v.is_number_integer())
            out.emplace_back(key, v.dump());
        else if (v.is_number())
            out.emplace_back(key, numberText(v.get<double>()));
        else if (v.is_string())
            out.emplace_back(key, v.get<std::string>());
        else
            out.emplace_back(key, v.dump());
    }
}

} // namespace

const char* toString(RunResult::Status s) {
    switch (s) {
    case RunResult::Status::Pending:
        return "pending";
    case RunResult::Status::Completed:
        return "completed";
    case RunResult::Status::Unstable:
        return "unstable";
    case RunResult::Status::Failed:
        return "failed";
    }
    return "?";
}

StudySpec loadStudy(const std::string& path, const std::vector<std::string>& cliSets) {
    return parseStudy(readText(path, "study"), path, cliSets);
}

StudySpec parseStudy(const std::string& text, const std::string& path,
                     const std::vector<std::string>& cliSets) {
    StudySpec s;
    s.file = path;
    OJson doc;
    try {
        doc = OJson::parse(text);
    } catch (const std::exception& e) {
        throw StudyError(path + ": malformed JSON: " + e.what());
    }
    if (!doc.is_object()) throw StudyError(path + ": a study file is a JSON object");
    const std::set<std::string> allowed{"scene", "set",   "vary",        "seeds",         "search",
                                        "name",  "plots", "description", "schema_version"};
    for (auto it = doc.begin(); it != doc.end(); ++it)
        if (!it.key().starts_with('_') && !allowed.contains(it.key()))
            throw StudyError(path + ": " + it.key() +
                             ": unknown key; allowed: scene, set, vary, seeds, search, plots, "
                             "name, description (keys starting with _ are comments)");
    s.document = nlohmann::json::parse(doc.dump());
    s.name = doc.contains("name") && doc["name"].is_string() ? doc["name"].get<std::string>()
                                                             : fs::path(path).stem().string();
    // scene: relative to the study file's folder.
    if (!doc.contains("scene") || !doc["scene"].is_string() ||
        doc["scene"].get<std::string>().empty())
        throw StudyError(path + ": scene: required: the base scene file, relative to the study "
                                "file (e.g. \"../scenes/penetration.json\")");
    fs::path scene(doc["scene"].get<std::string>());
    if (scene.is_relative()) scene = fs::absolute(path).parent_path() / scene;
    s.scenePath = scene.lexically_normal().string();
    std::error_code ec;
    if (!fs::is_regular_file(s.scenePath, ec))
        throw StudyError(path + ": scene = " + show(doc["scene"]) + ": no such file (" +
                         s.scenePath + ")");
    s.sceneText = readText(s.scenePath, path + ": scene");
    // set: { path: value } applied to the base scene.
    if (doc.contains("set")) {
        if (!doc["set"].is_object())
            fail(s, "set", doc["set"], "an object of dotted scene paths and their values");
        for (auto it = doc["set"].begin(); it != doc["set"].end(); ++it)
            s.sets.push_back(it.key() + "=" + it.value().dump());
    }
    for (const auto& c : cliSets) s.sets.push_back(c);
    // vary: { path: [values] | {"from": a, "to": b, "count": n} }.
    if (doc.contains("vary")) {
        if (!doc["vary"].is_object())
            fail(s, "vary", doc["vary"], "an object of dotted scene paths and lists of values");
        for (auto it = doc["vary"].begin(); it != doc["vary"].end(); ++it) {
            const std::string key = "vary " + it.key();
            Varied v;
            v.path = it.key();
            const auto& x = it.value();
            if (x.is_array()) {
                for (const auto& e : x) v.values.push_back(nlohmann::json::parse(e.dump()));
            } else if (x.is_object() && x.contains("from") && x.contains("to") &&
                       x.contains("count") && x.size() == 3) {
                if (!x["from"].is_number() || !x["to"].is_number())
                    fail(s, key, x, "from and to are numbers");
                if (!x["count"].is_number_integer() || x["count"].get<long long>() < 0 ||
                    x["count"].get<long long>() > 100000)
                    fail(s, key, x, "count is an integer, 1 to 100000");
                const auto n = x["count"].get<long long>();
                const double a = x["from"].get<double>(), b = x["to"].get<double>();
                for (long long k = 0; k < n; ++k)
                    v.values.emplace_back(n == 1 ? a : a + (b - a) * double(k) / double(n - 1));
            } else {
                fail(s, key, x,
                     "a list of values, or {\"from\": a, \"to\": b, \"count\": n} (n values from a "
                     "to b)");
            }
            if (v.values.empty()) fail(s, key, x, "an empty range; give at least one value");
            std::set<std::string> seen;
            for (const auto& e : v.values)
                if (!seen.insert(e.dump()).second)
                    fail(s, key, x, "the value " + e.dump() + " is listed twice");
            if (v.path == "solver.seed")
                fail(s, key, x, "vary the seed with \"seeds\", which runs every point with each");
            s.vary.push_back(std::move(v));
        }
    }
    if (doc.contains("seeds")) {
        const auto& x = doc["seeds"];
        if (!x.is_array() || x.empty())
            fail(s, "seeds", x, "a non-empty list of scatter seeds (integers >= 0)");
        std::set<std::uint64_t> seen;
        for (const auto& e : x) {
            if (!e.is_number_integer() || e.get<long long>() < 0)
                fail(s, "seeds", x, "every seed is an integer >= 0; " + e.dump() + " is not");
            const auto seed = e.get<std::uint64_t>();
            if (!seen.insert(seed).second)
                fail(s, "seeds", x, "the seed " + e.dump() + " is listed twice");
            s.seeds.push_back(seed);
        }
    }
    if (doc.contains("search")) {
        const auto& x = doc["search"];
        if (!x.is_object()) fail(s, "search", x, "an object with \"kind\": \"ballistic_limit\"");
        const std::set<std::string> keys{"kind", "field", "low", "high", "replicas", "tolerance"};
        for (auto it = x.begin(); it != x.end(); ++it)
            if (!it.key().starts_with('_') && !keys.contains(it.key()))
                fail(s, "search." + it.key(), it.value(),
                     "unknown key; allowed: kind, field, low, high, replicas, tolerance");
        if (!x.contains("kind") || x["kind"] != "ballistic_limit")
            fail(s, "search.kind", x.value("kind", OJson()), "\"ballistic_limit\"");
        Search se;
        if (x.contains("field")) {
            if (!x["field"].is_string()) fail(s, "search.field", x["field"], "a dotted scene path");
            se.field = x["field"].get<std::string>();
        }
        for (const char* k : {"low", "high"})
            if (!x.contains(k) || !x[k].is_number() || !std::isfinite(x[k].get<double>()))
                fail(s, std::string("search.") + k, x.value(k, OJson()), "a number (m/s)");
        se.low = x["low"].get<double>();
        se.high = x["high"].get<double>();
        if (!(se.low < se.high))
            fail(s, "search.high", x["high"],
                 "greater than search.low = " + show(x["low"]) + " (an empty range)");
        if (x.contains("tolerance")) {
            if (!x["tolerance"].is_number() || !(x["tolerance"].get<double>() > 0))
                fail(s, "search.tolerance", x["tolerance"], "a number > 0 (m/s)");
            se.tolerance = x["tolerance"].get<double>();
        }
        if (x.contains("replicas")) {
            if (!x["replicas"].is_number_integer() || x["replicas"].get<long long>() < 1 ||
                x["replicas"].get<long long>() > 1000)
                fail(s, "search.replicas", x["replicas"], "an integer, 1 to 1000");
            se.replicas = x["replicas"].get<int>();
            if (!s.seeds.empty() && static_cast<std::size_t>(se.replicas) != s.seeds.size())
                fail(s, "search.replicas", x["replicas"],
                     "the number of \"seeds\" (" + std::to_string(s.seeds.size()) +
                         "), or leave one of them out");
        } else if (!s.seeds.empty()) {
            se.replicas = static_cast<int>(s.seeds.size());
        }
        if (s.seeds.empty())
            for (int k = 1; k <= se.replicas; ++k) s.seeds.push_back(static_cast<std::uint64_t>(k));
        if (!s.vary.empty())
            throw StudyError(path + ": vary and search: a study either varies fields or searches "
                                    "one; give one of them");
        s.search = se;
    }
    if (doc.contains("plots")) {
        const auto& x = doc["plots"];
        if (!x.is_array()) fail(s, "plots", x, "a list of summary keys (e.g. velocity_drop_ratio)");
        for (const auto& e : x) {
            if (!e.is_string()) fail(s, "plots", x, "a list of summary keys (strings)");
            s.plots.push_back(e.get<std::string>());
        }
    }
    return s;
}

RunSpec makeRun(const StudySpec& spec, std::vector<std::pair<std::string, nlohmann::json>> values,
                std::optional<std::uint64_t> seed) {
    RunSpec r;
    r.values = std::move(values);
    r.seed = seed;
    r.overrides = spec.sets;
    std::string dir;
    std::set<std::string> names;
    for (const auto& [path, v] : r.values) names.insert(shortName(path));
    const bool unique = names.size() == r.values.size();
    for (const auto& [path, v] : r.values) {
        r.overrides.push_back(path + "=" + v.dump());
        dir += (dir.empty() ? "" : "-") + (unique ? shortName(path) : path) + "=" + valueLabel(v);
    }
    if (seed) {
        r.overrides.push_back("solver.seed=" + std::to_string(*seed));
        dir += (dir.empty() ? "" : "-") + std::string("seed=") + std::to_string(*seed);
    }
    for (char& c : dir)
        if (c == '/' || c == ' ' || c == '"') c = '_';
    r.dir = dir.empty() ? "run" : dir;
    return r;
}

std::vector<RunSpec> gridRuns(const StudySpec& spec) {
    std::vector<RunSpec> runs;
    std::vector<std::size_t> idx(spec.vary.size(), 0);
    for (;;) {
        std::vector<std::pair<std::string, nlohmann::json>> values;
        for (std::size_t k = 0; k < spec.vary.size(); ++k)
            values.emplace_back(spec.vary[k].path, spec.vary[k].values[idx[k]]);
        if (spec.seeds.empty()) runs.push_back(makeRun(spec, values, std::nullopt));
        for (auto seed : spec.seeds) runs.push_back(makeRun(spec, values, seed));
        // Odometer, the last field fastest.
        std::size_t k = spec.vary.size();
        while (k > 0) {
            --k;
            if (++idx[k] < spec.vary[k].values.size()) break;
            idx[k] = 0;
            if (k == 0) return runs;
        }
        if (spec.vary.empty()) return runs;
    }
}

void checkRuns(const StudySpec& spec, std::vector<RunSpec>& runs) {
    auto parse = [&](const std::vector<std::string>& overrides, const std::string& what) {
        try {
            return sceneToJson(parseScene(spec.sceneText, spec.scenePath, overrides));
        } catch (const SceneError& e) {
            throw StudyError(spec.file + ": " + what + ": " + e.what());
        } catch (const std::exception& e) {
            throw StudyError(spec.file + ": " + what + ": " + e.what());
        }
    };
    // Attribute a problem to its key: the base scene with the sets, then each varied value and
    // each seed alone, then every run's combination (cross-field checks).
    parse(spec.sets, "the base scene with \"set\" and --set");
    std::set<std::string> checked;
    for (const RunSpec& r : runs) {
        for (const auto& [path, v] : r.values) {
            const std::string o = path + "=" + v.dump();
            if (!checked.insert(o).second) continue;
            auto ov = spec.sets;
            ov.push_back(o);
            parse(ov, "vary " + path + " = " + v.dump());
        }
        if (r.seed) {
            const std::string o = "solver.seed=" + std::to_string(*r.seed);
            if (checked.insert(o).second) {
                auto ov = spec.sets;
                ov.push_back(o);
                parse(ov, "seeds: " + std::to_string(*r.seed));
            }
        }
    }
    std::set<std::string> dirs;
    for (RunSpec& r : runs) {
        r.sceneJson = parse(r.overrides, "run " + r.dir);
        if (!dirs.insert(r.dir).second)
            throw StudyError(spec.file + ": two runs would share the directory " + r.dir +
                             " (values equal to 6 digits); make the values differ more");
    }
}

RunResult readRun(const std::string& outDir, const RunSpec& run) {
    RunResult res;
    const fs::path dir = fs::path(outDir) / run.dir;
    std::ifstream in(dir / "summary.json");
    if (!in) return res;
    try {
        in >> res.summary;
    } catch (const std::exception&) {
        return res; // not a whole summary: run it again
    }
    const std::string status = res.summary.value("status", "");
    if (status == "completed")
        res.status = RunResult::Status::Completed;
    else if (status == "unstable")
        res.status = RunResult::Status::Unstable;
    else
        return RunResult{};
    if (res.status == RunResult::Status::Unstable)
        res.message = res.summary.value("message", res.summary.value("instability", "unstable"));
    if (res.summary.contains("wall_seconds") && res.summary["wall_seconds"].is_number())
        res.wallSeconds = res.summary["wall_seconds"].get<double>();
    return res;
}

std::vector<std::pair<std::string, std::string>> flattenSummary(const nlohmann::json& summary) {
    std::vector<std::pair<std::string, std::string>> out;
    if (summary.is_object()) flatten(summary, "", out);
    return out;
}

bool isCostKey(const std::string& key) {
    return mca::isMachineSummaryKey(key);
}

void writeFileAtomically(const std::string& file, const std::string& text) {
    const std::string partial = file + ".partial";
    {
        std::ofstream out(partial, std::ios::binary | std::ios::trunc);
        out << text;
        out.flush();
        if (!out) throw std::runtime_error("cannot write " + partial);
    }
    std::error_code ec;
    fs::rename(partial, file, ec);
    if (ec) throw std::runtime_error("cannot rename " + partial + ": " + ec.message());
}

void writeStudyCsv(const std::string& file, const StudySpec& spec, const std::vector<RunSpec>& runs,
                   const std::vector<RunResult>& results) {
    std::vector<std::string> keys; // union of the summaries' keys, first seen first
    std::set<std::string> seen;
    std::vector<std::map<std::string, std::string>> rows(runs.size());
    for (std::size_t k = 0; k < runs.size(); ++k)
        for (auto& [key, v] : flattenSummary(results[k].summary)) {
            if (seen.insert(key).second) keys.push_back(key);
            rows[k][key] = v;
        }
    std::vector<std::string> varied;
    for (const auto& v : spec.vary) varied.push_back(v.path);
    if (spec.search) varied.push_back(spec.search->field);
    // The summary's own seed, status and message are the study's columns of those names.
    std::set<std::string> own{"dir", "seed", "status", "message"};
    own.insert(varied.begin(), varied.end());
    std::erase_if(keys, [&](const std::string& k) { return own.contains(k); });
    std::sort(keys.begin(), keys.end());
    std::ostringstream out;
    out << "dir";
    for (const auto& v : varied) out << ',' << csvCell(v);
    out << ",seed,status,message";
    for (const auto& k : keys) out << ',' << csvCell(k);
    out << '\n';
    for (std::size_t r = 0; r < runs.size(); ++r) {
        out << csvCell(runs[r].dir);
        for (const auto& v : varied) {
            std::string cell;
            for (const auto& [path, val] : runs[r].values)
                if (path == v)
                    cell = val.is_number() ? numberText(val.get<double>()) : valueLabel(val);
            out << ',' << csvCell(cell);
        }
        out << ',' << (runs[r].seed ? std::to_string(*runs[r].seed) : "");
        out << ',' << toString(results[r].status) << ',' << csvCell(results[r].message);
        for (const auto& k : keys) {
            const auto it = rows[r].find(k);
            out << ',' << (it == rows[r].end() ? "" : csvCell(it->second));
        }
        out << '\n';
    }
    writeFileAtomically(file, out.str());
}

double PointStats::meanOf(const std::string& key) const {
    for (std::size_t k = 0; k < keys.size(); ++k)
        if (keys[k] == key) return mean[k];
    return NAN;
}

double PointStats::seOf(const std::string& key) const {
    for (std::size_t k = 0; k < keys.size(); ++k)
        if (keys[k] == key) return se[k];
    return NAN;
}

std::vector<PointStats> pointStats(const StudySpec&, const std::vector<RunSpec>& runs,
                                   const std::vector<RunResult>& results) {
    std::vector<PointStats> points;
    std::map<std::string, std::size_t> index; // values -> point
    std::vector<std::map<std::string, std::vector<double>>> samples;
    for (std::size_t r = 0; r < runs.size(); ++r) {
        std::string id;
        for (const auto& [p, v] : runs[r].values) id += p + "=" + v.dump() + ";";
        auto [it, fresh] = index.emplace(id, points.size());
        if (fresh) {
            points.emplace_back();
            points.back().values = runs[r].values;
            samples.emplace_back();
        }
        PointStats& pt = points[it->second];
        ++pt.runs;
        if (results[r].status != RunResult::Status::Completed) continue;
        ++pt.completed;
        for (const auto& [key, text] : flattenSummary(results[r].summary)) {
            const auto& j = results[r].summary;
            (void)j;
            char* end = nullptr;
            const double x = std::strtod(text.c_str(), &end);
            if (end == text.c_str() || *end != '\0') continue; // not a number
            if (key == "seed") continue;
            samples[it->second][key].push_back(x);
        }
    }
    for (std::size_t p = 0; p < points.size(); ++p)
        for (const auto& [key, xs] : samples[p]) {
            double m = 0;
            for (double x : xs) m += x;
            m /= double(xs.size());
            double ss = 0;
            for (double x : xs) ss += (x - m) * (x - m);
            const double se =
                xs.size() > 1 ? std::sqrt(ss / double(xs.size() - 1) / double(xs.size())) : 0.0;
            points[p].keys.push_back(key);
            points[p].mean.push_back(m);
            points[p].se.push_back(se);
            points[p].n.push_back(static_cast<int>(xs.size()));
        }
    return points;
}

void writeSummaryCsv(const std::string& file, const StudySpec& spec,
                     const std::vector<PointStats>& points) {
    std::vector<std::string> keys;
    std::set<std::string> seen;
    for (const auto& p : points)
        for (const auto& k : p.keys)
            if (seen.insert(k).second) keys.push_back(k);
    std::sort(keys.begin(), keys.end());
    std::vector<std::string> varied;
    for (const auto& v : spec.vary) varied.push_back(v.path);
    if (spec.search) varied.push_back(spec.search->field);
    std::ostringstream out;
    bool first = true;
    for (const auto& v : varied) {
        out << (first ? "" : ",") << csvCell(v);
        first = false;
    }
    out << (first ? "" : ",") << "runs,completed";
    for (const auto& k : keys) out << ',' << csvCell(k + "_mean") << ',' << csvCell(k + "_se");
    out << '\n';
    for (const auto& p : points) {
        first = true;
        for (const auto& v : varied) {
            std::string cell;
            for (const auto& [path, val] : p.values)
                if (path == v)
                    cell = val.is_number() ? numberText(val.get<double>()) : valueLabel(val);
            out << (first ? "" : ",") << csvCell(cell);
            first = false;
        }
        out << (first ? "" : ",") << p.runs << ',' << p.completed;
        for (const auto& k : keys) {
            const double m = p.meanOf(k), e = p.seOf(k);
            out << ',' << (std::isnan(m) ? "" : numberText(m)) << ','
                << (std::isnan(e) ? "" : numberText(e));
        }
        out << '\n';
    }
    writeFileAtomically(file, out.str());
}

} // namespace mca::study

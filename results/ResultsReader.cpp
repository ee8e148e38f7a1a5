// ResultsReader and the checkpoints' reader: results.h5 and checkpoint-{a,b}.h5 read back, with a
// message naming the file and what is wrong for anything that is not a whole file of ours.
#include "H5.hpp"
#include "Results.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <optional>

namespace mca::results {

namespace fs = std::filesystem;

namespace {

constexpr const char* kParticles = "particles/automata";

// Opens an HDF5 file of ours: the file exists, is HDF5, and has the schema and version expected.
h5::Id openOurs(const std::string& path, unsigned flags, const char* schema) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw ResultsError(path + ": no such file");
    if (H5Fis_hdf5(path.c_str()) <= 0)
        throw ResultsError(path + ": not an HDF5 file (or truncated before its header)");
    h5::Id f;
    try {
        f = h5::openFile(path, flags);
    } catch (const h5::Error& e) {
        throw ResultsError(path + ": cannot be opened (truncated or damaged?): " + e.what());
    }
    if (!h5::hasAttribute(f, "schema"))
        throw ResultsError(path + ": not an MCA Studio file (no 'schema' attribute)");
    const std::string s = h5::readStringAttribute(f, "schema");
    if (s != schema) throw ResultsError(path + ": holds '" + s + "', expected '" + schema + "'");
    const std::int64_t v = h5::readIntAttribute(f, "schema_version");
    if (v != kSchemaVersion)
        throw ResultsError(path + ": schema version " + std::to_string(v) + ", this mca reads " +
                           std::to_string(kSchemaVersion));
    return f;
}

StateType stateTypeOf(hid_t dataset) {
    h5::Id t = h5::checkId(H5Dget_type(dataset), H5Tclose, "type");
    const H5T_class_t c = H5Tget_class(t);
    const std::size_t size = H5Tget_size(t);
    if (c == H5T_FLOAT && size == 8) return StateType::F64;
    if (c == H5T_INTEGER) {
        const bool isSigned = H5Tget_sign(t) == H5T_SGN_2;
        if (size == 8) return isSigned ? StateType::I64 : StateType::U64;
        if (size == 4) return StateType::I32;
        if (size == 2) return StateType::U16;
        if (size == 1) return StateType::U8;
    }
    throw h5::Error("a dataset of an unexpected type");
}

hid_t memType(StateType t) {
    switch (t) {
    case StateType::F64:
        return H5T_NATIVE_DOUBLE;
    case StateType::I64:
        return H5T_NATIVE_INT64;
    case StateType::U64:
        return H5T_NATIVE_UINT64;
    case StateType::I32:
        return H5T_NATIVE_INT32;
    case StateType::U16:
        return H5T_NATIVE_UINT16;
    case StateType::U8:
        return H5T_NATIVE_UINT8;
    }
    return H5T_NATIVE_UINT8;
}

struct Visit {
    StateImage* image;
    std::string error;
};

herr_t visitEntry(hid_t group, const char* name, const H5O_info_t* info, void* data) {
    auto* v = static_cast<Visit*>(data);
    if (info->type != H5O_TYPE_DATASET) return 0;
    try {
        h5::Id d = h5::openDataset(group, name);
        StateImage::Entry e;
        e.name = name;
        e.type = stateTypeOf(d);
        h5::Id sp = h5::checkId(H5Dget_space(d), H5Sclose, "dataspace");
        e.scalar = H5Sget_simple_extent_type(sp) == H5S_SCALAR;
        e.count = static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp));
        e.bytes.resize(e.count * stateTypeSize(e.type));
        if (e.count > 0) h5::readAll(d, memType(e.type), e.bytes.data());
        v->image->entries.push_back(std::move(e));
    } catch (const std::exception& ex) {
        v->error = std::string(name) + ": " + ex.what();
        return -1;
    }
    return 0;
}

} // namespace

Checkpoint readCheckpoint(const std::string& path) {
    h5::silence();
    h5::Id f = openOurs(path, H5F_ACC_RDONLY, kCheckpointSchema);
    if (!h5::hasAttribute(f, "complete")) throw ResultsError(path + ": an incomplete checkpoint");
    Checkpoint c;
    c.path = path;
    c.step = h5::readIntAttribute(f, "step");
    c.version = h5::readStringAttribute(f, "solver_version");
    {
        h5::Id a = h5::checkId(H5Aopen(f, "time", H5P_DEFAULT), H5Aclose, "attribute time");
        h5::check(H5Aread(a, H5T_NATIVE_DOUBLE, &c.time), "attribute time");
    }
    h5::Id g;
    try {
        g = h5::openGroup(f, "state");
    } catch (const h5::Error&) {
        throw ResultsError(path + ": no /state group");
    }
    Visit v{&c.image, {}};
    if (H5Ovisit(g, H5_INDEX_NAME, H5_ITER_INC, visitEntry, &v) < 0)
        throw ResultsError(path + ": cannot read " + (v.error.empty() ? "/state" : v.error));
    if (const StateImage::Entry* e = c.image.find("scene_json"))
        c.sceneJson.assign(e->bytes.begin(), e->bytes.end());
    else
        throw ResultsError(path + ": no scene_json entry");
    return c;
}

Checkpoint loadCheckpoint(const std::string& dir) {
    std::string problems;
    std::optional<Checkpoint> best;
    for (const char* slot : kCheckpointSlots) {
        const std::string path = (fs::path(dir) / slot).string();
        std::error_code ec;
        if (!fs::exists(path, ec)) continue;
        try {
            Checkpoint c = readCheckpoint(path);
            if (!best || c.step > best->step) best = std::move(c);
        } catch (const ResultsError& e) {
            problems += std::string("; ") + e.what();
        }
    }
    if (!best)
        throw ResultsError("--resume " + dir + ": no usable checkpoint (" + kCheckpointSlots[0] +
                           " or " + kCheckpointSlots[1] + ")" + problems);
    return std::move(*best);
}

struct ResultsReader::Impl {
    h5::Id file;
    h5::Id time, step;
    std::vector<h5::Id> values;
};

ResultsReader::ResultsReader(const std::string& path)
    : impl_(std::make_unique<Impl>()), path_(path) {
    h5::silence();
    impl_->file = openOurs(path, H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, kSchema);
    const hid_t f = impl_->file;
    auto need = [&](const std::string& p) {
        if (!h5::exists(f, p)) throw ResultsError(path + ": missing " + p);
    };
    for (const char* p :
         {"provenance/scene_json", "particles/automata/body", "particles/automata/radius",
          "particles/automata/position/value", "particles/automata/position/step",
          "particles/automata/position/time", "connectivity/lattice_pairs",
          "connectivity/broken/pair", "connectivity/broken/step", "observables"})
        need(p);
    try {
        h5::Id prov = h5::openGroup(f, "provenance");
        sceneJson_ = h5::readString(prov, "scene_json");
        version_ = h5::readStringAttribute(prov, "solver_version");
        h5::Id part = h5::openGroup(f, kParticles);
        h5::Id body = h5::openDataset(part, "body");
        automata_ = static_cast<std::size_t>(h5::extent(body).at(0));
        for (const std::string& name : h5::readStringsAttribute(part, "fields")) {
            const std::string p = std::string(kParticles) + "/" + name + "/value";
            need(p);
            h5::Id v = h5::openDataset(f, p);
            const auto dims = h5::extent(v);
            if (dims.size() < 2 || dims[1] != automata_)
                throw ResultsError(path + ": " + p + " does not have one row per automaton");
            FieldInfo fi{name,
                         h5::hasAttribute(v, "unit") ? h5::readStringAttribute(v, "unit") : "",
                         dims.size() > 2 ? static_cast<int>(dims[2]) : 1};
            fields_.push_back(fi);
            impl_->values.push_back(std::move(v));
        }
        impl_->time = h5::openDataset(f, std::string(kParticles) + "/position/time");
        impl_->step = h5::openDataset(f, std::string(kParticles) + "/position/step");
    } catch (const h5::Error& e) {
        throw ResultsError(path + ": " + e.what());
    }
}

ResultsReader::~ResultsReader() = default;
ResultsReader::ResultsReader(ResultsReader&&) noexcept = default;
ResultsReader& ResultsReader::operator=(ResultsReader&&) noexcept = default;

// Every accessor below turns what HDF5 reports about a damaged file (a chunk that does not inflate,
// a dataset of another shape) into a ResultsError naming the file, like the checks on open; the
// whole-dataset reads check the dataset's size against the buffer first (a dataset with more
// values than the reader expects would otherwise be written past its end: found by fuzz_results).
template <class F> auto ResultsReader::guarded(F&& f) const -> decltype(f()) {
    try {
        return f();
    } catch (const h5::Error& e) {
        throw ResultsError(path_ + ": damaged (" + e.what() + ")");
    }
}

namespace {

// The values of a whole dataset: `expected` of them (0: any number, at most what the file could
// hold uncompressed at deflate's best ratio), else a ResultsError naming the dataset.
template <class T>
std::vector<T> readWhole(const std::string& path, hid_t d, hid_t type, const std::string& name,
                         std::size_t expected = 0) {
    std::size_t n = 1;
    for (const hsize_t e : h5::extent(d)) n *= static_cast<std::size_t>(e);
    std::error_code ec;
    const auto bytes = fs::file_size(path, ec);
    const std::size_t most = ec ? std::size_t{1} << 32 : 1100 * static_cast<std::size_t>(bytes);
    if ((expected != 0 && n != expected) || n * sizeof(T) > most)
        throw ResultsError(path + ": " + name + " holds " + std::to_string(n) + " values" +
                           (expected != 0 ? ", expected " + std::to_string(expected) : ""));
    std::vector<T> v(n);
    if (n > 0) h5::readAll(d, type, v.data());
    return v;
}

} // namespace

std::string ResultsReader::finalStateHash() const {
    return guarded([&] {
        h5::Id prov = h5::openGroup(impl_->file, "provenance");
        return h5::hasAttribute(prov, "final_state_hash")
                   ? h5::readStringAttribute(prov, "final_state_hash")
                   : std::string();
    });
}

void ResultsReader::refresh() {
    H5Drefresh(impl_->time);
    H5Drefresh(impl_->step);
    for (auto& v : impl_->values) H5Drefresh(v);
}

std::size_t ResultsReader::frames() const {
    return guarded([&] {
        std::size_t n = static_cast<std::size_t>(h5::rowCount(impl_->time));
        n = std::min<std::size_t>(n, static_cast<std::size_t>(h5::rowCount(impl_->step)));
        for (const auto& v : impl_->values)
            n = std::min<std::size_t>(n, static_cast<std::size_t>(h5::rowCount(v)));
        return n;
    });
}

std::vector<double> ResultsReader::frameTimes() const {
    return guarded([&] {
        auto t = readWhole<double>(path_, impl_->time, H5T_NATIVE_DOUBLE, "position/time");
        t.resize(std::min(t.size(), frames()));
        return t;
    });
}

std::vector<std::int64_t> ResultsReader::frameSteps() const {
    return guarded([&] {
        auto s = readWhole<std::int64_t>(path_, impl_->step, H5T_NATIVE_INT64, "position/step");
        s.resize(std::min(s.size(), frames()));
        return s;
    });
}

const ResultsReader::FieldInfo* ResultsReader::field(const std::string& name) const {
    for (const auto& f : fields_)
        if (f.name == name) return &f;
    return nullptr;
}

std::vector<float> ResultsReader::read(const std::string& name, std::size_t frame) const {
    for (std::size_t k = 0; k < fields_.size(); ++k) {
        if (fields_[k].name != name) continue;
        if (frame >= frames())
            throw ResultsError(path_ + ": frame " + std::to_string(frame) + " of " +
                               std::to_string(frames()));
        return guarded([&] {
            std::vector<float> out(automata_ * static_cast<std::size_t>(fields_[k].components));
            h5::readRow(impl_->values[k], H5T_NATIVE_FLOAT, frame, out.data());
            return out;
        });
    }
    std::string names;
    for (const auto& f : fields_) names += (names.empty() ? "" : ", ") + f.name;
    throw ResultsError(path_ + ": no field '" + name + "' (it has: " + names + ")");
}

std::vector<std::int32_t> ResultsReader::body() const {
    return guarded([&] {
        h5::Id d = h5::openDataset(impl_->file, std::string(kParticles) + "/body");
        return readWhole<std::int32_t>(path_, d, H5T_NATIVE_INT32, "body", automata_);
    });
}

std::vector<std::string> ResultsReader::bodyNames() const {
    return guarded([&] {
        h5::Id d = h5::openDataset(impl_->file, std::string(kParticles) + "/body");
        return h5::readStringsAttribute(d, "names");
    });
}

std::vector<std::int32_t> ResultsReader::material() const {
    return guarded([&] {
        h5::Id d = h5::openDataset(impl_->file, std::string(kParticles) + "/material");
        return readWhole<std::int32_t>(path_, d, H5T_NATIVE_INT32, "material", automata_);
    });
}

std::vector<std::string> ResultsReader::materialNames() const {
    return guarded([&] {
        h5::Id d = h5::openDataset(impl_->file, std::string(kParticles) + "/material");
        return h5::readStringsAttribute(d, "names");
    });
}

std::vector<double> ResultsReader::radius() const {
    return guarded([&] {
        h5::Id d = h5::openDataset(impl_->file, std::string(kParticles) + "/radius");
        return readWhole<double>(path_, d, H5T_NATIVE_DOUBLE, "radius", automata_);
    });
}

std::vector<std::string> ResultsReader::historyColumns() const {
    return guarded([&] {
        h5::Id g = h5::openGroup(impl_->file, "observables");
        return h5::readStringsAttribute(g, "columns");
    });
}

std::vector<double> ResultsReader::history(const std::string& column) const {
    const std::string p = "observables/" + column;
    return guarded([&] {
        if (!h5::exists(impl_->file, p))
            throw ResultsError(path_ + ": no history column " + column);
        h5::Id d = h5::openDataset(impl_->file, p);
        H5Drefresh(d);
        return readWhole<double>(path_, d, H5T_NATIVE_DOUBLE, p);
    });
}

std::vector<std::int32_t> ResultsReader::pairs() const {
    return guarded([&] {
        h5::Id d = h5::openDataset(impl_->file, "connectivity/lattice_pairs");
        return readWhole<std::int32_t>(path_, d, H5T_NATIVE_INT32, "connectivity/lattice_pairs");
    });
}

std::vector<std::int64_t> ResultsReader::brokenStep() const {
    std::vector<std::int64_t> out(pairs().size() / 2, -1);
    return guarded([&] {
        h5::Id p = h5::openDataset(impl_->file, "connectivity/broken/pair");
        h5::Id s = h5::openDataset(impl_->file, "connectivity/broken/step");
        const auto pair =
            readWhole<std::int32_t>(path_, p, H5T_NATIVE_INT32, "connectivity/broken/pair");
        const auto step =
            readWhole<std::int64_t>(path_, s, H5T_NATIVE_INT64, "connectivity/broken/step");
        const std::size_t n = std::min(pair.size(), step.size());
        for (std::size_t k = 0; k < n; ++k)
            if (pair[k] >= 0 && static_cast<std::size_t>(pair[k]) < out.size())
                out[static_cast<std::size_t>(pair[k])] = step[k];
        return out;
    });
}

} // namespace mca::results

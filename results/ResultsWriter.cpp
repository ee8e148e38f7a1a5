// ResultsWriter: results.h5 and the checkpoints of a run, on one writer thread (all HDF5 calls of
// a run happen on it).
//
// results.h5 (docs/results.md): created with the latest file format, every dataset created at
// begin(), then switched to single-writer/multiple-reader mode: a reader may open it while the run
// writes it, and after each frame the file is flushed, so that a run killed at any moment leaves a
// file that opens and holds every frame written before the kill. In each frame the fields' values
// are appended first and the step and time last: a reader takes the length of `time` as the number
// of whole frames.
#include "H5.hpp"
#include "Results.hpp"

#include "mca/Run.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <filesystem>
#include <unistd.h>

namespace mca::results {

namespace fs = std::filesystem;

namespace {

constexpr const char* kParticles = "particles/automata";
constexpr int kDeflate = 4;
// A frame's fields are stored as they are, except those that compress well: shuffle + deflate of
// the shipped penetration's last frame kept 70-81 % of position, velocity, pressure, von Mises and
// plastic strain (float32 of the full state compresses little) at 13 ms a frame on the writer
// thread, which takes that time from the solver's threads on a machine without a free core
// (docs/performance.md "Results and checkpoints"); damage kept 8 % at 0.2 ms.
int frameDeflate(const std::string& field) {
    return field == "damage" ? 1 : 0;
}

std::string utcNow() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}

void fsyncFile(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) return;
    ::fsync(fd);
    ::close(fd);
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

} // namespace

struct ResultsWriter::File {
    std::string path;
    h5::Id file;
    struct Field {
        h5::Id values;
        std::size_t stride;
    };
    std::vector<Field> fields;
    h5::Id step, time;
    std::vector<h5::Id> columns;
    h5::Id brokenPair, brokenStep, brokenTime;
    std::int64_t frames = 0;

    void openDatasets(const std::vector<std::string>& fieldNames,
                      const std::vector<std::string>& historyColumns, std::size_t automata) {
        for (const auto& name : fieldNames) {
            Field f;
            f.values = h5::openDataset(file, std::string(kParticles) + "/" + name + "/value");
            const auto dims = h5::extent(f.values);
            f.stride = dims.size() > 2 ? dims[2] : 1;
            (void)automata;
            fields.push_back(std::move(f));
        }
        step = h5::openDataset(file, std::string(kParticles) + "/position/step");
        time = h5::openDataset(file, std::string(kParticles) + "/position/time");
        for (const auto& c : historyColumns)
            columns.push_back(h5::openDataset(file, "observables/" + c));
        brokenPair = h5::openDataset(file, "connectivity/broken/pair");
        brokenStep = h5::openDataset(file, "connectivity/broken/step");
        brokenTime = h5::openDataset(file, "connectivity/broken/time");
    }
};

ResultsWriter::ResultsWriter(std::string dir) : dir_(std::move(dir)) {
    h5::silence();
    thread_ = std::thread([this] { run(); });
}

ResultsWriter::~ResultsWriter() {
    {
        std::lock_guard lock(mutex_);
        done_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
}

void ResultsWriter::run() {
    h5::silence();
    for (;;) {
        std::function<void()> job;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [this] { return done_ || !jobs_.empty(); });
            if (jobs_.empty()) return;
            job = std::move(jobs_.front());
            jobs_.pop_front();
            busy_ = true;
        }
        room_.notify_all();
        bool failed;
        {
            std::lock_guard lock(mutex_);
            failed = !failure_.empty();
        }
        if (!failed) {
            try {
                job();
            } catch (const std::exception& e) {
                std::lock_guard lock(mutex_);
                failure_ = e.what();
            }
        }
        {
            std::lock_guard lock(mutex_);
            busy_ = false;
        }
        room_.notify_all();
    }
}

void ResultsWriter::post(std::function<void()> job) {
    std::unique_lock lock(mutex_);
    room_.wait(lock, [this] { return jobs_.size() < kMaxQueued; });
    jobs_.push_back(std::move(job));
    lock.unlock();
    wake_.notify_one();
}

std::string ResultsWriter::failure() const {
    std::lock_guard lock(mutex_);
    return failure_;
}

std::int64_t ResultsWriter::framesWritten() const {
    std::lock_guard lock(mutex_);
    return file_ ? file_->frames : 0;
}

void ResultsWriter::begin(RunStatic st) {
    columns_ = st.historyColumns.size();
    FrameData first = st.firstFrame; // the layout stays in st, the values go as frame 0
    post([this, st = std::move(st)] {
        auto f = std::make_unique<File>();
        f->path = (fs::path(dir_) / kResultsFile).string();
        f->file = h5::createFile(f->path);
        const hid_t root = f->file;
        h5::writeAttribute(root, "schema", std::string(kSchema));
        h5::writeAttribute(root, "schema_version", kSchemaVersion);
        h5::writeAttribute(root, "creator", std::string("mca ") + st.version);
        // H5MD's identification group (we follow its layout where it fits; docs/results.md).
        {
            h5::Id g = h5::createGroup(root, "h5md");
            h5::writeAttribute(g, "version", std::vector<std::int64_t>{1, 1});
            h5::Id c = h5::createGroup(g, "creator");
            h5::writeAttribute(c, "name", std::string("MCA Studio"));
            h5::writeAttribute(c, "version", st.version);
        }
        {
            h5::Id g = h5::createGroup(root, "provenance");
            h5::writeString(g, "scene_json", st.sceneJson);
            h5::writeAttribute(g, "solver_version", st.version);
            h5::writeAttribute(g, "created_utc", utcNow());
        }
        const std::size_t n = st.body.size();
        h5::Id part = h5::createGroup(root, kParticles);
        {
            std::vector<std::int32_t> id(n);
            for (std::size_t k = 0; k < n; ++k) id[k] = static_cast<std::int32_t>(k);
            h5::writeArray(part, "id", H5T_NATIVE_INT32, id.data(), n);
            h5::writeArray(part, "body", H5T_NATIVE_INT32, st.body.data(), n);
            h5::writeArray(part, "material", H5T_NATIVE_INT32, st.material.data(), n);
            h5::writeArray(part, "radius", H5T_NATIVE_DOUBLE, st.radius.data(), n);
            h5::Id b = h5::openDataset(part, "body");
            h5::writeAttribute(b, "names", st.bodyNames);
            h5::Id m = h5::openDataset(part, "material");
            h5::writeAttribute(m, "names", st.materialNames);
            h5::Id r = h5::openDataset(part, "radius");
            h5::writeAttribute(r, "unit", std::string("m"));
        }
        std::vector<std::string> names;
        for (const FrameField& ff : st.firstFrame.fields) {
            const std::string g = std::string(kParticles) + "/" + ff.name;
            std::vector<hsize_t> tail{n};
            if (ff.components > 1) tail.push_back(static_cast<hsize_t>(ff.components));
            h5::Id v =
                h5::createRows(root, g + "/value", H5T_IEEE_F32LE, tail, 1, frameDeflate(ff.name));
            h5::writeAttribute(v, "unit", ff.unit);
            names.push_back(ff.name);
            if (ff.name == "position") {
                h5::createRows(root, g + "/step", H5T_STD_I64LE, {}, 256, 0);
                h5::Id t = h5::createRows(root, g + "/time", H5T_IEEE_F64LE, {}, 256, 0);
                h5::writeAttribute(t, "unit", std::string("s"));
            }
        }
        if (names.empty() || names.front() != "position")
            throw h5::Error("the first frame field must be the position");
        for (std::size_t k = 1; k < names.size(); ++k) {
            h5::Id g = h5::openGroup(root, std::string(kParticles) + "/" + names[k]);
            h5::hardLink(g, std::string("/") + kParticles + "/position/step", "step");
            h5::hardLink(g, std::string("/") + kParticles + "/position/time", "time");
        }
        {
            h5::Id g = h5::createGroup(root, "connectivity");
            const std::size_t p = st.pairI.size();
            std::vector<std::int32_t> ij(2 * p);
            for (std::size_t k = 0; k < p; ++k) {
                ij[2 * k] = st.pairI[k];
                ij[2 * k + 1] = st.pairJ[k];
            }
            h5::writeArray(g, "lattice_pairs", H5T_NATIVE_INT32, ij.data(), ij.size());
            h5::createRows(g, "broken/pair", H5T_STD_I32LE, {}, 1024, kDeflate);
            h5::createRows(g, "broken/step", H5T_STD_I64LE, {}, 1024, kDeflate);
            h5::createRows(g, "broken/time", H5T_IEEE_F64LE, {}, 1024, kDeflate);
        }
        {
            h5::Id g = h5::createGroup(root, "observables");
            h5::writeAttribute(g, "columns", st.historyColumns);
            for (const auto& c : st.historyColumns)
                h5::createRows(g, c, H5T_IEEE_F64LE, {}, 1024, kDeflate);
        }
        h5::writeAttribute(part, "fields", names);
        f->openDatasets(names, st.historyColumns, n);
        h5::startSwmrWrite(f->file, f->path);
        {
            std::lock_guard lock(mutex_);
            file_ = std::move(f);
        }
    });
    frame(std::move(first));
}

void ResultsWriter::resume(const StateImage& checkpoint,
                           const std::vector<std::string>& historyColumns) {
    columns_ = historyColumns.size();
    const auto frames = checkpoint.scalarOr<std::int64_t>("run/frames", -1);
    const auto rows = checkpoint.scalarOr<std::int64_t>("run/history_rows", -1);
    const auto events = checkpoint.scalarOr<std::int64_t>("run/broken_events", -1);
    post([this, frames, rows, events, historyColumns] {
        auto f = std::make_unique<File>();
        f->path = (fs::path(dir_) / kResultsFile).string();
        {
            ResultsReader check(f->path); // ours, this version, whole
            if (frames < 0 || static_cast<std::int64_t>(check.frames()) < frames)
                throw ResultsError(f->path + " holds " + std::to_string(check.frames()) +
                                   " frames, the checkpoint counts " + std::to_string(frames));
        }
        f->file = h5::openKilledForWrite(f->path);
        h5::Id part = h5::openGroup(f->file, kParticles);
        const std::vector<std::string> names = h5::readStringsAttribute(part, "fields");
        h5::Id obs = h5::openGroup(f->file, "observables");
        const std::vector<std::string> columns = h5::readStringsAttribute(obs, "columns");
        if (columns != historyColumns)
            throw ResultsError(f->path + ": its history columns are not this run's");
        f->openDatasets(names, columns, 0);
        for (auto& fd : f->fields) h5::truncateRows(fd.values, static_cast<hsize_t>(frames));
        h5::truncateRows(f->step, static_cast<hsize_t>(frames));
        h5::truncateRows(f->time, static_cast<hsize_t>(frames));
        for (auto& c : f->columns) h5::truncateRows(c, static_cast<hsize_t>(rows));
        for (auto* d : {&f->brokenPair, &f->brokenStep, &f->brokenTime})
            h5::truncateRows(*d, static_cast<hsize_t>(events));
        f->frames = frames;
        h5::flush(f->file, f->path);
        h5::startSwmrWrite(f->file, f->path);
        std::lock_guard lock(mutex_);
        file_ = std::move(f);
    });
}

void ResultsWriter::frame(FrameData fr) {
    flushRows();
    post([this, fr = std::move(fr)] {
        File& f = *file_;
        if (fr.fields.size() != f.fields.size()) throw h5::Error("a frame with other fields");
        for (std::size_t k = 0; k < fr.fields.size(); ++k)
            h5::appendRows(f.fields[k].values, H5T_NATIVE_FLOAT, fr.fields[k].values.data(), 1);
        h5::appendRows(f.step, H5T_NATIVE_INT64, &fr.step, 1);
        h5::appendRows(f.time, H5T_NATIVE_DOUBLE, &fr.time, 1);
        h5::flush(f.file, f.path);
        std::lock_guard lock(mutex_);
        ++f.frames;
    });
}

void ResultsWriter::broken(const std::vector<std::int32_t>& pairs, std::int64_t step, double time) {
    post([this, pairs, step, time] {
        File& f = *file_;
        const std::vector<std::int64_t> steps(pairs.size(), step);
        const std::vector<double> times(pairs.size(), time);
        h5::appendRows(f.brokenPair, H5T_NATIVE_INT32, pairs.data(), pairs.size());
        h5::appendRows(f.brokenStep, H5T_NATIVE_INT64, steps.data(), steps.size());
        h5::appendRows(f.brokenTime, H5T_NATIVE_DOUBLE, times.data(), times.size());
    });
}

void ResultsWriter::historyRow(const std::vector<double>& row) {
    rows_.insert(rows_.end(), row.begin(), row.end());
    if (rows_.size() >= 256 * std::max<std::size_t>(columns_, 1)) flushRows();
}

void ResultsWriter::flushRows() {
    if (rows_.empty() || columns_ == 0) return;
    post([this, rows = std::move(rows_), c = columns_] {
        File& f = *file_;
        const std::size_t n = rows.size() / c;
        std::vector<double> col(n);
        for (std::size_t j = 0; j < c && j < f.columns.size(); ++j) {
            for (std::size_t r = 0; r < n; ++r) col[r] = rows[r * c + j];
            h5::appendRows(f.columns[j], H5T_NATIVE_DOUBLE, col.data(), n);
        }
    });
    rows_.clear();
}

void ResultsWriter::checkpoint(StateImage image, std::int64_t step, double time) {
    flushRows();
    const int slot = nextSlot_;
    nextSlot_ = 1 - nextSlot_;
    post([this, image = std::move(image), step, time, slot] {
        if (file_) h5::flush(file_->file, file_->path); // what the checkpoint counts is on disk
        const std::string path = (fs::path(dir_) / kCheckpointSlots[slot]).string();
        const std::string partial = path + ".partial";
        {
            h5::Id f = h5::createFile(partial);
            h5::writeAttribute(f, "schema", std::string(kCheckpointSchema));
            h5::writeAttribute(f, "schema_version", kSchemaVersion);
            h5::writeAttribute(f, "step", step);
            h5::writeAttribute(f, "time", time);
            h5::writeAttribute(f, "solver_version", std::string(solverVersion()));
            h5::Id g = h5::createGroup(f, "state");
            for (const StateImage::Entry& e : image.entries) {
                h5::writeArray(g, e.name, memType(e.type), e.bytes.data(), e.count, e.scalar);
            }
            h5::writeAttribute(f, "complete", std::int64_t{1}); // last: a whole checkpoint
            f.close("close " + partial);
        }
        fsyncFile(partial);
        std::error_code ec;
        fs::rename(partial, path, ec);
        if (ec) throw ResultsError("cannot rename " + partial + ": " + ec.message());
    });
}

void ResultsWriter::finish(bool complete, std::uint64_t finalStateHash) {
    flushRows();
    post([this, complete, finalStateHash] {
        if (!file_) return;
        // An interrupted run's file (complete = false) gets no final hash: it reads as a killed
        // run's, which --resume continues.
        if (complete) {
            char hex[24];
            std::snprintf(hex, sizeof hex, "%016llx",
                          static_cast<unsigned long long>(finalStateHash));
            h5::Id prov = h5::openGroup(file_->file, "provenance");
            h5::writeAttribute(prov, "final_state_hash", std::string(hex));
        }
        h5::flush(file_->file, file_->path);
        File& f = *file_;
        f.fields.clear();
        f.columns.clear();
        f.step.reset();
        f.time.reset();
        f.brokenPair.reset();
        f.brokenStep.reset();
        f.brokenTime.reset();
        f.file.close("close " + f.path);
    });
    std::unique_lock lock(mutex_);
    room_.wait(lock, [this] { return jobs_.empty() && !busy_; });
}

} // namespace mca::results

// mca_results: a run's results file (results.h5), its checkpoints and their export to ParaView
// and OVITO (docs/results.md "results.h5"). HDF5 lives here, never in mca_core; the CLI and the
// GUI link this library.
//
//   ResultsWriter   the RunOutput of runScene: results.h5 and checkpoint-{a,b}.h5, on one writer
//                   thread (the solver hands over copies and does not wait on the disk, unless
//                   the writer falls kMaxQueued jobs behind).
//   loadCheckpoint  the newest whole checkpoint of a run directory (mca run --resume).
//   ResultsReader   reads results.h5 back (frames, static data, history), checking that it is
//                   ours, of this schema version and whole.
//   writeXdmf       the .xdmf beside results.h5 that ParaView opens (a temporal collection).
//   exportVtp       VTK XML PolyData per frame and a .pvd (ParaView, OVITO).
#pragma once

#include "mca/RunOutput.hpp"
#include "mca/StateArchive.hpp"

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace mca::results {

inline constexpr const char* kResultsFile = "results.h5";
inline constexpr const char* kXdmfFile = "results.xdmf";
inline constexpr const char* kSchema = "mca-results";
inline constexpr const char* kCheckpointSchema = "mca-checkpoint";
inline constexpr std::int64_t kSchemaVersion = 1;
inline constexpr const char* kCheckpointSlots[2] = {"checkpoint-a.h5", "checkpoint-b.h5"};

// A results or checkpoint file that cannot be used: the message names the file and what is
// wrong (the CLI exits 2 with it, the GUI shows it).
class ResultsError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class ResultsWriter final : public RunOutput {
public:
    static constexpr std::size_t kMaxQueued = 16;
    explicit ResultsWriter(std::string dir);
    ~ResultsWriter() override;
    ResultsWriter(const ResultsWriter&) = delete;
    ResultsWriter& operator=(const ResultsWriter&) = delete;

    void begin(RunStatic data) override;
    void resume(const StateImage& checkpoint,
                const std::vector<std::string>& historyColumns) override;
    void frame(FrameData frame) override;
    void broken(const std::vector<std::int32_t>& pairs, std::int64_t step, double time) override;
    void historyRow(const std::vector<double>& row) override;
    void checkpoint(StateImage image, std::int64_t step, double time) override;
    void finish(bool complete, std::uint64_t finalStateHash) override;
    std::string failure() const override;

    // Bytes of results.h5 and the frames written so far (after finish: of the whole run).
    std::int64_t framesWritten() const;

private:
    struct File; // the open results.h5 and its datasets (writer thread only)
    void post(std::function<void()> job);
    void flushRows();
    void run();

    std::string dir_;
    std::unique_ptr<File> file_;
    std::vector<double> rows_; // history rows not yet posted, row-major
    std::size_t columns_ = 0;
    int nextSlot_ = 0;

    mutable std::mutex mutex_;
    std::condition_variable wake_, room_;
    std::deque<std::function<void()>> jobs_;
    bool done_ = false, busy_ = false;
    std::string failure_;
    std::thread thread_;
};

struct Checkpoint {
    std::string path;
    std::int64_t step = 0;
    double time = 0.0;
    std::string sceneJson, version;
    StateImage image;
};

// The newest checkpoint of dir that reads whole; ResultsError if none does (saying why).
Checkpoint loadCheckpoint(const std::string& dir);
// A checkpoint file's content (ResultsError naming the file when it is not one of ours).
Checkpoint readCheckpoint(const std::string& path);

class ResultsReader {
public:
    // Opens path (SWMR read: also while a run writes it) and checks it; ResultsError otherwise.
    explicit ResultsReader(const std::string& path);
    ~ResultsReader();
    ResultsReader(ResultsReader&&) noexcept;
    ResultsReader& operator=(ResultsReader&&) noexcept;

    const std::string& path() const { return path_; }
    const std::string& sceneJson() const { return sceneJson_; }
    const std::string& solverVersion() const { return version_; }
    // The final state's hash (16 hex digits) of a finished run, "" while it runs or if killed.
    std::string finalStateHash() const;
    std::size_t automata() const { return automata_; }
    // Frames whose every field is written (a file being written may hold part of one more).
    std::size_t frames() const;
    std::vector<double> frameTimes() const;
    std::vector<std::int64_t> frameSteps() const;
    struct FieldInfo {
        std::string name, unit;
        int components;
    };
    const std::vector<FieldInfo>& fields() const { return fields_; }
    const FieldInfo* field(const std::string& name) const;
    // One field of frame k: automata() x components values.
    std::vector<float> read(const std::string& field, std::size_t frame) const;
    std::vector<std::int32_t> body() const;
    std::vector<std::string> bodyNames() const;
    std::vector<std::int32_t> material() const;
    std::vector<std::string> materialNames() const;
    std::vector<double> radius() const;
    // The history columns (as history.csv's header) and one column's values.
    std::vector<std::string> historyColumns() const;
    std::vector<double> history(const std::string& column) const;
    // Lattice pairs and the step each broke at (-1: never, up to the last frame written).
    std::vector<std::int32_t> pairs() const; // i0, j0, i1, j1, ...
    std::vector<std::int64_t> brokenStep() const;
    // Refresh the extents a SWMR writer has grown since the file was opened.
    void refresh();

private:
    // f(), with HDF5's errors about a damaged file as ResultsErrors naming it.
    template <class F> auto guarded(F&& f) const -> decltype(f());
    struct Impl;
    std::unique_ptr<Impl> impl_;
    std::string path_, sceneJson_, version_;
    std::size_t automata_ = 0;
    std::vector<FieldInfo> fields_;
};

// The .xdmf (XDMF 3) of a results file: a temporal collection of Polyvertex grids, each field an
// attribute read by a HyperSlab of the frame's row of results.h5. Written under .partial, renamed.
void writeXdmf(const std::string& resultsPath, const std::string& xdmfPath);

// VTK XML PolyData (.vtp, ASCII-free raw little-endian appended data, uncompressed) per frame in
// outDir, and outDir/results.pvd listing them with their times. Returns the frames written.
std::size_t exportVtp(const std::string& resultsPath, const std::string& outDir);

} // namespace mca::results

// ResultsReplay: a run's results.h5 read back as the view's snapshots and the plots' history, for
// the replay window and the video export (docs/results.md "results.h5").
//
// open() checks the file (mca::results::ResultsReader: ours, of this version, whole) and reads the
// static data, the frames' times and the history; frame(k) fills a Snapshot (positions, radius and
// every field of the view) from frame k. Reads happen on the calling (GUI) thread: a frame of the
// shipped penetration is under a MB read (stored uncompressed but for damage), a few milliseconds
// (docs/performance.md "Results and checkpoints").
#pragma once

#include "mca/Snapshot.hpp"

#include <QString>

#include <memory>
#include <vector>

namespace mca::results {
class ResultsReader;
}

namespace mca::ui {

class ResultsReplay {
public:
    ResultsReplay();
    ~ResultsReplay();
    ResultsReplay(const ResultsReplay&) = delete;
    ResultsReplay& operator=(const ResultsReplay&) = delete;

    // path: a results.h5 or the run directory holding one. False with the reason in `error`.
    bool open(const QString& path, QString* error);
    bool isOpen() const { return reader_ != nullptr; }
    QString path() const { return path_; }
    QString sceneName() const { return sceneName_; }
    std::size_t frames() const { return times_.size(); }
    const std::vector<double>& times() const { return times_; }
    // The frame nearest to time t (s).
    std::size_t frameAt(double t) const;
    // Frame k as a snapshot (its storage reused). False with the reason when it cannot be read.
    bool frame(std::size_t k, Snapshot& out, QString* error) const;
    const SeriesHistory& history() const { return history_; }

private:
    std::unique_ptr<results::ResultsReader> reader_;
    QString path_, sceneName_;
    std::vector<double> times_;
    std::vector<std::int64_t> steps_;
    std::vector<float> radius_;
    std::vector<std::int32_t> body_, material_;
    std::vector<std::string> bodyNames_, materialNames_;
    SeriesHistory history_;
};

} // namespace mca::ui

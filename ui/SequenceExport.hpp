// SequenceExport: pictures of a run at simulated times 0, T, 2T, ... up to the end time, written
// as DIR/frame-0000.png, frame-0001.png, ... (mca-studio --offscreen SCENE --export-sequence DIR
// --every T, and the window's File > Export image sequence...).
//
// A SequenceExporter runs its own SolverRunner (the solver's thread does the work) and is driven
// by a timer on the thread that made it, so the GUI stays responsive: the runner pauses at each
// frame's time (pauseAt), the exporter renders that snapshot with its OffscreenRenderer, writes
// it as frame-NNNN.png.partial and renames it into place, then resumes the run. A frame whose time
// the run reaches by its end (the last, at the end time) is taken from the final snapshot. An
// unstable run ends the sequence with the picture of its last state (exit code 3 in the CLI);
// cancel() stops it, keeping the frames written so far.
//
// The frames are one movie: one camera (fitted to the first frame, so the scale bar stays) and
// one colour range: the options' fixed range, or, when it is automatic, the field's range over
// all the frames' times, found by a first pass of the run (no pictures) before the second one
// renders (the run is deterministic: both go through the same states).
//
// The folder must be new or empty; an existing non-empty one is refused unless `overwrite`, and
// then its old frame-*.png (and *.partial) files are removed first so that no stale frame stays.
#pragma once

#include "AutomataLayer.hpp"

#include "mca/SceneDesc.hpp"
#include "mca/Snapshot.hpp"
#include "mca/SolverRunner.hpp"

#include <QObject>
#include <QSize>
#include <QString>
#include <QTextStream>
#include <QTimer>

#include <memory>

namespace mca {
class SolverRunner;
}

namespace mca::ui {

class OffscreenRenderer;

struct SequenceOptions {
    QString dir;
    double every = 0.0; // s between frames, > 0
    Field field = Field::Pressure;
    ColourRange range;
    QSize size{1280, 720};
    bool overwrite = false;
    bool arrows = false, cracks = false;
    int niceness = 0, threads = 0; // of the solver thread (RunnerOptions)
};

class SequenceExporter : public QObject {
    Q_OBJECT

public:
    enum class Outcome { Written, Unstable, Failed, Cancelled };
    Q_ENUM(Outcome)

    SequenceExporter(const SceneDesc& scene, SequenceOptions options, QObject* parent = nullptr);
    ~SequenceExporter() override;

    // Frames of the sequence: floor(end / every) + 1, at k * every.
    static int frameCount(double endTime, double every);
    static QString framePath(const QString& dir, int k);
    // Checks and prepares the folder (see the header comment). False with the reason otherwise.
    static bool prepareDir(const QString& dir, bool overwrite, QString* error);

    // Validates the options, prepares the folder and starts the run. False with the reason
    // (nothing started) when the options or the folder are refused.
    bool start(QString* error);
    void cancel();
    bool running() const { return running_; }
    int framesWritten() const { return written_; }
    int framesTotal() const { return total_; }
    Outcome outcome() const { return outcome_; }
    QString message() const { return message_; }

signals:
    void progress(int written, int total);
    void finished(mca::ui::SequenceExporter::Outcome outcome, const QString& message);

private:
    void poll();
    bool writeFrame(const Snapshot& s);
    void measure(const Snapshot& s, bool final);
    void finish(Outcome o, const QString& message);

    SceneDesc scene_;
    SequenceOptions o_;
    std::unique_ptr<SolverRunner> runner_;
    RunnerOptions ro_;
    std::unique_ptr<OffscreenRenderer> renderer_;
    QTimer timer_;
    int total_ = 0, written_ = 0, measured_ = 0;
    bool measuring_ = false, ranged_ = false;
    double lo_ = 0.0, hi_ = 0.0; // the field's range over the frames (first pass)
    bool running_ = false;
    Outcome outcome_ = Outcome::Written;
    QString message_;
};

// The CLI job: runs `scene` and writes the sequence, reporting to `err`; returns the exit code
// (0 written, 2 invalid input or a scene that cannot run, 3 unstable).
int runSequenceExport(const SceneDesc& scene, const SequenceOptions& options, QTextStream& err);

} // namespace mca::ui

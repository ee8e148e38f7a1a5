// SequenceExport: the frame-by-frame export (see the header).
#include "SequenceExport.hpp"

#include "OffscreenRenderer.hpp"

#include "mca/SolverRunner.hpp"

#include <QDir>
#include <QEventLoop>
#include <QFile>
#include <QFileInfo>

#include <algorithm>
#include <cmath>

namespace mca::ui {

SequenceExporter::SequenceExporter(const SceneDesc& scene, SequenceOptions options, QObject* parent)
    : QObject(parent), scene_(scene), o_(std::move(options)) {
    timer_.setInterval(5);
    connect(&timer_, &QTimer::timeout, this, &SequenceExporter::poll);
}

SequenceExporter::~SequenceExporter() = default;

int SequenceExporter::frameCount(double endTime, double every) {
    if (!(every > 0.0) || !(endTime >= 0.0)) return 0;
    return static_cast<int>(std::floor(endTime / every * (1.0 + 1e-12))) + 1;
}

QString SequenceExporter::framePath(const QString& dir, int k) {
    return QDir(dir).filePath(QString("frame-%1.png").arg(k, 4, 10, QChar('0')));
}

bool SequenceExporter::prepareDir(const QString& dir, bool overwrite, QString* error) {
    auto fail = [&](const QString& why) {
        if (error) *error = why;
        return false;
    };
    const QFileInfo info(dir);
    if (info.exists() && !info.isDir())
        return fail(QString("--export-sequence %1: exists and is not a folder").arg(dir));
    QDir d(dir);
    if (info.exists()) {
        const QStringList entries =
            d.entryList(QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden);
        if (!entries.isEmpty() && !overwrite)
            return fail(QString("--export-sequence %1: the folder exists and is not empty; pass "
                                "--overwrite to replace its frames, or choose another folder")
                            .arg(dir));
        for (const QString& f : d.entryList({"frame-*.png", "*.partial"}, QDir::Files))
            if (!d.remove(f))
                return fail(QString("%1: cannot remove the old frame %2").arg(dir, f));
        return true;
    }
    if (!QFileInfo(info.absolutePath()).isDir())
        return fail(QString("--export-sequence %1: the folder %2 does not exist")
                        .arg(dir, info.absolutePath()));
    if (!QDir().mkdir(info.absoluteFilePath()))
        return fail(QString("--export-sequence %1: cannot create the folder").arg(dir));
    return true;
}

bool SequenceExporter::start(QString* error) {
    const double end = scene_.solver.endTime;
    if (!(o_.every > 0.0) || !std::isfinite(o_.every) || o_.every > end) {
        if (error)
            *error = QString("--every %1: out of range; allowed 0 < T <= %2 s (the scene's "
                             "solver.end_time)")
                         .arg(o_.every)
                         .arg(end);
        return false;
    }
    total_ = frameCount(end, o_.every);
    if (total_ > 100000) {
        if (error)
            *error = QString("--every %1: %2 frames; at most 100000 (choose a longer interval)")
                         .arg(o_.every)
                         .arg(total_);
        return false;
    }
    if (!prepareDir(o_.dir, o_.overwrite, error)) return false;
    RunnerOptions ro;
    ro.fields = FieldMask::only(o_.field).withCracks(o_.cracks);
    if (o_.arrows) ro.fields = ro.fields.with(Field::VelocityX).with(Field::VelocityY);
    ro.publishInterval = 0.5; // the frames are taken when the runner pauses
    ro.startPaused = true;
    ro.niceness = o_.niceness;
    ro.threads = o_.threads;
    renderer_ = std::make_unique<OffscreenRenderer>();
    renderer_->setOverlays(o_.arrows, o_.cracks);
    written_ = 0;
    measured_ = 0;
    ranged_ = false;
    measuring_ = o_.range.automatic; // a first pass finds the range over the frames
    running_ = true;
    ro_ = ro;
    runner_ = std::make_unique<SolverRunner>(scene_, ro);
    timer_.start();
    emit progress(0, total_);
    return true;
}

void SequenceExporter::cancel() {
    if (!running_) return;
    finish(Outcome::Cancelled,
           QString("cancelled after %1 of %2 frames").arg(written_).arg(total_));
}

void SequenceExporter::poll() {
    if (!running_ || !runner_) return;
    if (!runner_->takeNewest()) return;
    const Snapshot& s = runner_->snapshot();
    if (s.state == RunState::Failed)
        return finish(Outcome::Failed, QString::fromStdString(s.message));
    const double due = (measuring_ ? measured_ : written_) * o_.every;
    const bool final = isFinal(s.state);
    const bool ready = final || (s.state == RunState::Paused && s.time >= due * (1.0 - 1e-9));
    if (!ready) return;
    if (measuring_) return measure(s, final);
    if (!writeFrame(s)) return;
    emit progress(written_, total_);
    if (s.state == RunState::Unstable)
        return finish(Outcome::Unstable, QString::fromStdString(s.message));
    if (final || written_ >= total_) {
        if (written_ < total_) message_ = QString("the run ended at t = %1 s").arg(s.time);
        return finish(Outcome::Written, message_);
    }
    runner_->pauseAt(written_ * o_.every);
    runner_->resume();
}

// The first pass: the field's range at the frames' times; at its end the second pass starts, with
// that range fixed (the run is deterministic: it goes through the same states).
void SequenceExporter::measure(const Snapshot& s, bool final) {
    if (s.hasField(o_.field))
        for (float v : s.field(o_.field)) {
            if (!std::isfinite(v)) continue;
            if (!ranged_) lo_ = hi_ = v;
            ranged_ = true;
            lo_ = std::min(lo_, static_cast<double>(v));
            hi_ = std::max(hi_, static_cast<double>(v));
        }
    ++measured_;
    if (!final && measured_ < total_) {
        runner_->pauseAt(measured_ * o_.every);
        runner_->resume();
        return;
    }
    measuring_ = false;
    if (ranged_ && hi_ > lo_) {
        o_.range.automatic = false;
        o_.range.min = lo_;
        o_.range.max = hi_;
    }
    runner_.reset(); // joins the first pass's thread
    runner_ = std::make_unique<SolverRunner>(scene_, ro_);
}

bool SequenceExporter::writeFrame(const Snapshot& s) {
    // One camera for the whole sequence: fitted to the first frame.
    const QImage image = renderer_->render(s, o_.field, o_.range, o_.size, written_ == 0);
    const QString path = framePath(o_.dir, written_);
    const QString partial = path + ".partial";
    QFile f(partial);
    if (!f.open(QIODevice::WriteOnly) || !image.save(&f, "PNG")) {
        f.close();
        QFile::remove(partial);
        finish(Outcome::Failed, QString("%1: cannot write: %2").arg(partial, f.errorString()));
        return false;
    }
    f.close();
    QFile::remove(path);
    if (!QFile::rename(partial, path)) {
        finish(Outcome::Failed, QString("%1: cannot rename to %2").arg(partial, path));
        return false;
    }
    ++written_;
    return true;
}

void SequenceExporter::finish(Outcome o, const QString& message) {
    timer_.stop();
    running_ = false;
    outcome_ = o;
    message_ = message;
    runner_.reset(); // stops and joins the solver thread
    emit finished(o, message);
}

int runSequenceExport(const SceneDesc& scene, const SequenceOptions& options, QTextStream& err) {
    SequenceExporter job(scene, options);
    QEventLoop loop;
    QObject::connect(&job, &SequenceExporter::finished, &loop, &QEventLoop::quit);
    int lastReported = -1;
    QObject::connect(&job, &SequenceExporter::progress, &job, [&](int written, int total) {
        if (written == total || written - lastReported >= std::max(1, total / 10)) {
            lastReported = written;
            err << "frames: " << written << " of " << total << "\n";
            err.flush();
        }
    });
    QString error;
    if (!job.start(&error)) {
        err << error << "\n";
        return 2;
    }
    loop.exec();
    switch (job.outcome()) {
    case SequenceExporter::Outcome::Written:
        err << "wrote " << job.framesWritten() << " frames to " << options.dir << " ("
            << options.size.width() << "x" << options.size.height() << ", "
            << fieldInfo(options.field).name << " every " << options.every << " s)\n";
        if (!job.message().isEmpty()) err << job.message() << "\n";
        return 0;
    case SequenceExporter::Outcome::Unstable:
        err << "wrote " << job.framesWritten() << " frames to " << options.dir
            << "; the last is the last state of the run\n"
            << job.message() << "\n";
        return 3;
    case SequenceExporter::Outcome::Failed:
    case SequenceExporter::Outcome::Cancelled:
        break;
    }
    err << job.message() << "\n";
    return 2;
}

} // namespace mca::ui

// OffscreenExport: the batch picture job (see the header for its contract and exit codes).
#include "OffscreenExport.hpp"

#include "GraphicsSetup.hpp"
#include "OffscreenRenderer.hpp"
#include "SequenceExport.hpp"

#include "mca/SceneIO.hpp"
#include "mca/SolverRunner.hpp"

#include <QDir>
#include <QFileInfo>
#include <QRegularExpression>

#include <chrono>

namespace mca::ui {

namespace {
constexpr int kExitOk = 0, kExitNoDisplay = 1, kExitInvalid = 2, kExitUnstable = 3;
}

std::optional<QSize> parseImageSize(const QString& text, QString* error) {
    static const QRegularExpression re("^\\s*(\\d{1,6})\\s*[xX]\\s*(\\d{1,6})\\s*$");
    const auto m = re.match(text);
    const int w = m.hasMatch() ? m.captured(1).toInt() : 0;
    const int h = m.hasMatch() ? m.captured(2).toInt() : 0;
    if (!m.hasMatch() || w < 16 || h < 16 || w > 16384 || h > 16384) {
        if (error)
            *error = QString("--size %1: expected WIDTHxHEIGHT in pixels, each 16 to 16384, "
                             "e.g. 1920x1080").arg(text);
        return std::nullopt;
    }
    return QSize(w, h);
}

namespace {

// The --field and the scene (with --set) of an export; false after writing the message.
bool loadFieldAndScene(const OffscreenExportOptions& o, QTextStream& err, std::optional<Field>& field,
                       SceneDesc& scene) {
    field = fieldFromName(o.field.toStdString());
    if (!field) {
        err << "--field " << o.field << ": unknown field; allowed: "
            << QString::fromStdString(fieldNameList()) << "\n";
        return false;
    }
    try {
        std::vector<std::string> overrides;
        for (const QString& s : o.overrides) overrides.push_back(s.toStdString());
        scene = loadScene(o.scenePath.toStdString(), overrides);
    } catch (const SceneError& e) {
        err << e.what() << "\n";
        return false;
    }
    return true;
}

int runSequence(const OffscreenExportOptions& o, QTextStream& err) {
    if (!o.imagePath.isEmpty() || o.atTime) {
        err << "--export-sequence: give either it or --export-image (with --at-time), not both\n";
        return kExitInvalid;
    }
    if (!o.every) {
        err << "--export-sequence: needs --every T (the simulated time between frames, s)\n";
        return kExitInvalid;
    }
    std::optional<Field> field;
    SceneDesc scene;
    if (!loadFieldAndScene(o, err, field, scene)) return kExitInvalid;
    const double end = scene.solver.endTime;
    if (!(*o.every > 0.0 && *o.every <= end)) {
        err << "--every " << *o.every << ": out of range; allowed 0 < T <= " << end
            << " s (the scene's solver.end_time)\n";
        return kExitInvalid;
    }
    // Refused before the display check and the run, like an existing --export-image.
    const QFileInfo dir(o.sequenceDir);
    if (dir.exists() && !o.overwrite &&
        (!dir.isDir() || !QDir(o.sequenceDir).isEmpty(QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden))) {
        err << "--export-sequence " << o.sequenceDir
            << (dir.isDir() ? ": the folder exists and is not empty; pass --overwrite to replace "
                              "its frames, or choose another folder\n"
                            : ": exists and is not a folder\n");
        return kExitInvalid;
    }
    QString why;
    if (!haveXDisplay(&why)) {
        err << why << "\n";
        return kExitNoDisplay;
    }
    SequenceOptions so;
    so.dir = o.sequenceDir;
    so.every = *o.every;
    so.field = *field;
    so.size = o.size;
    so.overwrite = o.overwrite;
    so.arrows = o.arrows;
    so.cracks = o.cracks;
    return runSequenceExport(scene, so, err);
}

} // namespace

int runOffscreenExport(const OffscreenExportOptions& o, QTextStream& err) {
    if (!o.sequenceDir.isEmpty()) return runSequence(o, err);
    if (o.every) {
        err << "--every: only with --export-sequence DIR\n";
        return kExitInvalid;
    }
    if (o.imagePath.isEmpty()) {
        err << "--export-image: required with --offscreen (the PNG file to write), or "
               "--export-sequence DIR --every T\n";
        return kExitInvalid;
    }
    if (QFileInfo::exists(o.imagePath) && !o.overwrite) {
        err << "--export-image " << o.imagePath
            << ": already exists; pass --overwrite to replace it, or choose another name\n";
        return kExitInvalid;
    }
    const QFileInfo out(o.imagePath);
    if (!out.absoluteDir().exists()) {
        err << "--export-image " << o.imagePath << ": the folder " << out.absolutePath()
            << " does not exist\n";
        return kExitInvalid;
    }
    std::optional<Field> field;
    SceneDesc scene;
    if (!loadFieldAndScene(o, err, field, scene)) return kExitInvalid;
    const double endTime = scene.solver.endTime;
    const double at = o.atTime.value_or(endTime);
    if (!(at >= 0.0 && at <= endTime)) {
        err << "--at-time " << at << ": out of range; allowed 0 <= T <= " << endTime
            << " s (the scene's solver.end_time)\n";
        return kExitInvalid;
    }
    QString why;
    if (!haveXDisplay(&why)) {
        err << why << "\n";
        return kExitNoDisplay;
    }

    RunnerOptions ro;
    ro.fields = FieldMask::only(*field).withCracks(o.cracks);
    if (o.arrows) ro.fields = ro.fields.with(Field::VelocityX).with(Field::VelocityY);
    ro.publishInterval = 0.5; // progress only; the picture is taken when the runner pauses
    ro.startPaused = at <= 0.0;
    if (at < endTime && at > 0.0) ro.pauseAtTime = at;
    SolverRunner runner(scene, ro);
    const auto start = std::chrono::steady_clock::now();
    auto lastReport = start;
    runner.waitFor(
        [&](const Snapshot& s) {
            const auto now = std::chrono::steady_clock::now();
            if (now - lastReport > std::chrono::seconds(5)) {
                lastReport = now;
                err << "running: t = " << s.time << " s of " << at << " s, step " << s.step << "\n";
                err.flush();
            }
            return isFinal(s.state) || (s.state == RunState::Paused && s.time >= at);
        },
        std::chrono::hours(24 * 365));
    const Snapshot& s = runner.snapshot();
    if (s.state == RunState::Failed) {
        err << QString::fromStdString(s.message) << "\n";
        return kExitInvalid;
    }

    OffscreenRenderer renderer;
    renderer.setOverlays(o.arrows, o.cracks);
    const QImage image = renderer.render(s, *field, ColourRange{}, o.size);
    QString error;
    if (!writePngAtomically(image, o.imagePath, o.overwrite, &error)) {
        err << error << "\n";
        return kExitInvalid;
    }
    err << "wrote " << o.imagePath << " (" << o.size.width() << "x" << o.size.height() << ", "
        << fieldInfo(*field).name << " at t = " << s.time << " s, step " << s.step << ")\n";
    if (s.state == RunState::Unstable) {
        err << QString::fromStdString(s.message) << "\n";
        return kExitUnstable;
    }
    return kExitOk;
}

} // namespace mca::ui

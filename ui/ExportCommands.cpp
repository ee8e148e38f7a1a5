// ExportCommands: the exports and their dialogs, moved out of MainWindow.
#include "ExportCommands.hpp"

#include "CsvExport.hpp"
#include "FileDialogs.hpp"
#include "LivePlot.hpp"
#include "OffscreenExport.hpp"
#include "OffscreenRenderer.hpp"
#include "RunController.hpp"
#include "SceneDocument.hpp"
#include "SequenceExport.hpp"
#include "ViewPanel.hpp"

#include <QDir>
#include <QInputDialog>
#include <QProgressDialog>
#include <QWidget>

#include <algorithm>

namespace mca::ui {

ExportCommands::ExportCommands(QWidget* window, RunController* run, ViewPanel* view,
                               SceneDocument* doc, LivePlot* plot, Hooks hooks)
    : QObject(window), window_(window), run_(run), view_(view), doc_(doc), plot_(plot),
      hooks_(std::move(hooks)) {}

ExportCommands::~ExportCommands() {
    if (sequence_) sequence_->cancel(); // stops its solver thread
}

bool ExportCommands::image(const QString& path, QSize size, QString* error) {
    const Snapshot* s = run_->snapshot();
    if (!s) {
        if (error) *error = tr("nothing to export: no run has produced a snapshot");
        return false;
    }
    if (!exporter_) exporter_ = std::make_unique<OffscreenRenderer>();
    exporter_->setOverlays(view_->arrowsShown(), view_->cracksShown());
    const QImage picture = exporter_->render(*s, view_->field(), view_->range(), size);
    // Replacing a file was confirmed by the save dialog (or is the caller's decision).
    return writePngAtomically(picture, path, true, error);
}

bool ExportCommands::seriesCsv(const QString& path, QString* error) {
    if (!writeSeriesCsv(run_->history(), path, error)) return false;
    emit seriesWritten();
    return true;
}

bool ExportCommands::fieldCsv(const QString& path, QString* error) {
    const Snapshot* s = run_->snapshot();
    if (!s) {
        if (error) *error = tr("nothing to export: no run has produced a snapshot");
        return false;
    }
    return writeFieldCsv(*s, path, error);
}

std::optional<QSize> ExportCommands::askImageSize(const QString& failure) {
    bool ok = false;
    const QString text =
        QInputDialog::getText(window_, tr("Image size"), tr("Width x height in pixels:"),
                              QLineEdit::Normal, exportSize_, &ok);
    if (!ok) return std::nullopt;
    QString error;
    const auto size = parseImageSize(text, &error);
    if (!size) {
        hooks_.error(failure, error);
        return std::nullopt;
    }
    exportSize_ = text;
    return size;
}

QString ExportCommands::askFile(const QString& title, const QString& filter,
                                const QString& suffix) {
    return askSaveFile(window_, FileKind::Export, title, filter, suffix);
}

void ExportCommands::imageDialog() {
    const QString path = askFile(tr("Export image"), tr("PNG images (*.png)"), "png");
    if (path.isEmpty()) return;
    const auto size = askImageSize(tr("Cannot export the image"));
    if (!size) return;
    QString error;
    if (!image(path, *size, &error)) return hooks_.error(tr("Cannot export the image"), error);
    hooks_.status(tr("Wrote %1").arg(path));
}

void ExportCommands::seriesDialog() {
    const QString path = askFile(tr("Export time series"), tr("CSV files (*.csv)"), "csv");
    QString error;
    if (path.isEmpty()) return;
    if (!seriesCsv(path, &error)) return hooks_.error(tr("Cannot export"), error);
    hooks_.status(tr("Wrote %1").arg(path));
}

void ExportCommands::fieldDialog() {
    const QString path = askFile(tr("Export field snapshot"), tr("CSV files (*.csv)"), "csv");
    QString error;
    if (path.isEmpty()) return;
    if (!fieldCsv(path, &error)) return hooks_.error(tr("Cannot export"), error);
    hooks_.status(tr("Wrote %1").arg(path));
}

void ExportCommands::plotPngDialog() {
    const QString path = askFile(tr("Export plot as a picture"), tr("PNG images (*.png)"), "png");
    QString error;
    if (path.isEmpty()) return;
    if (!plot_->exportPng(-1, path, &error)) return hooks_.error(tr("Cannot export"), error);
    hooks_.status(tr("Wrote %1").arg(path));
}

void ExportCommands::plotCsvDialog() {
    const QString path = askFile(tr("Export plot as CSV"), tr("CSV files (*.csv)"), "csv");
    QString error;
    if (path.isEmpty()) return;
    if (!plot_->exportCsv(-1, path, &error)) return hooks_.error(tr("Cannot export"), error);
    hooks_.status(tr("Wrote %1").arg(path));
}

bool ExportCommands::sequence(const QString& dir, double every, QSize size, bool overwrite,
                              QString* error) {
    if (sequence_ && sequence_->running()) {
        if (error) *error = tr("an image sequence is being exported already");
        return false;
    }
    if (!doc_->isValid()) {
        if (error) *error = doc_->errorMessage();
        return false;
    }
    SequenceOptions o;
    o.dir = dir;
    o.every = every;
    o.field = view_->field();
    o.range = view_->range();
    if (o.range.automatic && hooks_.runRange)
        if (const auto r = hooks_.runRange()) o.range = *r; // the run's: no first pass
    o.size = size;
    o.overwrite = overwrite;
    o.arrows = view_->arrowsShown();
    o.cracks = view_->cracksShown();
    o.niceness = hooks_.niceness;
    o.threads = hooks_.threads;
    sequence_.reset(); // a finished one
    auto job = std::make_unique<SequenceExporter>(*doc_->scene(), o);
    if (!job->start(error)) return false;
    sequence_ = std::move(job);
    const QString text = o.range.automatic
                             ? tr("Exporting the image sequence to %1 (a first run of the scene "
                                  "finds the colour range over its frames)...")
                             : tr("Exporting the image sequence to %1...");
    auto* progress =
        new QProgressDialog(text.arg(dir), tr("Cancel"), 0, sequence_->framesTotal(), window_);
    progress->setObjectName("sequenceProgress");
    progress->setWindowTitle(tr("Export image sequence"));
    progress->setWindowModality(Qt::NonModal);
    progress->setAutoClose(false);
    progress->setAutoReset(false);
    progress->setMinimumDuration(0);
    progress->setAttribute(Qt::WA_DeleteOnClose);
    SequenceExporter* seq = sequence_.get();
    connect(progress, &QProgressDialog::canceled, seq, &SequenceExporter::cancel);
    connect(seq, &SequenceExporter::progress, progress, [progress](int written, int total) {
        progress->setMaximum(total);
        progress->setValue(written);
    });
    connect(seq, &SequenceExporter::finished, progress,
            [this, progress, dir, seq](SequenceExporter::Outcome outcome, const QString& message) {
                progress->close();
                const QString done = tr("Wrote %1 frames to %2").arg(seq->framesWritten()).arg(dir);
                switch (outcome) {
                case SequenceExporter::Outcome::Written:
                    hooks_.status(done);
                    break;
                case SequenceExporter::Outcome::Cancelled:
                    hooks_.status(tr("Image sequence cancelled: %1").arg(message));
                    break;
                case SequenceExporter::Outcome::Unstable:
                    hooks_.status(done + tr("; the run became unstable"));
                    hooks_.error(tr("The run became unstable"), message);
                    break;
                case SequenceExporter::Outcome::Failed:
                    hooks_.error(tr("Cannot export the image sequence"), message);
                    break;
                }
            });
    progress->show();
    return true;
}

void ExportCommands::sequenceDialog() {
    // A new folder can be made in the dialog (its "Create New Folder" button).
    const QString dir = askDirectory(window_, tr("Export image sequence into"));
    if (dir.isEmpty()) return;
    const double end = doc_->isValid() ? doc_->scene()->solver.endTime : 0.0;
    bool ok = false;
    const double everyUs = QInputDialog::getDouble(
        window_, tr("Image sequence"), tr("Simulated time between frames, \u00b5s:"),
        end > 0 ? end * 1e6 / 20 : 1.0, 1e-6, std::max(end * 1e6, 1e-6), 6, &ok);
    if (!ok) return;
    const auto size = askImageSize(tr("Cannot export the image sequence"));
    if (!size) return;
    bool overwrite = false;
    if (!QDir(dir).isEmpty()) {
        if (hooks_.ask(tr("Export image sequence"),
                       tr("%1 is not empty. Replace the frames in it?").arg(dir),
                       QMessageBox::Yes | QMessageBox::Cancel,
                       QMessageBox::Cancel) != QMessageBox::Yes)
            return;
        overwrite = true;
    }
    QString error;
    if (!sequence(dir, everyUs * 1e-6, *size, overwrite, &error))
        hooks_.error(tr("Cannot export the image sequence"), error);
}

} // namespace mca::ui

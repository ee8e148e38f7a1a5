// ExportCommands: the window's exports, with and without their dialogs: the picture of the view's
// snapshot, the time series and the field snapshot as CSV, the shown plot as PNG or CSV, and the
// image sequence of a new run of the scene (SequenceExporter, in the background, with a progress
// dialog that can cancel it).
//
// The image sequence keeps one camera (fitted to the first frame) and one colour range: the
// view's fixed range when it has one; else the range of the field over the run the window shows,
// when that run is of this scene; else the range over the frames, found by a first pass of the
// run (SequenceExporter).
//
// The dialogs open in the folder of the last export (at first the documents folder), add the
// extension to a name typed without one and ask before replacing a file (FileDialogs.hpp).
#pragma once

#include "AutomataLayer.hpp"

#include <QMessageBox>
#include <QObject>
#include <QSize>

#include <functional>
#include <memory>
#include <optional>

class QWidget;

namespace mca::ui {

class LivePlot;
class OffscreenRenderer;
class RunController;
class SceneDocument;
class SequenceExporter;
class ViewPanel;

class ExportCommands : public QObject {
    Q_OBJECT

public:
    using Asker = std::function<QMessageBox::StandardButton(
        const QString& title, const QString& text, QMessageBox::StandardButtons buttons,
        QMessageBox::StandardButton defaultButton)>;
    struct Hooks {
        std::function<void(const QString& title, const QString& message)> error;
        std::function<void(const QString& text)> status;
        Asker ask;
        // The colour range of the view's field over the run shown, when that run is of the
        // scene being edited (for the image sequence).
        std::function<std::optional<ColourRange>()> runRange;
        int niceness = 0, threads = 0; // of the sequence's solver thread
    };

    ExportCommands(QWidget* window, RunController* run, ViewPanel* view, SceneDocument* doc,
                   LivePlot* plot, Hooks hooks);
    ~ExportCommands() override;

    bool image(const QString& path, QSize size, QString* error = nullptr);
    bool seriesCsv(const QString& path, QString* error = nullptr);
    bool fieldCsv(const QString& path, QString* error = nullptr);
    bool sequence(const QString& dir, double every, QSize size, bool overwrite = false,
                  QString* error = nullptr);

    void imageDialog();
    void seriesDialog();
    void fieldDialog();
    void sequenceDialog();
    void plotPngDialog();
    void plotCsvDialog();

    const OffscreenRenderer* imageRenderer() const { return exporter_.get(); }
    SequenceExporter* sequenceExporter() const { return sequence_.get(); }

signals:
    // The run's time series was written to a file.
    void seriesWritten();

private:
    // Asks for WIDTHxHEIGHT (remembered); an invalid answer shows `failure` with the reason.
    std::optional<QSize> askImageSize(const QString& failure);
    QString askFile(const QString& title, const QString& filter, const QString& suffix);

    QWidget* window_;
    RunController* run_;
    ViewPanel* view_;
    SceneDocument* doc_;
    LivePlot* plot_;
    Hooks hooks_;
    std::unique_ptr<OffscreenRenderer> exporter_;
    std::unique_ptr<SequenceExporter> sequence_;
    QString exportSize_ = "1920x1080";
};

} // namespace mca::ui

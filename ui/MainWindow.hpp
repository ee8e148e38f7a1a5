// MainWindow: MCA Studio's window. It wires the scene document and its editors, the run
// controller, the live view, the live plot and the results panel, the exports (ExportCommands)
// and the Help menu (HelpMenu), and owns the file commands.
//
// Layout: the live view in the centre; the scene panel and the material editor in a dock on the
// left; the live plot and the results panel in docks at the bottom; the run controls and progress
// in a tool bar.
// Layout, geometry, the colouring field and the recent files persist in QSettings.
//
// Before a run (and after Reset) the view previews the scene with its drag handles; a finished
// drag is one undoable edit of the document, as a typed value is.
//
// Data flow: edits go into the SceneDocument (undoable); Run hands its validated SceneDesc to the
// RunController, whose 30 Hz tick brings the newest snapshot; each new snapshot is shown once
// (view, progress, plot). Nothing here waits for the solver.
//
// Questions that guard the user's work: before discarding unsaved scene edits (new, open, close)
// and before discarding the results of a run whose time series has not been exported (run again,
// reset, close; a new or opened scene leaves the run alone). They go through an Asker, which tests
// replace; the dialog-driven commands use file dialogs that ask before replacing a file. Closing
// during a run stops the solver thread and joins it before the window goes.
#pragma once

#include "mca/Snapshot.hpp"

#include <QMainWindow>
#include <QMessageBox>
#include <QSize>
#include <QTimer>

#include <functional>
#include <memory>

class QMenu;

namespace mca::ui {

class SceneDocument;
class ScenePanel;
class MaterialEditor;
class RunController;
class RunPanel;
class ViewPanel;
class LivePlot;
class ResultsPanel;
class MeasurePanel;
class OffscreenRenderer;
class SequenceExporter;
class ExportCommands;

class MainWindow : public QMainWindow {
    Q_OBJECT

public:
    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    // Files. openScene asks before discarding unsaved edits; returns whether it opened.
    bool openScene(const QString& path);
    bool saveScene(const QString& path);

    // Starts a run of the current scene (after asking about unsaved results); false when the
    // scene is invalid or the user declined.
    bool startRun();
    // Stops and forgets the run (after asking about unsaved results).
    bool resetRun();

    // Exports without dialogs (the menu commands ask for the file and size, then call these).
    bool exportImage(const QString& path, QSize size, QString* error = nullptr);
    bool exportSeriesCsv(const QString& path, QString* error = nullptr);
    bool exportFieldCsv(const QString& path, QString* error = nullptr);
    // Starts writing DIR/frame-0000.png, ... of a new run of the current scene at t = 0, every,
    // 2 every, ... (SequenceExporter, in the background: its own solver thread; the frames are
    // rendered between events), coloured and overlaid as the view is, with a progress dialog that
    // can cancel it. False with the reason when it cannot start (invalid scene, a non-empty
    // folder without `overwrite`, one already running).
    bool exportSequence(const QString& dir, double every, QSize size, bool overwrite = false,
                        QString* error = nullptr);
    // The sequence export in progress or last finished (null before the first).
    SequenceExporter* sequenceExporter() const;

    bool hasUnsavedResults() const;
    // The scene has been edited since the run shown started (the view says so).
    bool resultsOutOfDate() const;

    // Scene-setup mode (no run): the view previews the scene's lattice, built on the GUI thread
    // shortly after each edit (scenes estimated above kMaxPreviewAutomata show only the outlines),
    // with the drag handles over it. The preview snapshot, or null; its caption's text.
    static constexpr double kMaxPreviewAutomata = 300000;
    const Snapshot* preview() const { return previewShown_ ? preview_.get() : nullptr; }
    QString previewText() const { return previewText_; }
    // Builds the preview now (the window otherwise does it on a short timer after an edit).
    void updatePreview();

    // The solver thread's nice value for the runs this window starts (SolverRunner's
    // RunnerOptions::niceness): by default it yields the CPU to the GUI on few cores. Measured on
    // 2 busy cores (docs/studio.md, "The live view's cost"): at nice 0 the solver loses less to the
    // view when a core is free (median 7 % against 34 %), but under a load of 5 or more the event
    // loop starves (timers 150 ms late on average against 23 ms at nice 5).
    static constexpr int kSolverNiceness = 5;
    // The longest interval between the solver's snapshots while the view is slow to draw, s.
    static constexpr double kMaxPublishInterval = 0.25;
    void setSolverNiceness(int nice) { solverNiceness_ = nice; }
    // The solver's OpenMP threads for the runs this window starts: every core but one, which the
    // GUI thread and the renderer keep (at least 1).
    static int solverThreads();

    SceneDocument* document() const { return doc_; }
    RunController* runController() const { return run_; }
    ViewPanel* viewPanel() const { return view_; }
    ScenePanel* scenePanel() const { return scenePanel_; }
    MaterialEditor* materialEditor() const { return materialEditor_; }
    RunPanel* runPanel() const { return runPanel_; }
    LivePlot* livePlot() const { return plot_; }
    ResultsPanel* resultsPanel() const { return results_; }
    MeasurePanel* measurePanel() const { return measure_; }
    // The renderer of the last image export (null before the first), to locate what it drew.
    const OffscreenRenderer* imageExporter() const;
    // The window's actions by object name: "run", "pause", "resume", "step", "stop", "reset",
    // "fit", "new", "open", "save", "saveAs", "exportImage", "exportSequence", "exportSeries",
    // "exportField", "exportPlotPng", "exportPlotCsv", "undo", "redo", "userGuide", "shortcuts",
    // "about".
    QAction* action(const QString& name) const;

    using Asker = std::function<QMessageBox::StandardButton(
        const QString& title, const QString& text, QMessageBox::StandardButtons buttons,
        QMessageBox::StandardButton defaultButton)>;
    void setAsker(Asker asker) { asker_ = std::move(asker); }

protected:
    void closeEvent(QCloseEvent* e) override;

private:
    void buildActions();
    void buildMenus();
    void buildDocks();
    void schedulePreview();
    void onSnapshot();
    void onRunEnded(RunState state, const QString& message);
    void onDocumentReplaced();
    void discardRun();
    void updateOutOfDate();
    void updateActions();
    void updateTitle();
    void newScene(int typeIndex);
    void openDialog();
    bool save();
    bool saveAsDialog();
    // True when it is fine to throw away the scene edits / the run's results.
    bool okToDiscardEdits();
    bool okToDiscardResults(const QString& what);
    void addRecentFile(const QString& path);
    void updateRecentMenu();
    void readSettings();
    void writeSettings();
    void showError(const QString& title, const QString& message);

    SceneDocument* doc_ = nullptr;
    RunController* run_ = nullptr;
    ScenePanel* scenePanel_ = nullptr;
    MaterialEditor* materialEditor_ = nullptr;
    RunPanel* runPanel_ = nullptr;
    ViewPanel* view_ = nullptr;
    LivePlot* plot_ = nullptr;
    ResultsPanel* results_ = nullptr;
    MeasurePanel* measure_ = nullptr;
    QMenu* recentMenu_ = nullptr;
    ExportCommands* exports_ = nullptr;
    Asker asker_;
    int solverNiceness_ = kSolverNiceness;
    bool resultsSaved_ = true; // the current run's series has been exported after it ended
    std::string runSceneText_; // the resolved scene of the run shown (sceneToJson)
    std::unique_ptr<Snapshot> preview_;
    bool previewShown_ = false;
    QString previewText_;
    QTimer previewTimer_;
};

} // namespace mca::ui

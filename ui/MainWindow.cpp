// MainWindow: actions, menus, docks, the snapshot hand-off, files, exports, settings and the
// questions that protect the user's work.
#include "MainWindow.hpp"

#include "ExportCommands.hpp"
#include "FileDialogs.hpp"
#include "HelpMenu.hpp"
#include "LivePlot.hpp"
#include "MaterialEditor.hpp"
#include "MeasurePanel.hpp"
#include "ReplayWindow.hpp"
#include "StudyPanel.hpp"
#include "ResultsPanel.hpp"
#include "RunController.hpp"
#include "RunPanel.hpp"
#include "SceneDocument.hpp"
#include "SceneHandles.hpp"
#include "ScenePanel.hpp"
#include "ScenePreview.hpp"
#include "SequenceExport.hpp"
#include "ViewPanel.hpp"
#include "VtkView.hpp"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDir>
#include <QDockWidget>
#include <QFileInfo>
#include <QMenuBar>
#include <QScrollArea>
#include <QSettings>
#include <QStatusBar>
#include <QTabWidget>
#include <QThread>
#include <QToolBar>
#include <QUndoStack>

#include "mca/SceneIO.hpp"

#include <algorithm>
#include <cmath>

namespace mca::ui {

namespace {
const char* const kSceneFilter = "Scene files (*.json);;All files (*)";
} // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
    setObjectName("mainWindow");
    doc_ = new SceneDocument(this);
    run_ = new RunController(this);
    asker_ = [this](const QString& title, const QString& text, QMessageBox::StandardButtons buttons,
                    QMessageBox::StandardButton def) {
        return QMessageBox::question(this, title, text, buttons, def);
    };

    view_ = new ViewPanel(this);
    setCentralWidget(view_);
    buildActions();
    buildDocks();
    buildMenus();
    ExportCommands::Hooks hooks;
    hooks.error = [this](const QString& title, const QString& m) { showError(title, m); };
    hooks.status = [this](const QString& text) { statusBar()->showMessage(text); };
    hooks.ask = [this](const QString& title, const QString& text, QMessageBox::StandardButtons b,
                       QMessageBox::StandardButton d) { return asker_(title, text, b, d); };
    hooks.runRange = [this]() -> std::optional<ColourRange> {
        if (!run_->hasRun() || resultsOutOfDate()) return std::nullopt;
        return view_->runRange(true);
    };
    hooks.niceness = solverNiceness_;
    hooks.threads = solverThreads();
    exports_ = new ExportCommands(this, run_, view_, doc_, plot_, hooks);
    connect(exports_, &ExportCommands::seriesWritten, this, [this] {
        if (isFinal(run_->state())) resultsSaved_ = true; // the whole run is in the file
    });

    connect(doc_, &SceneDocument::replaced, this, &MainWindow::onDocumentReplaced);
    connect(doc_, &SceneDocument::changed, this, [this] {
        updateActions();
        updateTitle();
        updateOutOfDate();
    });
    connect(doc_->undoStack(), &QUndoStack::cleanChanged, this, &MainWindow::updateTitle);
    connect(doc_, &SceneDocument::filePathChanged, this, &MainWindow::updateTitle);
    connect(run_, &RunController::snapshotTaken, this, &MainWindow::onSnapshot);
    // The solver publishes about as often as the view draws: the view paces itself to a frame
    // every 2 T or more after a frame of T (ViewPanel), so on software OpenGL with a large scene
    // it shows a few frames a second, and a 30 Hz cadence would have the solver thread fill
    // snapshots that no frame shows (about 2 % of its time for 50000 automata).
    connect(view_->view(), &VtkView::framePainted, this, [this](double seconds) {
        if (!run_->isActive()) return;
        const double want = std::clamp(2.0 * seconds, 1.0 / 30.0, kMaxPublishInterval);
        const double now = run_->publishInterval();
        if (want > 1.25 * now || want < 0.8 * now) run_->setPublishInterval(want);
    });
    connect(run_, &RunController::stateChanged, this, [this](RunState st) {
        updateActions();
        if (st == RunState::Running)
            statusBar()->showMessage(tr("Running %1").arg(doc_->displayName()));
        if (st == RunState::Paused) statusBar()->showMessage(tr("Paused"));
    });
    connect(run_, &RunController::runEnded, this, &MainWindow::onRunEnded);
    connect(view_, &ViewPanel::fieldChanged, this,
            [this] { run_->setFieldMask(view_->fieldMask()); });
    connect(view_, &ViewPanel::fieldMaskChanged, this,
            [this] { run_->setFieldMask(view_->fieldMask()); });

    preview_ = std::make_unique<Snapshot>();
    previewTimer_.setSingleShot(true);
    previewTimer_.setInterval(60); // a burst of edits (typing, undo) builds once
    connect(&previewTimer_, &QTimer::timeout, this, &MainWindow::updatePreview);
    connect(doc_, &SceneDocument::changed, this, &MainWindow::schedulePreview);
    connect(view_->handles(), &SceneHandles::editRequested, this,
            [this](const QString& path, double value, const QString& what) {
                doc_->setValue(path, Json(value), what);
            });
    schedulePreview();

    plot_->setPlots(doc_->typeUi().plots);
    readSettings();
    updateActions();
    updateTitle();
    statusBar()->showMessage(tr("Edit the scene, then Run"));
}

MainWindow::~MainWindow() {
    previewTimer_.stop();
    view_->clear();  // the view must not keep the run's snapshot...
    run_->discard(); // ...when the solver thread is stopped and joined here
}

QAction* MainWindow::action(const QString& name) const {
    return findChild<QAction*>(name, Qt::FindDirectChildrenOnly);
}

void MainWindow::buildActions() {
    auto make = [this](const QString& name, const QString& text, const QKeySequence& key,
                       auto&& slot) {
        auto* a = new QAction(text, this);
        a->setObjectName(name);
        if (!key.isEmpty()) a->setShortcut(key);
        connect(a, &QAction::triggered, this, slot);
        return a;
    };
    make("new", tr("&New scene"), QKeySequence::New, [this] { newScene(0); });
    make("open", tr("&Open scene..."), QKeySequence::Open, &MainWindow::openDialog);
    make("save", tr("&Save scene"), QKeySequence::Save, &MainWindow::save);
    make("saveAs", tr("Save scene &as..."), QKeySequence::SaveAs, &MainWindow::saveAsDialog);
    make("exportImage", tr("Export &image..."), QKeySequence(),
         [this] { exports_->imageDialog(); });
    make("exportSequence", tr("Export image se&quence..."), QKeySequence(),
         [this] { exports_->sequenceDialog(); });
    make("exportSeries", tr("Export time &series (CSV)..."), QKeySequence(),
         [this] { exports_->seriesDialog(); });
    make("exportField", tr("Export &field snapshot (CSV)..."), QKeySequence(),
         [this] { exports_->fieldDialog(); });
    make("exportPlotPng", tr("Export the &plot shown (PNG)..."), QKeySequence(),
         [this] { exports_->plotPngDialog(); });
    make("exportPlotCsv", tr("Export the plot shown (&CSV)..."), QKeySequence(),
         [this] { exports_->plotCsvDialog(); });
    make("quit", tr("&Quit"), QKeySequence::Quit, &MainWindow::close);
    make("run", tr("Run"), QKeySequence(Qt::CTRL | Qt::Key_R), &MainWindow::startRun);
    make("pause", tr("Pause"), QKeySequence(Qt::Key_F6), [this] { run_->pause(); });
    make("resume", tr("Resume"), QKeySequence(Qt::Key_F5), [this] { run_->resume(); });
    make("step", tr("Step"), QKeySequence(Qt::Key_F10), [this] { run_->step(); });
    make("stop", tr("Stop"), QKeySequence(Qt::SHIFT | Qt::Key_F5), [this] { run_->stop(); });
    make("reset", tr("Reset"), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_R),
         &MainWindow::resetRun);
    make("fit", tr("&Fit the view"), QKeySequence(Qt::CTRL | Qt::Key_0),
         [this] { view_->fitToAutomata(); });
    QAction* undo = doc_->undoStack()->createUndoAction(this, tr("&Undo"));
    undo->setObjectName("undo");
    undo->setShortcut(QKeySequence::Undo);
    QAction* redo = doc_->undoStack()->createRedoAction(this, tr("&Redo"));
    redo->setObjectName("redo");
    redo->setShortcut(QKeySequence::Redo);
}

void MainWindow::buildMenus() {
    QMenu* file = menuBar()->addMenu(tr("&File"));
    file->addAction(action("new"));
    for (int k = 1; k < sceneTypes().size(); ++k)
        file->addAction(tr("New %1").arg(sceneTypes()[k].title), this, [this, k] { newScene(k); });
    file->addAction(action("open"));
    file->addAction(tr("Open res&ults..."), this, [this] { openReplay(this); })
        ->setObjectName("openResults"); // ReplayWindow.hpp
    recentMenu_ = file->addMenu(tr("Open &recent"));
    file->addAction(action("save"));
    file->addAction(action("saveAs"));
    file->addSeparator();
    file->addAction(action("exportImage"));
    file->addAction(action("exportSequence"));
    file->addAction(action("exportSeries"));
    file->addAction(action("exportField"));
    file->addAction(action("exportPlotPng"));
    file->addAction(action("exportPlotCsv"));
    file->addSeparator();
    file->addAction(action("quit"));
    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    edit->addAction(action("undo"));
    edit->addAction(action("redo"));
    QMenu* runMenu = menuBar()->addMenu(tr("&Run"));
    for (const char* n : {"run", "pause", "resume", "step", "stop", "reset"})
        runMenu->addAction(action(n));
    QMenu* viewMenu = menuBar()->addMenu(tr("&View"));
    viewMenu->addAction(action("fit"));
    viewMenu->addSeparator();
    for (QDockWidget* d : findChildren<QDockWidget*>()) viewMenu->addAction(d->toggleViewAction());
    for (QToolBar* t : findChildren<QToolBar*>()) viewMenu->addAction(t->toggleViewAction());
    addHelpMenu(this);
    updateRecentMenu();
}

void MainWindow::buildDocks() {
    QList<QAction*> runActions;
    for (const char* n : {"run", "pause", "resume", "step", "stop", "reset"})
        runActions << action(n);
    runPanel_ = new RunPanel(runActions, this);
    auto* bar = addToolBar(tr("Run"));
    bar->setObjectName("runToolBar");
    bar->addWidget(runPanel_);

    scenePanel_ = new ScenePanel(doc_, this);
    materialEditor_ = new MaterialEditor(doc_, this);
    auto* tabs = new QTabWidget(this);
    tabs->setObjectName("editorTabs");
    for (auto [w, title] : {std::pair<QWidget*, QString>{scenePanel_, tr("Scene")},
                            std::pair<QWidget*, QString>{materialEditor_, tr("Material")}}) {
        auto* scroll = new QScrollArea(this);
        scroll->setWidget(w);
        scroll->setWidgetResizable(true);
        tabs->addTab(scroll, title);
    }
    auto* left = new QDockWidget(tr("Scene"), this);
    left->setObjectName("sceneDock");
    left->setWidget(tabs);
    addDockWidget(Qt::LeftDockWidgetArea, left);

    plot_ = new LivePlot(this);
    auto* bottom = new QDockWidget(tr("Plots"), this);
    bottom->setObjectName("plotDock");
    bottom->setWidget(plot_);
    addDockWidget(Qt::BottomDockWidgetArea, bottom);

    results_ = new ResultsPanel(this);
    auto* resultsDock = new QDockWidget(tr("Results"), this);
    resultsDock->setObjectName("resultsDock");
    resultsDock->setWidget(results_);
    splitDockWidget(bottom, resultsDock, Qt::Horizontal);
    measure_ = new MeasurePanel(view_, this);
    auto* measureDock = new QDockWidget(tr("Measure"), this);
    measureDock->setObjectName("measureDock");
    measureDock->setWidget(measure_);
    tabifyDockWidget(resultsDock, measureDock);
    auto* studyDock = new QDockWidget(tr("Study"), this);
    studyDock->setObjectName("studyDock");
    auto* study = new StudyPanel(doc_, this);
    auto* studyScroll = new QScrollArea(this); // its form never makes the bottom docks taller
    studyScroll->setWidget(study);
    studyScroll->setWidgetResizable(true);
    studyDock->setWidget(studyScroll);
    tabifyDockWidget(resultsDock, studyDock);
    connect(study, &StudyPanel::openRunRequested, this, [this](const QString& dir) {
        auto* w = new ReplayWindow(this); // ReplayWindow.hpp, as File > Open results... does
        w->setAttribute(Qt::WA_DeleteOnClose, true);
        if (w->open(dir)) w->show();
        else delete w;
    });
    resultsDock->raise();
}

// ---------------------------------------------------------------------------------------------
// The run.

bool MainWindow::startRun() {
    if (!doc_->isValid()) {
        showError(tr("The scene cannot run"), doc_->errorMessage());
        return false;
    }
    if (run_->isActive() || !okToDiscardResults(tr("Start a new run"))) return false;
    previewTimer_.stop();
    previewShown_ = false;
    view_->handles()->setScene(nullptr);
    view_->setCaption(QString());
    view_->clear();
    plot_->setPlots(doc_->typeUi().plots);
    runPanel_->clearProgress();
    RunnerOptions options;
    options.fields = view_->fieldMask();
    options.niceness = solverNiceness_;
    options.threads = solverThreads();
    run_->start(*doc_->scene(), options);
    runSceneText_ = sceneToJson(*doc_->scene());
    view_->resetRunRange();
    resultsSaved_ = false;
    updateOutOfDate();
    view_->fitToAutomata();
    statusBar()->showMessage(tr("Running %1").arg(doc_->displayName()));
    updateActions();
    return true;
}

int MainWindow::solverThreads() {
    return std::max(1, QThread::idealThreadCount() - 1);
}

bool MainWindow::resetRun() {
    if (!run_->hasRun()) return true;
    if (!okToDiscardResults(tr("Reset"))) return false;
    discardRun();
    statusBar()->showMessage(tr("Run discarded"));
    updatePreview(); // back to setting up the scene
    return true;
}

void MainWindow::discardRun() {
    view_->clear();
    run_->discard();
    resultsSaved_ = true;
    runSceneText_.clear();
    runPanel_->clearProgress();
    plot_->setPlots(doc_->typeUi().plots); // the current scene's plots, empty
    results_->clear();
    updateOutOfDate();
    updateActions();
}

// Another scene (new or opened; its results were asked about before): the previous run goes,
// with its progress and plots, and the view previews the new scene in a field it has.
void MainWindow::onDocumentReplaced() {
    if (run_->hasRun())
        discardRun();
    else
        plot_->setPlots(doc_->typeUi().plots);
    updatePreview();
    view_->chooseAvailableField();
}

bool MainWindow::resultsOutOfDate() const {
    if (!run_->hasRun()) return false;
    return !doc_->isValid() || sceneToJson(*doc_->scene()) != runSceneText_;
}

// An edit after (or during) a run: the results shown are not the scene's any more. Undoing the
// edits back to the scene that ran makes them current again.
void MainWindow::updateOutOfDate() {
    QString text;
    if (resultsOutOfDate())
        text = run_->isActive()
                   ? tr("The scene has been edited during this run: the run goes on with the scene "
                        "as it was when it started; the edits apply to the next run.")
                   : tr("The scene has been edited since this run: the results shown are out of "
                        "date. Run again, or Reset to see the edited scene.");
    view_->setNotice(text);
    if (auto* dock = findChild<QDockWidget*>("plotDock"))
        dock->setWindowTitle(text.isEmpty() ? tr("Plots") : tr("Plots (out of date)"));
}

void MainWindow::schedulePreview() {
    if (!run_->hasRun()) previewTimer_.start();
}

void MainWindow::updatePreview() {
    previewTimer_.stop();
    if (run_->hasRun()) return; // the view shows the run
    const SceneDesc* scene = doc_->scene();
    previewText_ = buildScenePreview(scene, kMaxPreviewAutomata, *preview_, &previewShown_);
    view_->setCaption(previewText_);
    if (previewShown_)
        view_->showSnapshot(preview_.get());
    else
        view_->clear();
    measure_->refresh();
    view_->handles()->setScene(scene);
    view_->view()->update();
}

void MainWindow::onSnapshot() {
    const Snapshot* s = run_->snapshot();
    if (!s) return;
    view_->noteRunSnapshot(*s);
    view_->showSnapshot(s, isFinal(s->state));
    runPanel_->showProgress(*s);
    plot_->update(run_->history());
    results_->showRun(run_->scene(), run_->history(), s);
    measure_->refresh(true);
}

void MainWindow::onRunEnded(RunState state, const QString& message) {
    updateOutOfDate(); // "apply to the next run" becomes "out of date"
    QString text;
    switch (state) {
    case RunState::Finished:
        text = tr("Finished");
        break;
    case RunState::Stopped:
        text = tr("Stopped");
        break;
    case RunState::Unstable:
        text = tr("The run became unstable");
        break;
    case RunState::Failed:
        text = tr("The run failed");
        break;
    default:
        break;
    }
    const Snapshot* last = run_->snapshot();
    if (state == RunState::Stopped && last) // in the window's units, not the runner's seconds
        text = tr("Stopped at t = %1 (step %2)").arg(formatTime(last->time)).arg(last->step);
    else if (!message.isEmpty())
        text += ": " + message;
    if (const Snapshot* s = run_->snapshot(); s && s->automatonStepsPerSecond > 0)
        QSettings().setValue("run/automatonStepsPerSecond", s->automatonStepsPerSecond);
    statusBar()->showMessage(text);
    runPanel_->setToolTip(text);
    // An instability or a failure stays in view (the status bar's message is soon replaced); the
    // results so far stay too: the last snapshot, the plots and the series, to inspect and export.
    if (state == RunState::Unstable || state == RunState::Failed)
        runPanel_->setMessage(text, true);
    else if (const QString warning = runEndWarning(message, run_->history()); !warning.isEmpty())
        runPanel_->setMessage(warning, false);
    updateActions();
}

void MainWindow::updateActions() {
    const RunState st = run_->state();
    const bool active = run_->isActive();
    QAction* runAction = action("run");
    runAction->setEnabled(doc_->isValid() && !active);
    runAction->setToolTip(doc_->isValid()
                              ? tr("Run the scene")
                              : tr("Fix the scene first: %1").arg(doc_->errorMessage()));
    action("pause")->setEnabled(active && st == RunState::Running);
    action("resume")->setEnabled(active && st == RunState::Paused);
    action("step")->setEnabled(active);
    action("stop")->setEnabled(active);
    action("reset")->setEnabled(run_->hasRun());
    const bool haveSnapshot = run_->snapshot() != nullptr;
    action("exportImage")->setEnabled(haveSnapshot);
    action("exportField")->setEnabled(haveSnapshot);
    action("exportSeries")->setEnabled(run_->history().rowCount() > 0);
}

// ---------------------------------------------------------------------------------------------
// Questions.

bool MainWindow::hasUnsavedResults() const {
    return run_->hasRun() && !resultsSaved_;
}

bool MainWindow::okToDiscardResults(const QString& what) {
    if (!hasUnsavedResults()) return true;
    const auto answer =
        asker_(what, tr("The results of the current run have not been exported. Discard them?"),
               QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Cancel);
    return answer == QMessageBox::Discard;
}

bool MainWindow::okToDiscardEdits() {
    if (!doc_->isModified()) return true;
    const auto answer =
        asker_(tr("Unsaved scene"),
               tr("The scene %1 has unsaved changes. Save them?").arg(doc_->displayName()),
               QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
    if (answer == QMessageBox::Save) return save();
    return answer == QMessageBox::Discard;
}

void MainWindow::closeEvent(QCloseEvent* e) {
    if (!okToDiscardEdits() || !okToDiscardResults(tr("Quit"))) {
        e->ignore();
        return;
    }
    writeSettings();
    if (SequenceExporter* seq = exports_->sequenceExporter())
        seq->cancel(); // stops its solver thread
    view_->clear();
    run_->discard(); // stops the solver and joins its thread before the window goes
    e->accept();
}

void MainWindow::showError(const QString& title, const QString& message) {
    statusBar()->showMessage(title + ": " + message);
    asker_(title, message, QMessageBox::Ok, QMessageBox::Ok);
}

// ---------------------------------------------------------------------------------------------
// Files.

// A new or opened scene replaces the document and ends the run shown (onDocumentReplaced), after
// asking about unsaved edits and unexported results.
void MainWindow::newScene(int typeIndex) {
    if (!okToDiscardEdits() || !okToDiscardResults(tr("New scene"))) return;
    doc_->reset(sceneTypes()[typeIndex].defaultDocument());
}

bool MainWindow::openScene(const QString& path) {
    if (!okToDiscardEdits() || !okToDiscardResults(tr("Open a scene"))) return false;
    QString error;
    if (!doc_->load(path, &error)) {
        showError(tr("Cannot open the scene"), error);
        return false;
    }
    addRecentFile(path);
    statusBar()->showMessage(
        doc_->isValid() ? tr("Opened %1").arg(path)
                        : tr("Opened %1; it has problems: %2").arg(path, doc_->errorMessage()));
    return true;
}

void MainWindow::openDialog() {
    const QString path = askOpenFile(this, tr("Open scene"), tr(kSceneFilter));
    if (!path.isEmpty()) openScene(path);
}

bool MainWindow::saveScene(const QString& path) {
    QString error;
    if (!doc_->save(path, &error)) {
        showError(tr("Cannot save the scene"), error);
        return false;
    }
    addRecentFile(path);
    statusBar()->showMessage(tr("Saved %1").arg(path));
    return true;
}

bool MainWindow::save() {
    if (doc_->filePath().isEmpty()) return saveAsDialog();
    return saveScene(doc_->filePath());
}

bool MainWindow::saveAsDialog() {
    // The dialog adds .json and asks before replacing an existing file.
    const QString path =
        askSaveFile(this, FileKind::Scene, tr("Save scene"), tr(kSceneFilter), "json");
    return !path.isEmpty() && saveScene(path);
}

void MainWindow::addRecentFile(const QString& path) {
    rememberRecentFile(path);
    updateRecentMenu();
}

void MainWindow::updateRecentMenu() {
    if (!recentMenu_) return;
    recentMenu_->clear();
    const QStringList files = recentFiles();
    for (const QString& f : files)
        recentMenu_->addAction(QFileInfo(f).fileName(), this, [this, f] { openScene(f); })
            ->setToolTip(f);
    recentMenu_->setEnabled(!files.isEmpty());
}

void MainWindow::updateTitle() {
    setWindowTitle(QString("%1[*] - MCA Studio").arg(doc_->displayName()));
    setWindowModified(doc_->isModified());
}

void MainWindow::readSettings() {
    QSettings s;
    if (!restoreGeometry(s.value("window/geometry").toByteArray())) resize(1280, 820);
    restoreState(s.value("window/state").toByteArray());
    const auto field = fieldFromName(s.value("view/field", "pressure").toString().toStdString());
    if (field) view_->setField(*field);
}

void MainWindow::writeSettings() {
    QSettings s;
    s.setValue("window/geometry", saveGeometry());
    s.setValue("window/state", saveState());
    s.setValue("view/field", QString(fieldInfo(view_->field()).name));
}

// ---------------------------------------------------------------------------------------------
// Exports (ExportCommands).

bool MainWindow::exportImage(const QString& path, QSize size, QString* error) {
    return exports_->image(path, size, error);
}
bool MainWindow::exportSeriesCsv(const QString& path, QString* error) {
    return exports_->seriesCsv(path, error);
}
bool MainWindow::exportFieldCsv(const QString& path, QString* error) {
    return exports_->fieldCsv(path, error);
}
bool MainWindow::exportSequence(const QString& dir, double every, QSize size, bool overwrite,
                                QString* error) {
    return exports_->sequence(dir, every, size, overwrite, error);
}
SequenceExporter* MainWindow::sequenceExporter() const {
    return exports_->sequenceExporter();
}
const OffscreenRenderer* MainWindow::imageExporter() const {
    return exports_->imageRenderer();
}

} // namespace mca::ui

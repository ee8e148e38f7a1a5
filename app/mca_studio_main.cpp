// mca-studio: the desktop application, and its batch picture mode.
//
//   mca-studio [SCENE.json]                      the main window, opening SCENE.json if given
//   mca-studio --offscreen SCENE.json --export-image OUT.png [--at-time T] [--field NAME]
//              [--size WxH] [--set KEY=VALUE ...] [--overwrite]
//                                                runs SCENE to T and writes the picture; no window
//   mca-studio --offscreen SCENE.json --export-sequence DIR --every T [--field NAME] [--size WxH]
//                                                DIR/frame-0000.png, ... at t = 0, T, 2T, ...
//   (either: [--arrows] velocity arrows, [--cracks] the broken pairs)
//   mca-studio --bench-live [SCENE.json] [--seconds S]
//                                                measures the live view (frame time, event-loop
//                                                latency, solver throughput with and without it)
//
// Exit codes of --offscreen: 0 written, 2 invalid input, 3 unstable run, 1 no X display.
// Thin by design: parse the arguments, wire the pieces of mca_ui, run.
#include "GraphicsSetup.hpp"
#include "LiveBench.hpp"
#include "MainWindow.hpp"
#include "OffscreenExport.hpp"
#include "RunController.hpp"
#include "ViewPanel.hpp"

#include "mca/ThreadWait.hpp"

#include <QApplication>
#include <QCommandLineParser>
#include <QCoreApplication>
#include <QTextStream>
#include <QTimer>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

namespace {

bool hasFlag(int argc, char** argv, const char* flag) {
    for (int k = 1; k < argc; ++k)
        if (std::strcmp(argv[k], flag) == 0) return true;
    return false;
}

} // namespace

int main(int argc, char** argv) {
    mca::boundThreadSpinning(argv); // before anything else: it may execute the program again
    mca::ui::prepareGraphics(); // before any Q*Application
    const bool offscreen = hasFlag(argc, argv, "--offscreen");
    // The batch mode needs no window system connection of Qt's (VTK opens its own X display), nor
    // do --version and --help (which answer without a display, e.g. on a server or in a package
    // check, where QApplication would abort in Qt's platform plugin).
    const bool noWindow = offscreen || hasFlag(argc, argv, "--version") ||
                          hasFlag(argc, argv, "-v") || hasFlag(argc, argv, "--help") ||
                          hasFlag(argc, argv, "-h") || hasFlag(argc, argv, "--help-all") ||
                          hasFlag(argc, argv, "-?");
    if (!noWindow && !std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY") &&
        !std::getenv("QT_QPA_PLATFORM")) {
        std::fprintf(stderr, "mca-studio: no display to open the window on (DISPLAY is not set); "
                             "--offscreen SCENE --export-image FILE runs without one, and "
                             "xvfb-run mca-studio gives it a virtual one\n");
        return 1;
    }
    std::unique_ptr<QCoreApplication> app = noWindow
                                                ? std::make_unique<QCoreApplication>(argc, argv)
                                                : std::make_unique<QApplication>(argc, argv);
    QCoreApplication::setOrganizationName("MCA Studio");
    QCoreApplication::setApplicationName("mca-studio");
    QCoreApplication::setApplicationVersion(MCA_VERSION);

    QCommandLineParser p;
    p.setApplicationDescription("Movable Cellular Automaton studio");
    p.addHelpOption();
    p.addVersionOption();
    const QCommandLineOption offscreenOpt("offscreen", "Run SCENE without a window and export a picture.", "SCENE");
    const QCommandLineOption imageOpt("export-image", "PNG file to write (with --offscreen).", "FILE");
    const QCommandLineOption atOpt("at-time", "Simulated time of the picture, s (default: the scene's end time).", "T");
    const QCommandLineOption fieldOpt("field", "Field to colour by (default: pressure).", "NAME", "pressure");
    const QCommandLineOption sizeOpt("size", "Picture size in pixels (default: 1280x720).", "WxH", "1280x720");
    const QCommandLineOption setOpt("set", "Override a scene field, as mca run --set.", "KEY=VALUE");
    const QCommandLineOption overwriteOpt("overwrite", "Replace an existing picture (or the frames in a non-empty --export-sequence folder).");
    const QCommandLineOption sequenceOpt("export-sequence", "Folder to write frame-0000.png, ... into (with --offscreen and --every).", "DIR");
    const QCommandLineOption everyOpt("every", "Simulated time between the frames of --export-sequence, s.", "T");
    const QCommandLineOption arrowsOpt("arrows", "Draw velocity arrows (with --offscreen).");
    const QCommandLineOption cracksOpt("cracks", "Draw the broken lattice pairs (with --offscreen).");
    const QCommandLineOption benchOpt("bench-live", "Measure the live view and print a table.");
    const QCommandLineOption secondsOpt("seconds", "Seconds per bench-live measurement (default 4).", "S", "4");
    const QCommandLineOption screenshotOpt(
        "screenshot", "Open the window on SCENE, run it to --at-time, colour by --field, save a "
                      "picture of the whole window to FILE and quit.", "FILE");
    p.addOptions({offscreenOpt, imageOpt, atOpt, fieldOpt, sizeOpt, setOpt, overwriteOpt, benchOpt,
                  secondsOpt, screenshotOpt, sequenceOpt, everyOpt, arrowsOpt, cracksOpt});
    p.addPositionalArgument("scene", "Scene file to open.", "[SCENE.json]");
    p.process(*app);

    QTextStream err(stderr);
    if (p.isSet(offscreenOpt)) {
        mca::ui::OffscreenExportOptions o;
        o.scenePath = p.value(offscreenOpt);
        o.imagePath = p.value(imageOpt);
        o.field = p.value(fieldOpt);
        o.overwrite = p.isSet(overwriteOpt);
        o.overrides = p.values(setOpt);
        o.arrows = p.isSet(arrowsOpt);
        o.cracks = p.isSet(cracksOpt);
        o.sequenceDir = p.value(sequenceOpt);
        if (p.isSet(everyOpt)) {
            bool ok = false;
            const double t = p.value(everyOpt).toDouble(&ok);
            if (!ok) {
                err << "--every " << p.value(everyOpt) << ": not a number; expected seconds, e.g. 1e-6\n";
                return 2;
            }
            o.every = t;
        }
        QString error;
        const auto size = mca::ui::parseImageSize(p.value(sizeOpt), &error);
        if (!size) {
            err << error << "\n";
            return 2;
        }
        o.size = *size;
        if (p.isSet(atOpt)) {
            bool ok = false;
            const double t = p.value(atOpt).toDouble(&ok);
            if (!ok) {
                err << "--at-time " << p.value(atOpt) << ": not a number; expected seconds, e.g. 2e-5\n";
                return 2;
            }
            o.atTime = t;
        }
        return mca::ui::runOffscreenExport(o, err);
    }

    if (p.isSet(benchOpt)) {
        bool ok = false;
        const double seconds = p.value(secondsOpt).toDouble(&ok);
        const QStringList args = p.positionalArguments();
        return mca::ui::runLiveBench(args.isEmpty() ? QString() : args.front(),
                                     ok && seconds > 0 ? seconds : 4.0, err);
    }

    mca::ui::MainWindow window;
    const QStringList args = p.positionalArguments();
    if (!args.isEmpty()) window.openScene(args.front());
    window.show();
    if (p.isSet(screenshotOpt)) {
        // A picture of the main window during a run (the README's screenshots): run to --at-time,
        // pause, colour by --field, let the view render, grab the window.
        const QString file = p.value(screenshotOpt);
        const auto field = mca::fieldFromName(p.value(fieldOpt).toStdString());
        if (!field) {
            err << "--field " << p.value(fieldOpt) << ": unknown field\n";
            return 2;
        }
        bool ok = true;
        const double at = p.isSet(atOpt) ? p.value(atOpt).toDouble(&ok) : 0.0;
        if (!ok || at < 0) {
            err << "--at-time " << p.value(atOpt) << ": not a time in seconds\n";
            return 2;
        }
        if (const auto size = mca::ui::parseImageSize(p.value(sizeOpt), nullptr)) window.resize(*size);
        window.viewPanel()->setField(*field);
        bool taken = false;
        auto grab = [&] {
            if (taken) return;
            taken = true;
            window.runController()->pause();
            QTimer::singleShot(1500, &window, [&] {
                const bool saved = window.grab().save(file, "PNG");
                err << (saved ? "wrote " : "could not write ") << file << "\n";
                QCoreApplication::exit(saved ? 0 : 1);
            });
        };
        QObject::connect(window.runController(), &mca::ui::RunController::snapshotTaken, &window, [&] {
            const mca::Snapshot* s = window.runController()->snapshot();
            if (s && s->time >= at) grab();
        });
        QObject::connect(window.runController(), &mca::ui::RunController::runEnded, &window,
                         [&](mca::RunState, const QString&) { grab(); });
        QTimer::singleShot(500, &window, [&] {
            if (!window.startRun()) {
                err << "the scene cannot run\n";
                QCoreApplication::exit(2);
            }
        });
    }
    return app->exec();
}

// mca-studio: the desktop application, and its batch picture mode.
//
//   mca-studio [SCENE.json]                      the main window, opening SCENE.json if given
//   mca-studio --offscreen SCENE.json --export-image OUT.png [--at-time T] [--field NAME]
//              [--size WxH] [--set KEY=VALUE ...] [--overwrite]
//                                                runs SCENE to T and writes the picture; no window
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

#include <QApplication>
#include <QCommandLineParser>
#include <QCoreApplication>
#include <QTextStream>

#include <cstdio>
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
    mca::ui::prepareGraphics(); // before any Q*Application
    const bool offscreen = hasFlag(argc, argv, "--offscreen");
    // The batch mode needs no window system connection of Qt's (VTK opens its own X display).
    std::unique_ptr<QCoreApplication> app = offscreen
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
    const QCommandLineOption overwriteOpt("overwrite", "Replace an existing picture.");
    const QCommandLineOption benchOpt("bench-live", "Measure the live view and print a table.");
    const QCommandLineOption secondsOpt("seconds", "Seconds per bench-live measurement (default 4).", "S", "4");
    p.addOptions({offscreenOpt, imageOpt, atOpt, fieldOpt, sizeOpt, setOpt, overwriteOpt, benchOpt,
                  secondsOpt});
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
    return app->exec();
}

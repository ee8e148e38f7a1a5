// OffscreenExport: `mca-studio --offscreen SCENE.json --export-image OUT.png`, the batch picture.
//
// Runs the scene in a SolverRunner to the requested time (the scene's end time by default),
// renders the chosen field with the offscreen renderer (scalar bar with units, time label, scale
// bar) and writes the PNG atomically. Exit codes follow the command-line solver: 0 written; 2
// invalid input (the message names the option or the scene field, the value and what is allowed;
// an existing output without --overwrite is refused here too); 3 the run became unstable before
// the time (the picture of the last state is still written, the message says where and when);
// 1 when there is no X display to render with.
//
// With `sequenceDir` set (--export-sequence DIR --every T) it writes the pictures of the run at
// 0, T, 2T, ... instead (SequenceExport.hpp), with the same exit codes. `arrows` and `cracks`
// draw the overlays of AutomataLayer in either picture.
#pragma once

#include <QSize>
#include <QString>
#include <QStringList>
#include <QTextStream>

#include <optional>

namespace mca::ui {

struct OffscreenExportOptions {
    QString scenePath;
    QString imagePath;
    std::optional<double> atTime; // s; the scene's end time when absent
    QString field = "pressure";   // a FieldInfo::name
    QSize size{1280, 720};
    bool overwrite = false;
    QStringList overrides;        // "path=value", as the CLI's --set
    bool arrows = false;          // --arrows: velocity arrows
    bool cracks = false;          // --cracks: the broken lattice pairs
    QString sequenceDir;          // --export-sequence DIR
    std::optional<double> every;  // --every T, s
};

// "1280x720" -> size; each side 16..16384 pixels. On error returns nullopt with the message.
std::optional<QSize> parseImageSize(const QString& text, QString* error);

// Runs the export; progress and errors go to `err`. Returns the exit code.
int runOffscreenExport(const OffscreenExportOptions& options, QTextStream& err);

} // namespace mca::ui

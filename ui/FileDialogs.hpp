// FileDialogs: the window's file dialogs and where they open.
//
// - Scene files (open, save as) open in the folder of the last scene opened or saved when the
//   user can write there, else in the user's documents folder (never the program's own folder of
//   shipped scenes); exports (pictures, CSV, image sequences) open in the folder of the last
//   export, at first the documents folder.
// - A save dialog adds the file type's extension to a name typed without one ("spaced-oblique"
//   is saved as spaced-oblique.json, so that Open, which lists *.json, shows it), and asks before
//   replacing a file (of the name with its extension).
#pragma once

#include <QString>
#include <QStringList>

class QFileDialog;
class QWidget;

namespace mca::ui {

enum class FileKind { Scene, Export };

// The user's documents folder (their home when there is none).
QString documentsDirectory();
// Where a dialog for `kind` opens now (QSettings "lastDirectory" / "lastExportDirectory").
QString dialogDirectory(FileKind kind);
// Remembers the folder of `path` for the next dialog of `kind`.
void rememberDirectory(FileKind kind, const QString& path);
// The recent scene files (QSettings "recentFiles", newest first, at most 8); remembering one also
// remembers its folder for the scene dialogs.
QStringList recentFiles();
void rememberRecentFile(const QString& path);
// `path` with ".suffix" appended when its file name has no extension.
QString withSuffix(const QString& path, const QString& suffix);

// A save dialog for `kind`: opens in dialogDirectory(kind), adds `suffix` (no dot: "json").
// The caller exec()s it (tests drive it through its widgets) and reads savePath().
QFileDialog* makeSaveDialog(QWidget* parent, FileKind kind, const QString& title,
                            const QString& filter, const QString& suffix);
QString savePath(const QFileDialog& dialog);

// Modal dialogs: "" when cancelled. The chosen folder is remembered.
QString askSaveFile(QWidget* parent, FileKind kind, const QString& title, const QString& filter,
                    const QString& suffix);
QString askOpenFile(QWidget* parent, const QString& title, const QString& filter);
QString askDirectory(QWidget* parent, const QString& title);

} // namespace mca::ui

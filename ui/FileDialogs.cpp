// FileDialogs: QFileDialog set up with the window's folders and extensions.
#include "FileDialogs.hpp"

#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QSettings>
#include <QStandardPaths>

namespace mca::ui {

namespace {
const char* key(FileKind kind) {
    return kind == FileKind::Scene ? "lastDirectory" : "lastExportDirectory";
}
} // namespace

QString documentsDirectory() {
    const QString docs = QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation);
    return !docs.isEmpty() && QFileInfo(docs).isDir() ? docs : QDir::homePath();
}

QString dialogDirectory(FileKind kind) {
    const QString last = QSettings().value(key(kind)).toString();
    const QFileInfo info(last);
    // A folder the user cannot write to (the installed scenes) is no place to save into.
    if (!last.isEmpty() && info.isDir() && info.isWritable()) return info.absoluteFilePath();
    return documentsDirectory();
}

void rememberDirectory(FileKind kind, const QString& path) {
    if (path.isEmpty()) return;
    const QFileInfo info(path);
    QSettings().setValue(key(kind), info.isDir() ? info.absoluteFilePath() : info.absolutePath());
}

QStringList recentFiles() {
    return QSettings().value("recentFiles").toStringList();
}

void rememberRecentFile(const QString& path) {
    constexpr int kMaxRecentFiles = 8;
    QStringList files = recentFiles();
    const QString absolute = QFileInfo(path).absoluteFilePath();
    files.removeAll(absolute);
    files.prepend(absolute);
    while (files.size() > kMaxRecentFiles) files.removeLast();
    QSettings().setValue("recentFiles", files);
    rememberDirectory(FileKind::Scene, absolute);
}

QString withSuffix(const QString& path, const QString& suffix) {
    if (path.isEmpty() || suffix.isEmpty() || !QFileInfo(path).suffix().isEmpty()) return path;
    return path + "." + suffix;
}

QFileDialog* makeSaveDialog(QWidget* parent, FileKind kind, const QString& title,
                            const QString& filter, const QString& suffix) {
    auto* dialog = new QFileDialog(parent, title, dialogDirectory(kind), filter);
    dialog->setObjectName("saveDialog");
    dialog->setAcceptMode(QFileDialog::AcceptSave);
    dialog->setFileMode(QFileDialog::AnyFile);
    dialog->setDefaultSuffix(suffix); // the dialog asks about the name with it
    return dialog;
}

QString savePath(const QFileDialog& dialog) {
    const QStringList files = dialog.selectedFiles();
    return files.isEmpty() ? QString() : withSuffix(files.front(), dialog.defaultSuffix());
}

QString askSaveFile(QWidget* parent, FileKind kind, const QString& title, const QString& filter,
                    const QString& suffix) {
    QFileDialog* dialog = makeSaveDialog(parent, kind, title, filter, suffix);
    QString path;
    if (dialog->exec() == QDialog::Accepted) path = savePath(*dialog);
    delete dialog;
    rememberDirectory(kind, path);
    return path;
}

QString askOpenFile(QWidget* parent, const QString& title, const QString& filter) {
    const QString path =
        QFileDialog::getOpenFileName(parent, title, dialogDirectory(FileKind::Scene), filter);
    rememberDirectory(FileKind::Scene, path);
    return path;
}

QString askDirectory(QWidget* parent, const QString& title) {
    const QString dir =
        QFileDialog::getExistingDirectory(parent, title, dialogDirectory(FileKind::Export));
    rememberDirectory(FileKind::Export, dir);
    return dir;
}

} // namespace mca::ui

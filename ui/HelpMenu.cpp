// HelpMenu: the user guide, the shortcuts and About.
#include "HelpMenu.hpp"

#include <QAction>
#include <QDialog>
#include <QDialogButtonBox>
#include <QMainWindow>
#include <QMenuBar>
#include <QMessageBox>
#include <QTextBrowser>
#include <QVBoxLayout>

#include <algorithm>

namespace mca::ui {

namespace {

// A non-modal window with a text browser (one per kind: shown again, not made again).
void showText(QMainWindow* window, const QString& name, const QString& title,
              const QString& markdown, QSize size) {
    auto* dialog = window->findChild<QDialog*>(name + "Dialog");
    if (!dialog) {
        dialog = new QDialog(window);
        dialog->setObjectName(name + "Dialog");
        dialog->setWindowTitle(title);
        auto* layout = new QVBoxLayout(dialog);
        auto* text = new QTextBrowser(dialog);
        text->setObjectName(name + "Text");
        text->setOpenExternalLinks(true);
        text->setMarkdown(markdown);
        layout->addWidget(text);
        auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, dialog);
        QObject::connect(buttons, &QDialogButtonBox::rejected, dialog, &QDialog::close);
        layout->addWidget(buttons);
        dialog->resize(size);
    }
    dialog->show();
    dialog->raise();
}

} // namespace

QString shortcutsText(const QWidget* window) {
    QStringList lines;
    for (const QAction* a : window->findChildren<QAction*>()) {
        if (a->shortcut().isEmpty()) continue;
        QString what = a->text().remove('&');
        if (what.endsWith("...")) what.chop(3);
        lines << QString("| %1 | %2 |").arg(a->shortcut().toString(QKeySequence::NativeText), what);
    }
    std::sort(lines.begin(), lines.end());
    lines.removeDuplicates();
    return "| Keys | Command |\n|---|---|\n" + lines.join('\n') +
           "\n\nIn the view: drag a handle to edit the scene (before a run), drag elsewhere or "
           "with "
           "the middle button to pan, the wheel to zoom. In a plot: drag to zoom in, right click "
           "to zoom out, double click for the whole run.\n";
}

QString aboutText() {
#ifdef MCA_VERSION
    const QString version = MCA_VERSION;
#else
    const QString version = "?";
#endif
    return QObject::tr("<h3>MCA Studio %1</h3><p>Movable cellular automata: set up a scene (a "
                       "1D chain, a 2D compression specimen, a rod penetrating plates), run it "
                       "and watch it live, read its results and export them.</p><p>The solver "
                       "is the same as the command line's <tt>mca run</tt>: the same scene "
                       "gives the same numbers.</p>")
        .arg(version);
}

void addHelpMenu(QMainWindow* window) {
    QMenu* help = window->menuBar()->addMenu(QObject::tr("&Help"));
    auto* guide = help->addAction(QObject::tr("&User guide"), window, [window] {
        showText(window, "userGuide", QObject::tr("MCA Studio user guide"), userGuideMarkdown(),
                 QSize(820, 700));
    });
    guide->setObjectName("userGuide");
    guide->setShortcut(QKeySequence::HelpContents);
    auto* keys = help->addAction(QObject::tr("&Keyboard shortcuts"), window, [window] {
        showText(window, "shortcuts", QObject::tr("Keyboard shortcuts"), shortcutsText(window),
                 QSize(520, 520));
    });
    keys->setObjectName("shortcuts");
    auto* about = help->addAction(QObject::tr("&About MCA Studio"), window, [window] {
        QMessageBox::about(window, QObject::tr("About MCA Studio"), aboutText());
    });
    about->setObjectName("about");
}

} // namespace mca::ui

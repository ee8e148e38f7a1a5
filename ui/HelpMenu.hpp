// HelpMenu: the window's Help menu: the user guide (docs/studio.md, embedded in the program at
// build time and shown as formatted text), the keyboard shortcuts (read from the window's own
// actions, so the list is always the one in force) and About (the version, what the program is).
//
// Object names: the actions "userGuide", "shortcuts", "about"; the guide's and the shortcuts'
// text browsers "userGuideText" and "shortcutsText".
#pragma once

#include <QString>

class QMainWindow;
class QWidget;

namespace mca::ui {

// docs/studio.md as it was at build time (Markdown).
QString userGuideMarkdown();
// One line per action of `window` that has a shortcut: "Ctrl+R    Run".
QString shortcutsText(const QWidget* window);
// The About box's text, with the version.
QString aboutText();
// Adds the Help menu and its actions to `window`'s menu bar.
void addHelpMenu(QMainWindow* window);

} // namespace mca::ui

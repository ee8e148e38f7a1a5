// ScenePanel: the form that edits the scene document's fields, built from the scene type's
// FieldSpec table (SceneTypes.hpp).
//
// Each field is a row: label with its display unit, an editor (a line edit for numbers, so that
// any text can be typed and is then judged by the scene's own validation; a combo box for
// choices and materials) and, under it, the field's message when its value is not allowed. The
// panel writes every committed edit (Return or leaving the field; a combo's choice) into the
// document as one undoable step, and refreshes its editors from the document on every change
// (undo, redo, open). A problem that belongs to no form field (an unknown key in a file) is shown
// at the bottom.
//
// A scene type with a list of bodies (the penetration's plates) shows one titled group of rows per
// item ("Plate 2"), each with a Remove button (while more than the minimum remain), and an Add
// button after the last; adding or removing is one undoable edit, and the form is rebuilt when the
// number of items changes.
//
// Object names, for tests and style sheets: the editor of a field is named by its path
// ("chain.automata", "penetration.plates.1.thickness"), its message label "error:" + path, the
// bottom message "sceneError"; the list's buttons "addItem" and "removeItem:N".
#pragma once

#include "SceneDocument.hpp"

#include <QHash>
#include <QWidget>

class QFormLayout;
class QLabel;
class QLineEdit;

namespace mca::ui {

class ScenePanel : public QWidget {
    Q_OBJECT

public:
    explicit ScenePanel(SceneDocument* doc, QWidget* parent = nullptr);

    // The editor widget of a field, or null.
    QWidget* editor(const QString& path) const;
    // The message shown for a field ("" when it is valid).
    QString message(const QString& path) const;

private:
    struct Row {
        FieldSpec spec;
        QWidget* editor = nullptr;
        QLabel* error = nullptr;
    };
    void rebuild(); // when the scene type changes
    void refresh(); // values and messages from the document
    void commit(const Row& row);

    SceneDocument* doc_;
    QFormLayout* form_ = nullptr;
    QString formSignature() const;
    QLabel* sceneError_ = nullptr;
    QString builtFor_; // the type and the list's length the form was built for
    QList<Row> rows_;
    bool refreshing_ = false;
};

// The names a material field may take: the presets and the document's own materials.
QStringList materialNames(const SceneDocument& doc);

// The path of the scene type's first material field ("chain.material"), "" if it has none.
QString materialFieldPath(const SceneDocument& doc);

// Ctrl+Z / Ctrl+Shift+Z in `edit` undo and redo the document's edits when nothing has been typed
// into it since its value was committed (while typing, they undo the typing): a text field never
// swallows them.
void letUndoReachTheDocument(QLineEdit* edit);

// Marks an editor as invalid (red frame) or valid.
void markInvalid(QWidget* editor, bool invalid);
// Adds `editor` (owned by `owner`) to `form` under the spec's label (with its unit), above a hidden
// error label named `errorName` that shows the field's validation message; returns that label.
QLabel* addFieldRow(QWidget* owner, QFormLayout* form, const FieldSpec& spec, QWidget* editor,
                    const QString& errorName);

} // namespace mca::ui

// SceneDocument: the scene being edited, as the JSON document of the CLI's scene format, with
// undo/redo and validation.
//
// The document is kept raw (ordered JSON, comment keys included) so that what the user typed,
// valid or not, is what the form shows, and a saved file is the user's file with their edits.
// Validation is SceneIO's own: the document is serialised and handed to parseScene, so the GUI and
// the files accept exactly the same scenes, with the same messages. The whole document's first
// problem comes from one parse; each editable field also gets its own message, from a parse of the
// type's default document with only that field (and the scene's materials) taken from this one, so
// several bad fields are all marked at once.
//
// Every edit is a QUndoCommand on undoStack(); undo and redo restore the field's previous value
// (or its absence). The stack's clean state is the saved state.
#pragma once

#include "SceneTypes.hpp"

#include "mca/SceneDesc.hpp"

#include <QHash>
#include <QObject>
#include <QString>
#include <QUndoStack>

#include <optional>

namespace mca::ui {

class SceneDocument : public QObject {
    Q_OBJECT

public:
    explicit SceneDocument(QObject* parent = nullptr);

    // Replaces the whole document (new scene, opened file); clears the undo history.
    void reset(const Json& doc, const QString& filePath = {});
    // Reads a scene file. Refuses (returns false with the message) a file that is not a JSON
    // object; a JSON object with invalid fields opens, with the problems marked.
    bool load(const QString& path, QString* error);
    // Writes the document as JSON (2-space indent) through a temporary file renamed into place.
    bool save(const QString& path, QString* error);

    const Json& json() const { return doc_; }
    std::string text() const { return doc_.dump(2) + "\n"; }
    QString type() const;
    const SceneTypeUi& typeUi() const { return sceneTypeUi(type()); }
    QString filePath() const { return filePath_; }
    QString displayName() const;
    bool isModified() const { return !undo_.isClean(); }
    QUndoStack* undoStack() { return &undo_; }

    // A field by dotted path ("chain.automata"); null when absent.
    Json value(const QString& path) const;
    // The value the scene runs with: the document's, or the default it resolves to when the file
    // leaves the field out (while another field is invalid: the last valid state's); for display.
    Json effectiveValue(const QString& path) const;
    // Sets a field (null removes it) as one undoable edit; nothing happens if it is unchanged.
    void setValue(const QString& path, const Json& value, const QString& what = {});
    // The scene type's list (the plates): appends a copy of the last item (`gap` set to the
    // list's newItemGap) or removes item `index`, each as one undoable edit. Refused (false) past
    // the list's bounds.
    bool addListItem();
    bool removeListItem(int index);
    // Applies without an undo entry (used by the undo commands themselves).
    void applyValue(const QString& path, const Json& value);

    // Validation of the whole document.
    bool isValid() const { return scene_.has_value(); }
    const SceneDesc* scene() const { return scene_ ? &*scene_ : nullptr; }
    QString errorPath() const { return errorPath_; }
    QString errorMessage() const { return errorMessage_; }
    // The message for one field when that field alone is invalid, else "".
    QString fieldError(const QString& path) const;

signals:
    void changed();  // any change of content (edit, undo, redo, reset)
    void replaced(); // reset(): another document (new, opened), before changed()
    void validityChanged(bool valid);
    void filePathChanged(const QString& path);

private:
    void revalidate();

    Json doc_;
    QString filePath_;
    QUndoStack undo_;
    std::optional<SceneDesc> scene_;
    Json resolved_; // sceneToJson of the last valid state of this document (null before one)
    QString errorPath_, errorMessage_;
    mutable QHash<QString, QString> fieldErrors_; // cache, cleared on every change
    bool wasValid_ = false;
};

} // namespace mca::ui

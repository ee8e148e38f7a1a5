// SceneDocument: dotted-path access to the JSON document, the undo command, and validation
// through SceneIO's parseScene.
#include "SceneDocument.hpp"

#include "mca/SceneIO.hpp"

#include <QFile>
#include <QFileInfo>
#include <QSaveFile>
#include <QUndoCommand>

namespace mca::ui {

namespace {

QStringList segments(const QString& path) {
    return path.split('.', Qt::SkipEmptyParts);
}

// A segment of digits indexes an array ("penetration.plates.0.thickness"), as in SceneIO's paths.
bool isIndex(const QString& seg, std::size_t* index) {
    bool ok = false;
    const qulonglong v = seg.toULongLong(&ok);
    if (ok) *index = static_cast<std::size_t>(v);
    return ok;
}

const Json* find(const Json& doc, const QString& path) {
    const Json* node = &doc;
    for (const QString& seg : segments(path)) {
        std::size_t index = 0;
        if (node->is_array() && isIndex(seg, &index)) {
            if (index >= node->size()) return nullptr;
            node = &(*node)[index];
            continue;
        }
        if (!node->is_object()) return nullptr;
        const auto it = node->find(seg.toStdString());
        if (it == node->end()) return nullptr;
        node = &*it;
    }
    return node;
}

// Sets (or, for null, removes) a field, creating the objects on the way. An array element is set
// only if the array has it (arrays are not grown here; null there removes nothing).
void assign(Json& doc, const QString& path, const Json& value) {
    const QStringList segs = segments(path);
    if (segs.isEmpty()) return;
    Json* node = &doc;
    for (qsizetype k = 0; k + 1 < segs.size(); ++k) {
        std::size_t index = 0;
        if (node->is_array() && isIndex(segs[k], &index)) {
            if (index >= node->size()) return;
            node = &(*node)[index];
            continue;
        }
        if (!node->is_object()) *node = Json::object();
        const std::string key = segs[k].toStdString();
        if (value.is_null() && !node->contains(key)) return; // nothing to remove
        node = &(*node)[key];
    }
    std::size_t index = 0;
    if (node->is_array() && isIndex(segs.back(), &index)) {
        if (index < node->size() && !value.is_null()) (*node)[index] = value;
        return;
    }
    if (!node->is_object()) *node = Json::object();
    if (value.is_null())
        node->erase(segs.back().toStdString());
    else
        (*node)[segs.back().toStdString()] = value;
}

class SetFieldCommand : public QUndoCommand {
public:
    SetFieldCommand(SceneDocument* doc, QString path, Json before, Json after, const QString& what)
        : QUndoCommand(what), doc_(doc), path_(std::move(path)), before_(std::move(before)),
          after_(std::move(after)) {}
    void redo() override { doc_->applyValue(path_, after_); }
    void undo() override { doc_->applyValue(path_, before_); }

private:
    SceneDocument* doc_;
    QString path_;
    Json before_, after_;
};

} // namespace

// A new document is the reference penetration (resources/scenes/penetration.json): the scene the
// application opens with.
SceneDocument::SceneDocument(QObject* parent) : QObject(parent) {
    reset(sceneTypeUi("penetration").defaultDocument());
}

QString SceneDocument::type() const {
    const Json* t = find(doc_, "type");
    return t && t->is_string() ? QString::fromStdString(t->get<std::string>()) : QString();
}

QString SceneDocument::displayName() const {
    if (!filePath_.isEmpty()) return QFileInfo(filePath_).fileName();
    const Json* n = find(doc_, "name");
    if (n && n->is_string() && !n->get<std::string>().empty())
        return QString::fromStdString(n->get<std::string>());
    return tr("untitled");
}

void SceneDocument::reset(const Json& doc, const QString& filePath) {
    undo_.clear();
    doc_ = doc;
    resolved_ = Json(); // another document: none of its states was valid yet
    filePath_ = filePath;
    revalidate();
    undo_.setClean();
    emit filePathChanged(filePath_);
    emit replaced();
    emit changed();
}

bool SceneDocument::load(const QString& path, QString* error) {
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) {
        if (error) *error = QString("%1: cannot read the file: %2").arg(path, f.errorString());
        return false;
    }
    const QByteArray bytes = f.readAll();
    Json doc = Json::parse(bytes.constData(), bytes.constData() + bytes.size(), nullptr, false);
    if (doc.is_discarded() || !doc.is_object()) {
        // SceneIO's reader says exactly what is wrong (line, column, reason).
        try {
            loadScene(path.toStdString());
            if (error) *error = QString("%1: the document is not a JSON object").arg(path);
        } catch (const SceneError& e) {
            if (error) *error = QString::fromStdString(e.what());
        }
        return false;
    }
    reset(doc, path);
    return true;
}

bool SceneDocument::save(const QString& path, QString* error) {
    QSaveFile f(path);
    const std::string t = text();
    if (!f.open(QIODevice::WriteOnly) || f.write(t.data(), static_cast<qint64>(t.size())) < 0 ||
        !f.commit()) {
        if (error) *error = QString("%1: cannot write: %2").arg(path, f.errorString());
        return false;
    }
    if (filePath_ != path) {
        filePath_ = path;
        emit filePathChanged(path);
    }
    undo_.setClean();
    return true;
}

Json SceneDocument::value(const QString& path) const {
    const Json* v = find(doc_, path);
    return v ? *v : Json();
}

Json SceneDocument::effectiveValue(const QString& path) const {
    if (const Json* v = find(doc_, path)) return *v;
    // While a field is invalid, the other fields' defaults are those of the last valid state
    // (the form's drop-downs keep showing them).
    if (const Json* r = resolved_.is_null() ? nullptr : find(resolved_, path)) return *r;
    return Json();
}

void SceneDocument::setValue(const QString& path, const Json& v, const QString& what) {
    const Json before = value(path);
    if (before == v) return;
    undo_.push(new SetFieldCommand(this, path, before, v,
                                   what.isEmpty() ? tr("Edit %1").arg(path) : what));
}

bool SceneDocument::addListItem() {
    const ListSpec& list = typeUi().list;
    const int n = typeUi().listCount(doc_);
    if (list.arrayPath.isEmpty() || n < 1 || n >= list.maxItems) return false;
    Json items = value(list.arrayPath);
    Json item = items.back();
    item["gap"] = list.newItemGap;
    items.push_back(item);
    setValue(list.arrayPath, items, tr("Add %1").arg(list.itemTitle.arg(n + 1).toLower()));
    return true;
}

bool SceneDocument::removeListItem(int index) {
    const ListSpec& list = typeUi().list;
    const int n = typeUi().listCount(doc_);
    if (list.arrayPath.isEmpty() || index < 0 || index >= n || n <= list.minItems) return false;
    Json items = value(list.arrayPath);
    items.erase(items.begin() + index);
    setValue(list.arrayPath, items, tr("Remove %1").arg(list.itemTitle.arg(index + 1).toLower()));
    return true;
}

void SceneDocument::applyValue(const QString& path, const Json& v) {
    assign(doc_, path, v);
    revalidate();
    emit changed();
}

void SceneDocument::revalidate() {
    fieldErrors_.clear();
    try {
        scene_ = parseScene(text(), displayName().toStdString());
        resolved_ = Json::parse(sceneToJson(*scene_));
        errorPath_.clear();
        errorMessage_.clear();
    } catch (const SceneError& e) {
        scene_.reset(); // resolved_ stays: the last valid state's (effectiveValue)
        errorPath_ = QString::fromStdString(e.path());
        errorMessage_ = QString::fromStdString(e.what());
    }
    if (wasValid_ != isValid()) {
        wasValid_ = isValid();
        emit validityChanged(wasValid_);
    }
}

QString SceneDocument::fieldError(const QString& path) const {
    if (isValid()) return {};
    const auto cached = fieldErrors_.constFind(path);
    if (cached != fieldErrors_.constEnd()) return *cached;
    // The type's default document with this one field (and the scene's materials, which the field
    // may refer to) taken from this document.
    Json probe = typeUi().defaultDocument();
    if (const Json* m = find(doc_, "materials")) probe["materials"] = *m;
    // A field of a list item beyond the default's items (the third plate): the probe gets as many
    // items, copies of its first, so that the field has a place.
    const ListSpec& list = typeUi().list;
    if (!list.arrayPath.isEmpty() && path.startsWith(list.arrayPath + ".")) {
        const Json* mine = find(doc_, list.arrayPath);
        Json* theirs = const_cast<Json*>(find(probe, list.arrayPath));
        if (mine && theirs && mine->is_array() && theirs->is_array() && !theirs->empty())
            while (theirs->size() < mine->size()) theirs->push_back(theirs->front());
    }
    assign(probe, path, value(path));
    QString message;
    try {
        parseScene(probe.dump(), displayName().toStdString());
    } catch (const SceneError& e) {
        const QString p = QString::fromStdString(e.path());
        if (p == path || p.startsWith(path + ".")) message = QString::fromStdString(e.what());
    }
    if (message.isEmpty() && errorPath_ == path) message = errorMessage_;
    fieldErrors_.insert(path, message);
    return message;
}

} // namespace mca::ui

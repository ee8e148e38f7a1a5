// ScenePanel: editors made from FieldSpecs, committed into the SceneDocument, refreshed from it.
#include "ScenePanel.hpp"

#include "mca/SceneIO.hpp"

#include <QApplication>
#include <QComboBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalBlocker>
#include <QToolButton>
#include <QVBoxLayout>

namespace mca::ui {

QStringList materialNames(const SceneDocument& doc) {
    QStringList names;
    for (const auto& [name, m] : materialPresets()) names << QString::fromStdString(name);
    const Json materials = doc.value("materials");
    if (materials.is_object())
        for (const auto& item : materials.items()) {
            const QString n = QString::fromStdString(item.key());
            if (!n.startsWith('_') && !names.contains(n)) names << n;
        }
    return names;
}

QString materialFieldPath(const SceneDocument& doc) {
    for (const FieldSpec& f : doc.typeUi().expandFields(doc.json()))
        if (f.kind == FieldSpec::Kind::Material) return f.path;
    return {};
}

QLabel* addFieldRow(QWidget* owner, QFormLayout* form, const FieldSpec& spec, QWidget* editor,
                    const QString& errorName) {
    QWidget* parent = owner;
    auto* error = new QLabel(parent);
    error->setObjectName(errorName);
    error->setWordWrap(true);
    error->setStyleSheet("color: #d33;");
    error->hide();
    auto* cell = new QWidget(parent);
    auto* v = new QVBoxLayout(cell);
    v->setContentsMargins(0, 0, 0, 0);
    v->setSpacing(2);
    v->addWidget(editor);
    v->addWidget(error);
    form->addRow(spec.unit.isEmpty() ? spec.label : spec.label + " (" + spec.unit + ")", cell);
    return error;
}

namespace {
// Lets the window's Undo/Redo shortcuts through a line edit with nothing to undo itself.
class UndoRouter : public QObject {
public:
    using QObject::QObject;
    bool eventFilter(QObject* o, QEvent* e) override {
        if (e->type() != QEvent::ShortcutOverride) return false;
        auto* edit = qobject_cast<QLineEdit*>(o);
        auto* key = static_cast<QKeyEvent*>(e);
        if (!edit) return false;
        // Nothing typed since the value was committed: the keys are the document's.
        const bool pass = (key->matches(QKeySequence::Undo) || key->matches(QKeySequence::Redo)) &&
                          !edit->isModified();
        if (!pass) return false; // the line edit's own undo of what is being typed
        key->ignore();           // not overridden: the shortcut goes to the window's action
        return true;
    }
};
} // namespace

void letUndoReachTheDocument(QLineEdit* edit) {
    static UndoRouter* router = new UndoRouter(qApp);
    edit->installEventFilter(router);
    QObject::connect(edit, &QLineEdit::editingFinished, edit, [edit] { edit->setModified(false); });
}

void markInvalid(QWidget* editor, bool invalid) {
    if (!editor || editor->property("invalid").toBool() == invalid) return;
    editor->setProperty("invalid", invalid);
    editor->setStyleSheet(invalid ? "border: 2px solid #d33;" : "");
}

ScenePanel::ScenePanel(SceneDocument* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
    auto* outer = new QVBoxLayout(this);
    form_ = new QFormLayout;
    form_->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
    outer->addLayout(form_);
    sceneError_ = new QLabel(this);
    sceneError_->setObjectName("sceneError");
    sceneError_->setWordWrap(true);
    sceneError_->setStyleSheet("color: #d33;");
    sceneError_->hide();
    outer->addWidget(sceneError_);
    outer->addStretch(1);
    connect(doc_, &SceneDocument::changed, this, [this] {
        if (builtFor_ != formSignature()) rebuild();
        refresh();
    });
    rebuild();
    refresh();
}

QString ScenePanel::formSignature() const {
    return doc_->typeUi().type + "/" + QString::number(doc_->typeUi().listCount(doc_->json()));
}

void ScenePanel::rebuild() {
    // The old rows go later: a list's Add or Remove button rebuilds the form from its own click.
    // Hiding a focused editor makes it commit: not while the form is being replaced.
    refreshing_ = true;
    while (form_->rowCount() > 0) {
        const QFormLayout::TakeRowResult taken = form_->takeRow(0);
        for (QLayoutItem* cell : {taken.labelItem, taken.fieldItem}) {
            if (!cell) continue;
            if (QWidget* w = cell->widget()) {
                w->hide();
                w->setObjectName(QString()); // not found by name while it waits to go
                for (QObject* child : w->findChildren<QObject*>()) child->setObjectName(QString());
                w->deleteLater();
            }
            delete cell;
        }
    }
    refreshing_ = false;
    rows_.clear();
    builtFor_ = formSignature();
    const SceneTypeUi& type = doc_->typeUi();
    const int items = type.listCount(doc_->json());
    int item = -1;
    auto addButton = [this, &type, items] {
        auto* add = new QPushButton(type.list.addLabel, this);
        add->setObjectName("addItem");
        add->setEnabled(items < type.list.maxItems);
        connect(add, &QPushButton::clicked, this, [this] { doc_->addListItem(); });
        form_->addRow(add);
    };
    for (const FieldSpec& spec : type.expandFields(doc_->json())) {
        if (spec.item != item) { // the title of a list item, with its Remove button
            item = spec.item;
            if (item < 0) {
                addButton();
            } else {
                auto* head = new QWidget(this);
                auto* h = new QHBoxLayout(head);
                h->setContentsMargins(0, item > 0 ? 8 : 0, 0, 0);
                auto* title = new QLabel("<b>" + type.list.itemTitle.arg(item + 1) + "</b>", head);
                h->addWidget(title, 1);
                auto* remove = new QToolButton(head);
                remove->setText(tr("Remove"));
                remove->setObjectName(QString("removeItem:%1").arg(item));
                remove->setToolTip(
                    tr("Remove %1 from the scene").arg(type.list.itemTitle.arg(item + 1)));
                remove->setEnabled(items > type.list.minItems);
                connect(remove, &QToolButton::clicked, this,
                        [this, item] { doc_->removeListItem(item); });
                h->addWidget(remove);
                form_->addRow(head);
            }
        }
        Row row;
        row.spec = spec;
        if (spec.kind == FieldSpec::Kind::Choice || spec.kind == FieldSpec::Kind::Material ||
            spec.kind == FieldSpec::Kind::Boolean) {
            auto* box = new QComboBox(this);
            if (spec.kind == FieldSpec::Kind::Choice) box->addItems(spec.choices);
            if (spec.kind == FieldSpec::Kind::Boolean) box->addItems({"true", "false"});
            connect(box, &QComboBox::activated, this, [this, path = spec.path] {
                for (const Row& r : rows_)
                    if (r.spec.path == path) commit(r);
            });
            row.editor = box;
        } else {
            auto* edit = new QLineEdit(this);
            letUndoReachTheDocument(edit);
            connect(edit, &QLineEdit::editingFinished, this, [this, path = spec.path] {
                for (const Row& r : rows_)
                    if (r.spec.path == path) commit(r);
            });
            row.editor = edit;
        }
        row.editor->setObjectName(spec.path);
        row.editor->setToolTip(spec.help + "\n(" + spec.path + ")");
        row.error = addFieldRow(this, form_, spec, row.editor, "error:" + spec.path);
        rows_.push_back(row);
    }
    if (item >= 0) addButton(); // a list and nothing after it
}

void ScenePanel::commit(const Row& row) {
    if (refreshing_) return;
    QString text;
    if (auto* box = qobject_cast<QComboBox*>(row.editor))
        text = box->currentText();
    else if (auto* edit = qobject_cast<QLineEdit*>(row.editor))
        text = edit->text();
    doc_->setValue(row.spec.path, parseFieldText(row.spec, text), tr("Set %1").arg(row.spec.label));
}

void ScenePanel::refresh() {
    refreshing_ = true;
    bool shownFormError = false;
    for (Row& row : rows_) {
        const Json v = doc_->value(row.spec.path);
        // A choice the file leaves out shows the default the scene runs with.
        const QString text =
            fieldText(row.spec, v.is_null() ? doc_->effectiveValue(row.spec.path) : v);
        if (auto* box = qobject_cast<QComboBox*>(row.editor)) {
            const QSignalBlocker block(box);
            if (row.spec.kind == FieldSpec::Kind::Material) {
                box->clear();
                box->addItems(materialNames(*doc_));
            }
            int index = box->findText(text);
            if (index < 0 && !text.isEmpty()) { // a value outside the list stays visible
                box->addItem(text);
                index = box->count() - 1;
            }
            box->setCurrentIndex(index);
        } else if (auto* edit = qobject_cast<QLineEdit*>(row.editor)) {
            // A field the file leaves out shows the default it runs with, greyed (not written).
            edit->setPlaceholderText(v.is_null() ? text : QString());
            // Keep what the user typed when it reads as the same value (e.g. "0.50").
            if (parseFieldText(row.spec, edit->text()) != v) {
                edit->setText(text);
                edit->setCursorPosition(0); // a long text (the description) shows its start
            }
        }
        const QString message = displayMessage(row.spec, doc_->fieldError(row.spec.path));
        row.error->setText(message);
        row.error->setVisible(!message.isEmpty());
        markInvalid(row.editor, !message.isEmpty());
        shownFormError = shownFormError || row.spec.path == doc_->errorPath();
    }
    // The document's first problem, when no form field shows it.
    const bool other = !doc_->isValid() && !shownFormError;
    sceneError_->setText(other ? doc_->errorMessage() : QString());
    sceneError_->setVisible(other);
    refreshing_ = false;
}

QWidget* ScenePanel::editor(const QString& path) const {
    for (const Row& r : rows_)
        if (r.spec.path == path) return r.editor;
    return nullptr;
}

QString ScenePanel::message(const QString& path) const {
    for (const Row& r : rows_)
        if (r.spec.path == path) return r.error->text();
    return {};
}

} // namespace mca::ui

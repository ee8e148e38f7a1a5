// ScenePanel: editors made from FieldSpecs, committed into the SceneDocument, refreshed from it.
#include "ScenePanel.hpp"

#include "mca/SceneIO.hpp"

#include <QComboBox>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QSignalBlocker>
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
    for (const FieldSpec& f : doc.typeUi().fields)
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
        if (builtFor_ != doc_->typeUi().type) rebuild();
        refresh();
    });
    rebuild();
    refresh();
}

void ScenePanel::rebuild() {
    while (form_->rowCount() > 0) form_->removeRow(0);
    rows_.clear();
    builtFor_ = doc_->typeUi().type;
    for (const FieldSpec& spec : doc_->typeUi().fields) {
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
}

void ScenePanel::commit(const Row& row) {
    if (refreshing_) return;
    QString text;
    if (auto* box = qobject_cast<QComboBox*>(row.editor)) text = box->currentText();
    else if (auto* edit = qobject_cast<QLineEdit*>(row.editor)) text = edit->text();
    doc_->setValue(row.spec.path, parseFieldText(row.spec, text), tr("Set %1").arg(row.spec.label));
}

void ScenePanel::refresh() {
    refreshing_ = true;
    bool shownFormError = false;
    for (Row& row : rows_) {
        const Json v = doc_->value(row.spec.path);
        // A choice the file leaves out shows the default the scene runs with.
        const QString text = fieldText(row.spec, v.is_null() ? doc_->effectiveValue(row.spec.path) : v);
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
            // Keep what the user typed when it reads as the same value (e.g. "0.50").
            if (parseFieldText(row.spec, edit->text()) != v) edit->setText(text);
        }
        const QString message = doc_->fieldError(row.spec.path);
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

// ViewPanel: controls, the snapshot-to-layer update, and the hover readout.
#include "ViewPanel.hpp"

#include "MeasureTool.hpp"
#include "SceneHandles.hpp"
#include "VtkView.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QToolBar>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace mca::ui {

ViewPanel::ViewPanel(QWidget* parent) : QWidget(parent) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    // A tool bar: when the view is narrow, what does not fit goes behind its extension button
    // (the row never widens the panel).
    auto* controls = new QToolBar(this);
    controls->setObjectName("viewControls");
    controls->setIconSize(QSize(16, 16));
    fieldCombo_ = new QComboBox(this);
    fieldCombo_->setObjectName("fieldCombo");
    for (std::size_t k = 0; k < kFieldCount; ++k) {
        const FieldInfo& info = fieldInfo(static_cast<Field>(k));
        fieldCombo_->addItem(info.label, static_cast<int>(k));
    }
    fieldCombo_->setCurrentIndex(static_cast<int>(field_));
    connect(fieldCombo_, &QComboBox::currentIndexChanged, this, [this](int index) {
        if (index >= 0) setField(static_cast<Field>(fieldCombo_->itemData(index).toInt()));
    });
    controls->addWidget(new QLabel(tr("Colour by"), this));
    controls->addWidget(fieldCombo_);
    autoRange_ = new QCheckBox(tr("automatic range"), this);
    autoRange_->setObjectName("autoRange");
    autoRange_->setChecked(true);
    min_ = new QLineEdit(this);
    min_->setObjectName("rangeMin");
    max_ = new QLineEdit(this);
    max_->setObjectName("rangeMax");
    for (QLineEdit* e : {min_, max_}) {
        e->setMaximumWidth(110);
        e->setEnabled(false);
        connect(e, &QLineEdit::editingFinished, this, &ViewPanel::rerender);
    }
    min_->setPlaceholderText(tr("min"));
    max_->setPlaceholderText(tr("max"));
    connect(autoRange_, &QCheckBox::toggled, this, [this](bool automatic) {
        min_->setEnabled(!automatic);
        max_->setEnabled(!automatic);
        overRun_->setEnabled(automatic);
        if (!automatic && min_->text().isEmpty() && !layer_->empty()) { // start from what is shown
            const double scale = rangeUnit().scale;
            min_->setText(QString::number(layer_->rangeMin() * scale, 'g', 4));
            max_->setText(QString::number(layer_->rangeMax() * scale, 'g', 4));
        }
        rerender();
    });
    overRun_ = new QCheckBox(tr("over the run"), this);
    overRun_->setObjectName("runRange");
    overRun_->setToolTip(tr("Keep the widest range of the run so far, so that colours compare "
                            "over time"));
    symmetric_ = new QCheckBox(tr("symmetric"), this);
    symmetric_->setObjectName("symmetricRange");
    symmetric_->setToolTip(tr("A range symmetric about zero (for signed fields: zero is the "
                              "middle colour)"));
    for (QCheckBox* b : {overRun_, symmetric_})
        connect(b, &QCheckBox::toggled, this, &ViewPanel::rerender);
    unit_ = new QLabel(this);
    unit_->setObjectName("rangeUnit");
    controls->addWidget(autoRange_);
    controls->addWidget(overRun_);
    controls->addWidget(symmetric_);
    controls->addWidget(min_);
    controls->addWidget(max_);
    controls->addWidget(unit_);
    auto* fit = new QPushButton(tr("Fit"), this);
    fit->setObjectName("fitView");
    fit->setToolTip(tr("Show every automaton, and follow them"));
    connect(fit, &QPushButton::clicked, this, &ViewPanel::fitToAutomata);
    controls->addWidget(fit);
    arrows_ = new QCheckBox(tr("Velocity arrows"), this);
    arrows_->setObjectName("showArrows");
    arrows_->setToolTip(tr("Arrows from the automata's centres, the longest for the fastest "
                           "(at most %1 arrows; the legend gives the scale)")
                            .arg(AutomataLayer::kMaxArrows));
    connect(arrows_, &QCheckBox::toggled, this, [this](bool on) {
        layer_->setShowArrows(on);
        renderNow();
    });
    cracks_ = new QCheckBox(tr("Cracks"), this);
    cracks_->setObjectName("showCracks");
    cracks_->setToolTip(tr("The faces of the broken lattice pairs, in yellow"));
    connect(cracks_, &QCheckBox::toggled, this, [this](bool on) {
        layer_->setShowCracks(on);
        emit fieldMaskChanged(); // the next snapshots carry the cracks
        renderNow();
    });
    controls->addWidget(arrows_);
    controls->addWidget(cracks_);
    layout->addWidget(controls);

    notice_ = new QLabel(this);
    notice_->setObjectName("viewNotice");
    notice_->setWordWrap(true);
    notice_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    notice_->setStyleSheet("background: #fff3cd; color: #664d03; padding: 3px;");
    notice_->hide();
    layout->addWidget(notice_);

    view_ = new VtkView(this);
    view_->setObjectName("vtkView");
    layer_ = std::make_unique<AutomataLayer>(view_->renderer());
    handles_ = std::make_unique<SceneHandles>(view_->renderer());
    measure_ = std::make_unique<MeasureTool>(view_->renderer(), handles_.get());
    view_->setDragHandler(measure_.get());
    connect(handles_.get(), &SceneHandles::dragMoved, view_, qOverload<>(&QWidget::update));
    layout->addWidget(view_, 1);
    readout_ = new QLabel(this);
    readout_->setObjectName("hoverReadout");
    readout_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    readout_->setMinimumHeight(readout_->fontMetrics().height() + 4);
    // Its text never widens the panel: a long line is cut (the whole line is the tooltip).
    readout_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
    readout_->setMinimumWidth(0);
    layout->addWidget(readout_);

    connect(view_, &VtkView::aboutToRender, this, [this](int w, int h) {
        if (follow_) layer_->fitCamera(w, h);
        layer_->updateAnnotations(w, h);
        handles_->updateOverlay(view_->worldPerPixel());
        measure_->updateOverlay(view_->worldPerPixel());
    });
    connect(view_, &VtkView::cameraMoved, this, [this] { follow_ = false; });
    clock_.start();
    paceTimer_.setSingleShot(true);
    connect(&paceTimer_, &QTimer::timeout, this, &ViewPanel::renderNow);
    connect(view_, &VtkView::framePainted, this, [this](double seconds) {
        nextFrameAtMs_ = clock_.elapsed() + static_cast<qint64>(seconds * 1e3);
    });
    connect(view_, &VtkView::pointerMoved, this, &ViewPanel::hover);
    connect(view_, &VtkView::pointerLeft, this, [this] {
        pointerInside_ = false;
        readout_->clear();
    });
    unit_->setText(rangeUnit().label);
}

ViewPanel::~ViewPanel() {
    view_->setDragHandler(nullptr);
    measure_.reset();
    handles_.reset();
}

void ViewPanel::setCaption(const QString& caption) {
    layer_->setCaption(caption);
    view_->update();
}

void ViewPanel::resetRunRange() {
    runValid_ = true;
    runWhole_ = true;
    runRanged_ = false;
    runField_ = field_;
}

void ViewPanel::noteRunSnapshot(const Snapshot& s) {
    if (!runValid_ || runField_ != field_ || !s.hasField(field_)) return;
    for (float v : s.field(field_)) {
        if (!std::isfinite(v)) continue;
        if (!runRanged_) runMin_ = runMax_ = v;
        runRanged_ = true;
        runMin_ = std::min(runMin_, static_cast<double>(v));
        runMax_ = std::max(runMax_, static_cast<double>(v));
    }
}

std::optional<ColourRange> ViewPanel::runRange(bool wholeRun) const {
    if (!runValid_ || !runRanged_ || runField_ != field_ || !(runMax_ > runMin_) ||
        (wholeRun && !runWhole_))
        return std::nullopt;
    ColourRange r;
    r.automatic = false;
    r.min = runMin_;
    r.max = runMax_;
    return r;
}

void ViewPanel::setNotice(const QString& text) {
    notice_->setText(text);
    notice_->setVisible(!text.isEmpty());
}

QString ViewPanel::notice() const {
    return notice_->isHidden() ? QString() : notice_->text();
}

bool ViewPanel::chooseAvailableField() {
    if (!snapshot_ || snapshot_->isAvailable(field_) || !snapshot_->isAvailable(Field::Pressure))
        return false;
    setField(Field::Pressure);
    return true;
}

void ViewPanel::setField(Field f) {
    if (f == field_) return;
    field_ = f;
    const int index = fieldCombo_->findData(static_cast<int>(f));
    if (index != fieldCombo_->currentIndex()) fieldCombo_->setCurrentIndex(index);
    unit_->setText(rangeUnit().label);
    if (runValid_) { // the range over the run starts again for this field
        runField_ = f;
        runRanged_ = false;
        runWhole_ = false;
    }
    // A fixed range belongs to one field.
    min_->clear();
    max_->clear();
    autoRange_->setChecked(true);
    emit fieldChanged(f);
    rerender();
}

DisplayUnit ViewPanel::rangeUnit() const {
    // Stresses in GPa (the scale bar's unit for the waves of these scenes), the rest in SI.
    return QString(fieldInfo(field_).unit) == "Pa" ? DisplayUnit{1e-9, "GPa"}
                                                   : displayUnitFor(field_, 1.0);
}

ColourRange ViewPanel::range() const {
    ColourRange r;
    bool okMin = false, okMax = false;
    const double scale = rangeUnit().scale;
    const double lo = min_->text().toDouble(&okMin) / scale;
    const double hi = max_->text().toDouble(&okMax) / scale;
    // A fixed range needs two numbers, min < max; until then the range stays automatic.
    r.automatic = autoRange_->isChecked() || !okMin || !okMax || !(hi > lo);
    if (!r.automatic) {
        r.min = lo;
        r.max = hi;
    } else if (overRun_->isChecked()) {
        if (const auto run = runRange(false)) r = *run;
    }
    if (symmetric_->isChecked()) {
        double m = 0.0;
        if (!r.automatic) {
            m = std::max(std::abs(r.min), std::abs(r.max));
        } else if (snapshot_ && snapshot_->hasField(field_)) {
            for (float v : snapshot_->field(field_))
                if (std::isfinite(v)) m = std::max(m, static_cast<double>(std::abs(v)));
        }
        if (m > 0) {
            r.automatic = false;
            r.min = -m;
            r.max = m;
        }
    }
    return r;
}

FieldMask ViewPanel::fieldMask() const {
    return FieldMask::all().withCracks(cracks_->isChecked());
}

bool ViewPanel::arrowsShown() const {
    return arrows_->isChecked();
}
bool ViewPanel::cracksShown() const {
    return cracks_->isChecked();
}
void ViewPanel::setShowArrows(bool on) {
    arrows_->setChecked(on);
}
void ViewPanel::setShowCracks(bool on) {
    cracks_->setChecked(on);
}

void ViewPanel::showSnapshot(const Snapshot* s, bool now) {
    snapshot_ = s;
    if (!s) return;
    const qint64 wait = nextFrameAtMs_ - clock_.elapsed();
    if (wait <= 0 || now) {
        paceTimer_.stop();
        renderNow();
    } else if (!paceTimer_.isActive())
        paceTimer_.start(static_cast<int>(wait));
}

void ViewPanel::renderNow() {
    if (!snapshot_) return;
    layer_->setSnapshot(*snapshot_, field_, range());
    updateFieldList();
    if (pointerInside_) hover(pointerX_, pointerY_);
    view_->update(); // one paintGL, one Render, for this snapshot
}

void ViewPanel::rerender() {
    const bool bad = !autoRange_->isChecked() && range().automatic;
    for (QLineEdit* e : {min_, max_}) e->setStyleSheet(bad ? "border: 2px solid #d33;" : "");
    min_->setToolTip(
        bad ? tr("A fixed range needs two numbers, min < max (%1)").arg(rangeUnit().label)
            : QString());
    renderNow(); // the user's change is shown at once
}

void ViewPanel::clear() {
    paceTimer_.stop();
    snapshot_ = nullptr;
    Snapshot empty;
    layer_->setSnapshot(empty, field_, range());
    readout_->clear();
    fitToAutomata();
    view_->update();
}

void ViewPanel::fitToAutomata() {
    follow_ = true;
    view_->update();
}

// Fields the snapshot does not have for this scene are marked in the list (still selectable:
// they show as zeros, and the time label says so).
void ViewPanel::updateFieldList() {
    if (!snapshot_) return;
    for (int i = 0; i < fieldCombo_->count(); ++i) {
        const auto f = static_cast<Field>(fieldCombo_->itemData(i).toInt());
        const QString label = fieldInfo(f).label;
        const QString text = snapshot_->isAvailable(f) || !snapshot_->hasField(f)
                                 ? label
                                 : label + tr(" (not in this scene)");
        if (fieldCombo_->itemText(i) != text) fieldCombo_->setItemText(i, text);
    }
}

int ViewPanel::automatonAt(double x, double y) const {
    if (!snapshot_) return -1;
    const Snapshot& s = *snapshot_;
    int best = -1;
    double bestD2 = 0.0;
    for (std::size_t k = 0; k < s.automata(); ++k) {
        const double dx = s.x[k] - x, dy = s.y[k] - y, r = s.radius[k];
        const double d2 = dx * dx + dy * dy;
        if (d2 <= r * r && (best < 0 || d2 < bestD2)) {
            best = static_cast<int>(k);
            bestD2 = d2;
        }
    }
    return best;
}

QString ViewPanel::readout(int k) const {
    if (!snapshot_ || k < 0 || static_cast<std::size_t>(k) >= snapshot_->automata()) return {};
    const Snapshot& s = *snapshot_;
    QString text = tr("automaton %1: x = %2, y = %3")
                       .arg(k)
                       .arg(formatLength(s.x[static_cast<std::size_t>(k)]),
                            formatLength(s.y[static_cast<std::size_t>(k)]));
    for (std::size_t f = 0; f < kFieldCount; ++f) {
        const auto field = static_cast<Field>(f);
        if (!s.hasField(field) || !s.isAvailable(field)) continue;
        const double v = s.field(field)[static_cast<std::size_t>(k)];
        const auto& names = field == Field::Body ? s.bodyNames : s.materialNames;
        if ((field == Field::Body || field == Field::Material) && v >= 0 &&
            static_cast<std::size_t>(v) < names.size()) { // by name, as the legend says
            text += QString("   %1 %2")
                        .arg(fieldInfo(field).label,
                             QString::fromStdString(names[static_cast<std::size_t>(v)]));
            continue;
        }
        const DisplayUnit u = displayUnitFor(field, std::abs(v));
        text += QString("   %1 %2%3")
                    .arg(fieldInfo(field).label)
                    .arg(v * u.scale, 0, 'g', 4)
                    .arg(u.label.isEmpty() ? QString() : " " + u.label);
    }
    return text;
}

void ViewPanel::hover(double x, double y) {
    pointerInside_ = true;
    pointerX_ = x;
    pointerY_ = y;
    const int k = automatonAt(x, y);
    // Round-off about the origin reads as 0 (a pointer position is good to a pixel at most).
    const double pixel = view_->worldPerPixel();
    const auto tidy = [pixel](double v) { return std::abs(v) < 1e-3 * pixel ? 0.0 : v; };
    readout_->setText(k >= 0
                          ? readout(k)
                          : tr("x = %1, y = %2").arg(formatLength(tidy(x)), formatLength(tidy(y))));
    readout_->setToolTip(readout_->text());
}

QString ViewPanel::hoverText() const {
    return readout_->text();
}

} // namespace mca::ui

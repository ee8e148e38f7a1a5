// MaterialEditor: the material's fields, its reset, and the pressure-strain chart.
//
// The chart plots p = -f(eps) (GPa) against the compression -eps from 0 to 0.3, with f from
// core's VolumeResponse: linear K eps, and the shock adiabat K eps / (1 + b eps)^2 continued past
// its cap (solver.capped_tangent_ratio, default 30) as the solver does.
#include "MaterialEditor.hpp"

#include "ScenePanel.hpp"

#include "mca/SceneIO.hpp"
#include "mca/laws/VolumeResponse.hpp"

#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QCompleter>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QLineSeries>
#include <QPushButton>
#include <QSignalBlocker>
#include <QVBoxLayout>
#include <QValueAxis>

#include <cmath>

namespace mca::ui {

namespace {
constexpr double kMaxCompression = 0.3;
constexpr int kCurvePoints = 121;
} // namespace

MaterialEditor::MaterialEditor(SceneDocument* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
    auto* layout = new QVBoxLayout(this);
    auto* form = new QFormLayout;
    name_ = new QComboBox(this);
    name_->setObjectName("materialName");
    name_->setToolTip(tr("Material to edit: a preset or a material of the scene"));
    connect(name_, &QComboBox::activated, this, [this] {
        // Picking the scene's own material keeps following it; another one stops following.
        const Json field = doc_->value(materialFieldPath(*doc_));
        followScene_ = field.is_string() &&
                       QString::fromStdString(field.get<std::string>()) == name_->currentText();
        refresh();
    });
    form->addRow(tr("Material"), name_);
    for (const FieldSpec& spec : materialFieldSpecs()) {
        Row row;
        row.spec = spec;
        row.edit = new QLineEdit(this);
        letUndoReachTheDocument(row.edit);
        if (!spec.choices.isEmpty()) { // the allowed names complete as they are typed
            auto* completer = new QCompleter(spec.choices, row.edit);
            completer->setCompletionMode(QCompleter::UnfilteredPopupCompletion);
            row.edit->setCompleter(completer);
            row.edit->setPlaceholderText(spec.choices.join(", "));
        }
        row.edit->setObjectName("material." + spec.path);
        row.edit->setToolTip(spec.help);
        connect(row.edit, &QLineEdit::editingFinished, this, [this, key = spec.path] {
            if (refreshing_) return;
            for (const Row& r : rows_) {
                if (r.spec.path != key) continue;
                const Json v = parseFieldText(r.spec, r.edit->text());
                if (key == "scatter.distribution" && v.is_string()) {
                    // The width means another thing for each distribution (a half-width, a CV, a
                    // Weibull modulus): one it does not allow becomes that distribution's usual
                    // value, in the same edit, instead of a silently invalid field.
                    const QString dist = QString::fromStdString(v.get<std::string>());
                    double width = scatterWidth();
                    const bool weibull = dist == "weibull";
                    const bool ok =
                        weibull ? width >= 1.0 && width <= 200.0 : width >= 0.0 && width < 1.0;
                    if (!ok && dist != "none") width = weibull ? 10.0 : 0.1;
                    doc_->setValue(keyPath("scatter"),
                                   Json{{"distribution", dist.toStdString()}, {"width", width}},
                                   tr("Set %1 of %2").arg(r.spec.label, materialName()));
                    continue;
                }
                if (key.startsWith("scatter.") && !doc_->value(keyPath("scatter")).is_object()) {
                    // A scene's scatter object replaces the preset's as a whole: start it from the
                    // values shown, so that setting the width keeps the preset's distribution.
                    Json scatter = {{"distribution", scatterDistribution().toStdString()},
                                    {"width", scatterWidth()}};
                    scatter[key.mid(8).toStdString()] = v;
                    doc_->setValue(keyPath("scatter"), scatter,
                                   tr("Set %1 of %2").arg(r.spec.label, materialName()));
                    continue;
                }
                // An emptied field goes back to the preset's value (the override is removed).
                doc_->setValue(keyPath(key), v,
                               tr("Set %1 of %2").arg(r.spec.label, materialName()));
            }
        });
        row.error = addFieldRow(this, form, spec, row.edit, "error:material." + spec.path);
        rows_.push_back(row);
    }
    layout->addLayout(form);
    auto* reset = new QPushButton(tr("Reset to preset"), this);
    reset->setObjectName("materialReset");
    reset->setToolTip(tr("Remove the scene's changes to this material"));
    connect(reset, &QPushButton::clicked, this, [this] {
        if (materialPresets().count(materialName().toStdString()))
            doc_->setValue("materials." + materialName(), nullptr,
                           tr("Reset %1 to its preset").arg(materialName()));
    });
    layout->addWidget(reset);
    description_ = new QLabel(this);
    description_->setWordWrap(true);
    layout->addWidget(description_);

    chart_ = new QChart;
    chart_->setTitle(tr("Pressure against compression"));
    chart_->setMargins(QMargins(2, 2, 2, 2));
    linear_ = new QLineSeries;
    linear_->setName(tr("linear"));
    adiabat_ = new QLineSeries;
    adiabat_->setName(tr("shock adiabat"));
    chart_->addSeries(linear_);
    chart_->addSeries(adiabat_);
    axisX_ = new QValueAxis;
    axisX_->setTitleText(tr("compression -\u03b5"));
    axisX_->setRange(0.0, kMaxCompression);
    axisY_ = new QValueAxis;
    axisY_->setTitleText(tr("pressure (GPa)"));
    chart_->addAxis(axisX_, Qt::AlignBottom);
    chart_->addAxis(axisY_, Qt::AlignLeft);
    for (QLineSeries* s : {linear_, adiabat_}) {
        s->attachAxis(axisX_);
        s->attachAxis(axisY_);
    }
    auto* view = new QChartView(chart_, this);
    view->setObjectName("pressureStrainChart");
    view->setRenderHint(QPainter::Antialiasing);
    view->setMinimumHeight(220);
    layout->addWidget(view, 1);

    // The probability density of the strength multiplier xi.
    scatterChart_ = new QChart;
    scatterChart_->setTitle(tr("Strength scatter: density of xi"));
    scatterChart_->setMargins(QMargins(2, 2, 2, 2));
    scatterChart_->legend()->hide();
    density_ = new QLineSeries;
    scatterChart_->addSeries(density_);
    scatterX_ = new QValueAxis;
    scatterX_->setTitleText(tr("xi"));
    scatterX_->setRange(0.0, 2.0);
    scatterY_ = new QValueAxis;
    scatterY_->setTitleText(tr("density"));
    scatterChart_->addAxis(scatterX_, Qt::AlignBottom);
    scatterChart_->addAxis(scatterY_, Qt::AlignLeft);
    density_->attachAxis(scatterX_);
    density_->attachAxis(scatterY_);
    auto* scatterView = new QChartView(scatterChart_, this);
    scatterView->setObjectName("scatterChart");
    scatterView->setRenderHint(QPainter::Antialiasing);
    scatterView->setMinimumHeight(160);
    layout->addWidget(scatterView, 1);

    connect(doc_, &SceneDocument::changed, this, &MaterialEditor::refresh);
    refresh();
}

QString MaterialEditor::materialName() const {
    return name_->currentText();
}

QString MaterialEditor::keyPath(const QString& key) const {
    return "materials." + materialName() + "." + key;
}

double MaterialEditor::resolvedValue(const QString& key) const {
    const Json v = doc_->value(keyPath(key));
    if (v.is_number()) return v.get<double>();
    const auto& presets = materialPresets();
    const auto it = presets.find(materialName().toStdString());
    if (it == presets.end()) return std::nan("");
    const MaterialDesc& m = it->second;
    if (key == "density") return m.density;
    if (key == "c0") return m.c0;
    if (key == "b") return m.b;
    if (key == "shear_modulus") return m.shearModulus;
    if (key == "yield_stress") return m.yieldStress;
    if (key == "hardening_modulus") return m.hardeningModulus;
    if (key == "tensile_strength") return m.tensileStrength;
    if (key == "failure_strain") return m.failureStrain;
    if (key == "compressive_strength") return m.compressiveStrength;
    if (key == "scatter.width") return m.scatterWidth;
    return std::nan("");
}

QString MaterialEditor::scatterDistribution() const {
    const Json v = doc_->value(keyPath("scatter.distribution"));
    if (v.is_string()) return QString::fromStdString(v.get<std::string>());
    if (doc_->value(keyPath("scatter")).is_object()) return "none"; // replaced as a whole
    const auto& presets = materialPresets();
    const auto it = presets.find(materialName().toStdString());
    if (it == presets.end()) return "none";
    static const char* names[] = {"none", "uniform", "normal", "weibull"};
    return names[static_cast<int>(it->second.scatter)];
}

double MaterialEditor::scatterWidth() const {
    const Json v = doc_->value(keyPath("scatter.width"));
    if (v.is_number()) return v.get<double>();
    if (doc_->value(keyPath("scatter")).is_object()) return 0.1; // the format's default
    return resolvedValue("scatter.width");
}

void MaterialEditor::refresh() {
    refreshing_ = true;
    {
        const QSignalBlocker block(name_);
        const QString current = name_->currentText();
        QString wanted = current;
        const Json field = doc_->value(materialFieldPath(*doc_));
        if ((followScene_ || wanted.isEmpty()) && field.is_string())
            wanted = QString::fromStdString(field.get<std::string>());
        name_->clear();
        name_->addItems(materialNames(*doc_));
        int index = name_->findText(wanted);
        if (index < 0) index = 0;
        name_->setCurrentIndex(index);
    }
    for (Row& row : rows_) {
        const Json own = doc_->value(keyPath(row.spec.path));
        QString text;
        if (!own.is_null())
            text = fieldText(row.spec, own);
        else if (row.spec.path == "scatter.distribution")
            text = scatterDistribution();
        else if (row.spec.path == "scatter.width")
            text = fieldText(row.spec, Json(scatterWidth()));
        else if (const double v = resolvedValue(row.spec.path); std::isfinite(v))
            text = fieldText(row.spec, Json(v));
        if (parseFieldText(row.spec, row.edit->text()) != parseFieldText(row.spec, text))
            row.edit->setText(text);
        // Overridden values are bold: they are the scene's, not the preset's.
        QFont f = row.edit->font();
        f.setBold(!own.is_null());
        row.edit->setFont(f);
        FieldSpec full = row.spec;
        full.path = keyPath(row.spec.path);
        const QString message = displayMessage(full, doc_->fieldError(full.path));
        row.error->setText(message);
        row.error->setVisible(!message.isEmpty());
        markInvalid(row.edit, !message.isEmpty());
    }
    const auto& presets = materialPresets();
    const auto it = presets.find(materialName().toStdString());
    description_->setText(it != presets.end() ? QString::fromStdString(it->second.description)
                                              : tr("Defined by the scene."));
    refreshing_ = false;
    updateChart();
    updateScatterChart();
}

QList<QPointF> MaterialEditor::linearCurve() const {
    return linear_->points();
}
QList<QPointF> MaterialEditor::scatterDensity() const {
    return density_->points();
}

// docs/formulation.md 4.3's distributions of xi, as drawn by the scene builder: uniform on
// [1 - w, 1 + w], normal with mean 1 and standard deviation w, Weibull of modulus m = w scaled to
// mean 1 (lambda = 1 / Gamma(1 + 1/m)); none: every xi is 1 (drawn as a narrow spike).
void MaterialEditor::updateScatterChart() {
    const QString kind = scatterDistribution();
    const double w = scatterWidth();
    QList<QPointF> pts;
    constexpr int kPoints = 401;
    auto pdf = [&](double x) {
        if (kind == "uniform") return (w > 0 && std::abs(x - 1.0) <= w) ? 0.5 / w : 0.0;
        if (kind == "normal")
            return w > 0 ? std::exp(-0.5 * (x - 1.0) * (x - 1.0) / (w * w)) /
                               (w * std::sqrt(2.0 * M_PI))
                         : 0.0;
        if (kind == "weibull") {
            if (!(w >= 1.0) || x <= 0.0) return 0.0;
            const double lambda = 1.0 / std::tgamma(1.0 + 1.0 / w);
            const double z = x / lambda;
            return w / lambda * std::pow(z, w - 1.0) * std::exp(-std::pow(z, w));
        }
        return 0.0;
    };
    double top = 1.0;
    if (kind == "none" || !std::isfinite(w)) {
        pts = {{0.0, 0.0}, {0.995, 0.0}, {1.0, 1.0}, {1.005, 0.0}, {2.0, 0.0}};
    } else {
        for (int k = 0; k < kPoints; ++k) {
            const double x = 2.0 * k / (kPoints - 1);
            const double y = pdf(x);
            pts.append({x, std::isfinite(y) ? y : 0.0});
            top = std::max(top, pts.back().y());
        }
    }
    density_->replace(pts);
    scatterY_->setRange(0.0, top * 1.05);
}
QList<QPointF> MaterialEditor::adiabatCurve() const {
    return adiabat_->points();
}

void MaterialEditor::updateChart() {
    const double rho = resolvedValue("density"), c0 = resolvedValue("c0"), b = resolvedValue("b");
    QList<QPointF> lin, adi;
    if (std::isfinite(rho) && std::isfinite(c0) && std::isfinite(b) && rho > 0 && c0 > 0 &&
        b >= 0) {
        const Json ratioJson = doc_->value("solver.capped_tangent_ratio");
        const double ratio = ratioJson.is_number() ? ratioJson.get<double>() : 30.0;
        const double K = rho * c0 * c0;
        const VolumeResponse linear = VolumeResponse::linear(K);
        const VolumeResponse adiabat = VolumeResponse::shockAdiabat(K, b, ratio);
        for (int k = 0; k < kCurvePoints; ++k) {
            const double compression = kMaxCompression * k / (kCurvePoints - 1);
            lin.append({compression, -linear.stress(-compression) * 1e-9});
            adi.append({compression, -adiabat.stress(-compression) * 1e-9});
        }
    }
    linear_->replace(lin);
    adiabat_->replace(adi);
    double top = 1.0;
    for (const QPointF& p : lin + adi) top = std::max(top, p.y());
    axisY_->setRange(0.0, top * 1.05);
}

} // namespace mca::ui

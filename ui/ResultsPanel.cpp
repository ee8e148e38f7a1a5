// ResultsPanel: the rows of each scene kind, filled from the series (live) or the summary (final).
#include "ResultsPanel.hpp"

#include "AutomataLayer.hpp"

#include "mca/SceneKind.hpp"

#include <nlohmann/json.hpp>

#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>

namespace mca::ui {

namespace {

enum class Live { None, Last, Max, DropRatio };

struct RowSpec {
    const char* key; // summary.json's key; "a.b" for a nested one
    const char* label;
    const char* unit;   // display unit ("" dimensionless)
    double perSi;       // shown = SI * perSi
    const char* column; // the series column giving it live, or nullptr
    Live live;
    bool flag = false; // true/false, shown as yes/no
};

// Energies: the chain's are J (a 1 m^2 cross-section), the 2D scenes' J per metre of depth.
QList<RowSpec> energyRows(bool twoD) {
    const char* u = twoD ? "MJ/m" : "MJ";
    return {
        {"energy.kinetic", "Kinetic energy", u, 1e-6, "kinetic_energy_J", Live::Last},
        {"energy.elastic", "Elastic energy", u, 1e-6, "elastic_energy_J", Live::Last},
        {"dissipated", "Dissipated energy", u, 1e-6, "dissipated_energy_J", Live::Last},
        {"energy.boundary_work", "Work done by the boundary", u, 1e-6, "boundary_work_J",
         Live::Last},
        {"energy_balance_error", "Energy balance error", "%", 100.0, "energy_balance_error",
         Live::Last},
    };
}

QList<RowSpec> rowsFor(SceneType type) {
    QList<RowSpec> rows;
    switch (type) {
    case SceneType::Penetration:
        rows = {
            {"perforated", "Perforated", "", 1.0, nullptr, Live::None, true},
            {"residual_velocity", "Rod velocity", "m/s", 1.0, "rod_velocity_m_s", Live::Last},
            {"velocity_drop_ratio", "dU/U0", "", 1.0, "rod_velocity_m_s", Live::DropRatio},
            {"residual_length", "Rod length", "mm", 1e3, "rod_length_m", Live::Last},
            {"length_loss_ratio", "dl/l0", "", 1.0, "rod_length_m", Live::DropRatio},
            {"penetration_depth", "Penetration depth", "mm", 1e3, "penetration_depth_m",
             Live::Last},
            {"entry_lip_height", "Entry lip height", "mm", 1e3, nullptr, Live::None},
            {"exit_lip_height", "Exit lip height", "mm", 1e3, nullptr, Live::None},
            {"max_lateral_deflection", "Rod deflection (largest)", "mm", 1e3,
             "rod_lateral_deflection_m", Live::Max},
            {"broken_pairs", "Broken pairs", "", 1.0, "broken_pairs", Live::Last},
        };
        break;
    case SceneType::Chain:
        rows = {
            {"final_deformation", "Deformation", "%", 100.0, "deformation", Live::Last},
            {"first_plateau_stress", "First plateau stress", "MPa", 1e-6, nullptr, Live::None},
            {"wave_speed", "Wave speed", "m/s", 1.0, nullptr, Live::None},
            {"stair_period", "Stair period", "\u00b5s", 1e6, nullptr, Live::None},
        };
        break;
    case SceneType::Compression:
        rows = {
            {"driven_end_stress", "Driven-end stress", "MPa", 1e-6,
             "driven_end_compressive_stress_Pa", Live::Last},
            {"peak_driven_end_stress", "Peak driven-end stress", "MPa", 1e-6,
             "driven_end_compressive_stress_Pa", Live::Max},
            {"plastic_automata", "Plastic automata", "", 1.0, nullptr, Live::None},
        };
        break;
    case SceneType::PlateImpact:
        rows = {
            {"free_surface_velocity_peak", "Free-surface velocity (peak)", "m/s", 1.0,
             "free_surface_velocity_m_s", Live::Max},
            {"hel", "HEL (from the precursor)", "GPa", 1e-9, nullptr, Live::None},
            {"pullback_velocity", "Pull-back velocity", "m/s", 1.0, nullptr, Live::None},
            {"spall_strength", "Spall strength (pull-back)", "GPa", 1e-9, nullptr, Live::None},
            {"declared_spall_strength", "Spall strength (declared)", "GPa", 1e-9, nullptr,
             Live::None},
            {"spall_plane_depth", "Spall plane depth", "mm", 1e3, nullptr, Live::None},
            {"broken_pairs", "Broken pairs", "", 1.0, "broken_pairs", Live::Last},
        };
        break;
    default:
        break;
    }
    rows << energyRows(sceneKind(type).twoD);
    return rows;
}

const nlohmann::json* find(const nlohmann::json& s, const std::string& key) {
    const nlohmann::json* node = &s;
    std::size_t from = 0;
    for (;;) {
        const std::size_t dot = key.find('.', from);
        const std::string part = key.substr(from, dot == std::string::npos ? dot : dot - from);
        if (!node->is_object() || !node->contains(part)) return nullptr;
        node = &(*node)[part];
        if (dot == std::string::npos) return node;
        from = dot + 1;
    }
}

// The value of a row from the summary (null when it has none or it could not be measured).
std::optional<double> fromSummary(const nlohmann::json& s, const RowSpec& r) {
    if (std::string(r.key) == "dissipated") {
        const nlohmann::json* e = find(s, "energy");
        if (!e) return std::nullopt;
        double sum = 0.0;
        for (const char* k : {"viscous_dissipation", "plastic_dissipation", "fracture_dissipation",
                              "friction_dissipation", "edge_damping"})
            if (e->contains(k) && (*e)[k].is_number()) sum += (*e)[k].get<double>();
        return sum;
    }
    const nlohmann::json* v = find(s, r.key);
    if (!v) return std::nullopt;
    if (v->is_boolean()) return v->get<bool>() ? 1.0 : 0.0;
    if (v->is_number()) return v->get<double>();
    return std::nullopt;
}

std::optional<double> fromSeries(const SeriesHistory& h, const RowSpec& r) {
    if (!r.column || r.live == Live::None || h.rowCount() == 0) return std::nullopt;
    const int c = h.column(r.column);
    if (c < 0) return std::nullopt;
    const auto col = static_cast<std::size_t>(c);
    const double last = h.at(h.rowCount() - 1, col);
    switch (r.live) {
    case Live::Last:
        return last;
    case Live::Max: {
        double m = h.at(0, col);
        for (std::size_t k = 1; k < h.rowCount(); ++k) m = std::max(m, h.at(k, col));
        return m;
    }
    case Live::DropRatio: {
        const double first = h.at(0, col);
        if (!(std::abs(first) > 0)) return std::nullopt;
        return (first - last) / first;
    }
    default:
        return std::nullopt;
    }
}

QString format(const RowSpec& r, double v) {
    if (r.flag) return v != 0 ? QObject::tr("yes") : QObject::tr("no");
    if (!std::isfinite(v)) return QObject::tr("not measured");
    const double shown = v * r.perSi;
    const QString number = std::abs(shown) < 1e-12 ? QString("0") : QString::number(shown, 'g', 4);
    return QString(r.unit).isEmpty() ? number : number + " " + QString::fromUtf8(r.unit);
}

} // namespace

std::optional<Table1Row> seedTable1(const SceneDesc& s) {
    if (s.type != SceneType::Penetration || s.penetration.plates.size() != 1) return std::nullopt;
    const RodDesc& rod = s.penetration.rod;
    const bool sameRod = std::abs(rod.velocity - 1520.0) < 0.5 &&
                         std::abs(rod.length - 0.1) < 1e-6 && std::abs(rod.width - 0.01) < 1e-6 &&
                         std::abs(rod.obliquity) < 1e-9;
    if (!sameRod) return std::nullopt;
    static const Table1Row rows[] = {{15, 0.04, 0.20}, {20, 0.05, 0.21}, {25, 0.06, 0.23},
                                     {30, 0.08, 0.26}, {35, 0.10, 0.30}, {40, 0.12, 0.39}};
    const double mm = s.penetration.plates.front().thickness * 1e3;
    for (const Table1Row& r : rows)
        if (std::abs(mm - r.thicknessMm) < 1e-6) return r;
    return std::nullopt;
}

ResultsPanel::ResultsPanel(QWidget* parent) : QWidget(parent) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    table_ = new QTableWidget(0, 3, this);
    table_->setObjectName("resultsTable");
    table_->setHorizontalHeaderLabels({tr("Result"), tr("Value"), tr("Seed's Table 1")});
    table_->verticalHeader()->hide();
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    table_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::Stretch);
    table_->horizontalHeader()->setSectionResizeMode(1, QHeaderView::ResizeToContents);
    table_->horizontalHeader()->setSectionResizeMode(2, QHeaderView::ResizeToContents);
    table_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Ignored);
    table_->verticalHeader()->setDefaultSectionSize(table_->fontMetrics().height() + 6);
    layout->addWidget(table_, 1);
    note_ = new QLabel(this);
    note_->setObjectName("resultsNote");
    note_->setWordWrap(true);
    note_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    layout->addWidget(note_);
    clear();
}

void ResultsPanel::clear() {
    table_->setRowCount(0);
    builtFor_.clear();
    final_ = false;
    note_->setText(tr("No run yet: the results of a run appear here as it goes."));
}

void ResultsPanel::build(const SceneDesc& scene) {
    const auto rows = rowsFor(scene.type);
    table_->setRowCount(static_cast<int>(rows.size()));
    for (int k = 0; k < rows.size(); ++k) {
        auto* label = new QTableWidgetItem(tr(rows[k].label));
        label->setData(Qt::UserRole, QString(rows[k].key));
        table_->setItem(k, 0, label);
        table_->setItem(k, 1, new QTableWidgetItem);
        table_->setItem(k, 2, new QTableWidgetItem);
    }
    builtFor_ = toString(scene.type);
}

void ResultsPanel::showRun(const SceneDesc& scene, const SeriesHistory& h, const Snapshot* last) {
    if (builtFor_ != QString(toString(scene.type))) build(scene);
    const auto rows = rowsFor(scene.type);
    nlohmann::json summary;
    if (last && !last->summary.empty())
        summary = nlohmann::json::parse(last->summary, nullptr, false);
    final_ = summary.is_object();
    const auto seed = seedTable1(scene);
    for (int k = 0; k < rows.size(); ++k) {
        const RowSpec& r = rows[k];
        const auto v = final_ ? fromSummary(summary, r) : fromSeries(h, r);
        table_->item(k, 1)->setText(v        ? format(r, *v)
                                    : final_ ? tr("not measured")
                                             : QString("..."));
        QString seedValue;
        if (seed && std::string(r.key) == "velocity_drop_ratio")
            seedValue = QString::number(seed->velocityDrop, 'f', 2);
        if (seed && std::string(r.key) == "length_loss_ratio")
            seedValue = QString::number(seed->lengthLoss, 'f', 2);
        table_->item(k, 2)->setText(seedValue);
    }
    QString note = final_ ? tr("The run's results where it ended, t = %1 (as mca run's "
                               "summary.json gives them).")
                                .arg(last ? formatTime(last->time) : QString("?"))
                          : tr("While the run goes: the values now (\"...\": at the end).");
    if (seed)
        note += " " + tr("This is the seed's Table 1 setup at %1 mm: its MCA values stand beside "
                         "dU/U0 and dl/l0 (targets: within 0.02 and 0.04, as the mean of 5 seeds).")
                          .arg(seed->thicknessMm);
    note_->setText(note);
}

QString ResultsPanel::valueText(const QString& key) const {
    for (int k = 0; k < table_->rowCount(); ++k)
        if (table_->item(k, 0)->data(Qt::UserRole).toString() == key)
            return table_->item(k, 1)->text();
    return {};
}

QString ResultsPanel::seedText(const QString& key) const {
    for (int k = 0; k < table_->rowCount(); ++k)
        if (table_->item(k, 0)->data(Qt::UserRole).toString() == key)
            return table_->item(k, 2)->text();
    return {};
}

QStringList ResultsPanel::keys() const {
    QStringList out;
    for (int k = 0; k < table_->rowCount(); ++k)
        out << table_->item(k, 0)->data(Qt::UserRole).toString();
    return out;
}

} // namespace mca::ui

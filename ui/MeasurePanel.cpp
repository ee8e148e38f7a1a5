// MeasurePanel: the ruler's reading, the profile's sampling (a bucket grid over the automata),
// its chart and its CSV.
#include "MeasurePanel.hpp"

#include "AutomataLayer.hpp"
#include "FileDialogs.hpp"
#include "MeasureTool.hpp"
#include "ViewPanel.hpp"

#include <QChart>
#include <QChartView>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineSeries>
#include <QMessageBox>
#include <QPushButton>
#include <QSaveFile>
#include <QVBoxLayout>
#include <QValueAxis>

#include <cmath>
#include <limits>
#include <unordered_map>

namespace mca::ui {

std::vector<ProfilePoint> lineProfile(const Snapshot& s, Field f, QPointF a, QPointF b,
                                      int samples) {
    std::vector<ProfilePoint> out;
    const std::size_t n = s.automata();
    if (samples < 2 || n == 0 || !s.hasField(f)) return out;
    // Buckets of the largest disc's diameter: a point's automaton is in its bucket or a neighbour.
    double rMax = 0.0;
    for (std::size_t k = 0; k < n; ++k) rMax = std::max(rMax, static_cast<double>(s.radius[k]));
    const double cell = std::max(2.0 * rMax, 1e-9);
    auto key = [cell](double x, double y) {
        const auto i = static_cast<std::int64_t>(std::floor(x / cell));
        const auto j = static_cast<std::int64_t>(std::floor(y / cell));
        return (i << 32) ^ (j & 0xffffffff);
    };
    std::unordered_map<std::int64_t, std::vector<std::size_t>> buckets;
    for (std::size_t k = 0; k < n; ++k) buckets[key(s.x[k], s.y[k])].push_back(k);
    const double len = std::hypot(b.x() - a.x(), b.y() - a.y());
    const auto& values = s.field(f);
    for (int i = 0; i < samples; ++i) {
        const double t = static_cast<double>(i) / (samples - 1);
        const double x = a.x() + t * (b.x() - a.x()), y = a.y() + t * (b.y() - a.y());
        double best = std::numeric_limits<double>::infinity();
        double value = std::numeric_limits<double>::quiet_NaN();
        for (int di = -1; di <= 1; ++di)
            for (int dj = -1; dj <= 1; ++dj) {
                const auto it = buckets.find(key(x + di * cell, y + dj * cell));
                if (it == buckets.end()) continue;
                for (std::size_t k : it->second) {
                    const double dx = s.x[k] - x, dy = s.y[k] - y, r = s.radius[k];
                    const double d2 = dx * dx + dy * dy;
                    if (d2 <= r * r && d2 < best) {
                        best = d2;
                        value = values[k];
                    }
                }
            }
        out.push_back({t * len, x, y, value});
    }
    return out;
}

MeasurePanel::MeasurePanel(ViewPanel* view, QWidget* parent)
    : QWidget(parent), view_(view), tool_(view->measureTool()) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    auto* row = new QHBoxLayout;
    mode_ = new QPushButton(tr("Ruler and profile"), this);
    mode_->setObjectName("measureMode");
    mode_->setCheckable(true);
    mode_->setToolTip(tr("While on, a left drag in the view measures from where it starts to "
                         "where it ends, and plots the shown field along the line"));
    row->addWidget(mode_);
    export_ = new QPushButton(tr("Export profile (CSV)..."), this);
    export_->setObjectName("exportProfile");
    row->addWidget(export_);
    row->addStretch(1);
    layout->addLayout(row);
    text_ = new QLabel(this);
    text_->setObjectName("measureText");
    text_->setWordWrap(true);
    text_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    text_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    layout->addWidget(text_);
    chart_ = new QChart;
    chart_->setMargins(QMargins(2, 2, 2, 2));
    chart_->legend()->hide();
    series_ = new QLineSeries;
    chart_->addSeries(series_);
    x_ = new QValueAxis;
    x_->setTitleText(tr("Distance from A (mm)"));
    x_->setLabelFormat("%.4g");
    y_ = new QValueAxis;
    y_->setLabelFormat("%.4g");
    chart_->addAxis(x_, Qt::AlignBottom);
    chart_->addAxis(y_, Qt::AlignLeft);
    series_->attachAxis(x_);
    series_->attachAxis(y_);
    auto* chartView = new QChartView(chart_, this);
    chartView->setObjectName("profileChart");
    chartView->setRenderHint(QPainter::Antialiasing);
    chartView->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Ignored);
    layout->addWidget(chartView, 1);

    connect(mode_, &QPushButton::toggled, this, [this](bool on) {
        tool_->setActive(on);
        view_->view()->update();
        refresh();
    });
    connect(tool_, &MeasureTool::segmentChanged, this, [this] { refresh(); });
    connect(tool_, &MeasureTool::segmentMoved, this, [this] {
        refresh(true);
        view_->view()->update();
    });
    connect(view_, &ViewPanel::fieldChanged, this, [this] { refresh(); });
    connect(export_, &QPushButton::clicked, this, [this] {
        const QString path = askSaveFile(this, FileKind::Export, tr("Export the line profile"),
                                         tr("CSV files (*.csv)"), "csv");
        QString error;
        if (!path.isEmpty() && !exportCsv(path, &error))
            QMessageBox::warning(this, tr("Cannot export"), error);
    });
    since_.start();
    refresh();
}

void MeasurePanel::refresh(bool throttled) {
    if (throttled && since_.isValid() && since_.elapsed() < 300) return;
    since_.restart();
    profile_.clear();
    series_->clear();
    export_->setEnabled(false);
    if (!tool_->active() || !tool_->hasSegment()) {
        text_->setText(tool_->active() ? tr("Drag in the view from A to B.")
                                       : tr("Switch the ruler on, then drag in the view."));
        return;
    }
    const QPointF a = tool_->a(), b = tool_->b();
    const double dx = b.x() - a.x(), dy = b.y() - a.y();
    const double angle = std::atan2(dy, dx) * 180.0 / M_PI;
    QString text = tr("A (%1, %2) mm, B (%3, %4) mm: length %5 mm (dx %6, dy %7 mm), %8\u00b0")
                       .arg(a.x() * 1e3, 0, 'g', 4)
                       .arg(a.y() * 1e3, 0, 'g', 4)
                       .arg(b.x() * 1e3, 0, 'g', 4)
                       .arg(b.y() * 1e3, 0, 'g', 4)
                       .arg(tool_->length() * 1e3, 0, 'g', 4)
                       .arg(dx * 1e3, 0, 'g', 4)
                       .arg(dy * 1e3, 0, 'g', 4)
                       .arg(angle, 0, 'f', 1);
    const Snapshot* s = view_->snapshot();
    field_ = view_->field();
    if (s && tool_->length() > 0) profile_ = lineProfile(*s, field_, a, b, kSamples);
    double lo = 0, hi = 0, big = 0;
    bool any = false;
    for (const ProfilePoint& p : profile_)
        if (std::isfinite(p.value)) {
            if (!any) lo = hi = p.value;
            any = true;
            lo = std::min(lo, p.value);
            hi = std::max(hi, p.value);
            big = std::max(big, std::abs(p.value));
        }
    const DisplayUnit u = displayUnitFor(field_, big);
    scale_ = u.scale;
    unit_ = u.label;
    y_->setTitleText(unit_.isEmpty() ? QString(fieldInfo(field_).label)
                                     : QString("%1 (%2)").arg(fieldInfo(field_).label, unit_));
    QList<QPointF> points;
    for (const ProfilePoint& p : profile_)
        if (std::isfinite(p.value)) points.append({p.distance * 1e3, p.value * scale_});
    series_->replace(points);
    x_->setRange(0.0, std::max(tool_->length() * 1e3, 1e-9));
    const double pad = std::max((hi - lo) * 0.05, std::max(big * 1e-3, 1e-12));
    y_->setRange((lo - pad) * scale_, (hi + pad) * scale_);
    export_->setEnabled(any);
    if (!s)
        text += tr("; no snapshot shown");
    else if (!any)
        text += tr("; no automaton on the line");
    text_->setText(text);
}

QString MeasurePanel::text() const {
    return text_->text();
}

bool MeasurePanel::exportCsv(const QString& path, QString* error) const {
    if (profile_.empty()) {
        if (error) *error = tr("nothing to export: draw a line with the ruler first");
        return false;
    }
    const QString name = fieldInfo(field_).label;
    QString out = QString("Distance from A (mm),%1%2,x (mm),y (mm)\n")
                      .arg(name, unit_.isEmpty() ? QString() : " (" + unit_ + ")");
    for (const ProfilePoint& p : profile_)
        out +=
            QString("%1,%2,%3,%4\n")
                .arg(p.distance * 1e3, 0, 'g', 9)
                .arg(std::isfinite(p.value) ? QString::number(p.value * scale_, 'g', 9) : QString())
                .arg(p.x * 1e3, 0, 'g', 9)
                .arg(p.y * 1e3, 0, 'g', 9);
    QSaveFile f(path);
    const QByteArray bytes = out.toUtf8();
    if (!f.open(QIODevice::WriteOnly) || f.write(bytes) != bytes.size() || !f.commit()) {
        if (error) *error = QString("%1: cannot write: %2").arg(path, f.errorString());
        return false;
    }
    return true;
}

} // namespace mca::ui

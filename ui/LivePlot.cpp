// LivePlot: charts made from PlotSpecs and fed incrementally from the SeriesHistory.
#include "LivePlot.hpp"

#include <QChart>
#include <QChartView>
#include <QLineSeries>
#include <QSaveFile>
#include <QToolTip>
#include <QValueAxis>

#include <algorithm>
#include <cmath>

namespace mca::ui {

namespace {

// A chart view whose double click shows the whole run again (after a zoom).
class ChartView : public QChartView {
public:
    using QChartView::QChartView;
    QSize sizeHint() const override { return {640, 200}; }

protected:
    void mouseDoubleClickEvent(QMouseEvent* e) override {
        chart()->zoomReset();
        QChartView::mouseDoubleClickEvent(e);
    }
};

QString unitOf(const QString& axisTitle) {
    const auto open = axisTitle.lastIndexOf('('), close = axisTitle.lastIndexOf(')');
    return open >= 0 && close > open ? axisTitle.mid(open + 1, close - open - 1) : QString();
}

} // namespace

double niceStep(double span, int parts) {
    if (!(span > 0) || !std::isfinite(span)) return 1.0;
    const double raw = span / std::max(parts, 1);
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0})
        if (m * p >= raw) return m * p;
    return 10.0 * p;
}

LivePlot::LivePlot(QWidget* parent) : QTabWidget(parent) {
    setObjectName("livePlot");
    setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Preferred);
}

void LivePlot::setPlots(const QList<PlotSpec>& plots) {
    specs_ = plots;
    clear();
}

void LivePlot::clear() {
    while (count() > 0) {
        QWidget* w = widget(0);
        removeTab(0);
        delete w;
    }
    plots_.clear();
    rowsShown_ = 0;
    for (const PlotSpec& spec : specs_) {
        Plot p;
        p.spec = spec;
        p.chart = new QChart;
        p.chart->setMargins(QMargins(2, 2, 2, 2));
        p.x = new QValueAxis;
        p.x->setTitleText(spec.xLabel);
        p.x->setLabelFormat("%.4g");
        p.y = new QValueAxis;
        p.y->setTitleText(spec.yLabel);
        p.y->setLabelFormat("%.4g");
        for (QValueAxis* a : {p.x, p.y}) {
            a->setTickType(QValueAxis::TicksDynamic);
            a->setTickAnchor(0.0);
            a->setTickInterval(0.2); // of the default range [0, 1]
        }
        p.chart->addAxis(p.x, Qt::AlignBottom);
        p.chart->addAxis(p.y, Qt::AlignLeft);
        auto* view = new ChartView(p.chart);
        view->setObjectName("plot:" + spec.title);
        view->setRenderHint(QPainter::Antialiasing);
        view->setRubberBand(QChartView::RectangleRubberBand);
        view->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Ignored);
        view->setToolTip(tr("Drag to zoom in, right click to zoom out, double click for the "
                            "whole run"));
        addTab(view, spec.title);
        plots_.push_back(p);
    }
}

// Finds the plot's columns in the history, once it has them, and makes one curve per y column.
void LivePlot::bind(Plot& p, const SeriesHistory& h) {
    if (p.bound || h.columns.empty()) return;
    p.bound = true;
    p.xColumn = h.column(p.spec.xColumn.toStdString());
    for (qsizetype k = 0; k < p.spec.yColumns.size(); ++k) {
        const QString& y = p.spec.yColumns[k];
        const int c = h.column(y.toStdString());
        if (c < 0 || p.xColumn < 0) continue;
        auto* s = new QLineSeries;
        const QString name = k < p.spec.yNames.size() ? p.spec.yNames[k] : y;
        s->setName(name);
        p.chart->addSeries(s);
        s->attachAxis(p.x);
        s->attachAxis(p.y);
        const QString xUnit = unitOf(p.spec.xLabel), yUnit = unitOf(p.spec.yLabel);
        connect(s, &QLineSeries::hovered, this, [name, xUnit, yUnit](const QPointF& at, bool on) {
            if (!on) return QToolTip::hideText();
            QToolTip::showText(QCursor::pos(), QString("%1: %2 %3 at %4 %5")
                                                   .arg(name)
                                                   .arg(at.y(), 0, 'g', 4)
                                                   .arg(yUnit)
                                                   .arg(at.x(), 0, 'g', 4)
                                                   .arg(xUnit));
        });
        p.curves.push_back(s);
        p.points.push_back({});
        p.yColumns.push_back(c);
        p.names << name;
    }
    p.chart->legend()->setVisible(p.curves.size() > 1);
}

void LivePlot::update(const SeriesHistory& h) {
    const std::size_t rows = h.rowCount();
    if (rows < rowsShown_) clear(); // a new run's history
    if (rows == rowsShown_) return;
    for (Plot& p : plots_) {
        bind(p, h);
        if (p.curves.isEmpty()) continue;
        const double xs = p.spec.xPerSi, ys = p.spec.yPerSi;
        for (std::size_t r = rowsShown_; r < rows; ++r) {
            const double x = h.at(r, static_cast<std::size_t>(p.xColumn)) * xs;
            p.rows.push_back(x);
            for (qsizetype c = 0; c < p.curves.size(); ++c) {
                const double y = h.at(r, static_cast<std::size_t>(p.yColumns[c])) * ys;
                p.rows.push_back(y);
                if (!std::isfinite(x) || !std::isfinite(y)) continue;
                p.points[c].append({x, y});
                if (!p.ranged) {
                    p.xMin = p.xMax = x;
                    p.yMin = p.yMax = y;
                    p.ranged = true;
                }
                p.xMin = std::min(p.xMin, x);
                p.xMax = std::max(p.xMax, x);
                p.yMin = std::min(p.yMin, y);
                p.yMax = std::max(p.yMax, y);
            }
        }
        for (qsizetype c = 0; c < p.curves.size(); ++c) p.curves[c]->replace(p.points[c]);
        if (p.ranged && !p.chart->isZoomed()) fitAxes(p);
    }
    rowsShown_ = rows;
}

// x spans the data exactly; y gets 5 % room, but not across zero when the data stays on one side.
void LivePlot::fitAxes(Plot& p) {
    double x0 = p.xMin, x1 = p.xMax, y0 = p.yMin, y1 = p.yMax;
    if (x1 <= x0) x1 = x0 + std::max(std::abs(x0) * 1e-3, 1e-12);
    const double room = std::max((y1 - y0) * 0.05, std::max(std::abs(y1), std::abs(y0)) * 1e-3);
    const double pad = room > 0 ? room : 1e-12;
    y0 = p.yMin >= 0 ? std::max(0.0, y0 - pad) : y0 - pad;
    y1 = p.yMax <= 0 ? std::min(0.0, y1 + pad) : y1 + pad;
    // The tick interval never lets a range hold more than a few dozen ticks, even for a moment
    // (Qt lays out every tick: a tiny interval left from a first row with a wide range hangs it).
    auto apply = [](QValueAxis* a, double lo, double hi) {
        const double step = niceStep(hi - lo);
        a->setTickInterval(std::max(step, a->tickInterval()));
        a->setRange(lo, hi);
        a->setTickInterval(step);
    };
    apply(p.x, x0, x1);
    apply(p.y, y0, y1);
}

QList<QPointF> LivePlot::points(int plot, int curve) const {
    if (plot < 0 || plot >= plotCount()) return {};
    const Plot& p = plots_[static_cast<std::size_t>(plot)];
    if (curve < 0 || curve >= p.curves.size()) return {};
    return p.curves[curve]->points();
}

QStringList LivePlot::curveNames(int plot) const {
    if (plot < 0 || plot >= plotCount()) return {};
    return plots_[static_cast<std::size_t>(plot)].names;
}

QPointF LivePlot::xRange(int plot) const {
    if (plot < 0 || plot >= plotCount()) return {};
    const Plot& p = plots_[static_cast<std::size_t>(plot)];
    return {p.x->min(), p.x->max()};
}

QPointF LivePlot::yRange(int plot) const {
    if (plot < 0 || plot >= plotCount()) return {};
    const Plot& p = plots_[static_cast<std::size_t>(plot)];
    return {p.y->min(), p.y->max()};
}

QString LivePlot::xTitle(int plot) const {
    return plot >= 0 && plot < plotCount() ? plots_[static_cast<std::size_t>(plot)].x->titleText()
                                           : QString();
}

QString LivePlot::yTitle(int plot) const {
    return plot >= 0 && plot < plotCount() ? plots_[static_cast<std::size_t>(plot)].y->titleText()
                                           : QString();
}

bool LivePlot::exportPng(int plot, const QString& path, QString* error) const {
    plot = index(plot);
    auto* view = plot >= 0 && plot < count() ? qobject_cast<QChartView*>(widget(plot)) : nullptr;
    if (!view) {
        if (error) *error = tr("no plot to export");
        return false;
    }
    QImage image = view->grab().toImage();
    QSaveFile f(path);
    if (image.isNull() || !f.open(QIODevice::WriteOnly) || !image.save(&f, "PNG") || !f.commit()) {
        if (error) *error = QString("%1: cannot write: %2").arg(path, f.errorString());
        return false;
    }
    return true;
}

bool LivePlot::exportCsv(int plot, const QString& path, QString* error) const {
    plot = index(plot);
    if (plot < 0 || plot >= plotCount() ||
        plots_[static_cast<std::size_t>(plot)].curves.isEmpty()) {
        if (error) *error = tr("nothing to export: the plot has no data yet");
        return false;
    }
    const Plot& p = plots_[static_cast<std::size_t>(plot)];
    const QString yUnit = unitOf(p.spec.yLabel);
    QString text = p.spec.xLabel;
    for (const QString& n : p.names) text += "," + (yUnit.isEmpty() ? n : n + " (" + yUnit + ")");
    text += "\n";
    const std::size_t width = static_cast<std::size_t>(p.curves.size()) + 1;
    for (std::size_t r = 0; r + width <= p.rows.size(); r += width) {
        for (std::size_t c = 0; c < width; ++c) {
            if (c) text += ",";
            const double v = p.rows[r + c];
            if (std::isfinite(v)) text += QString::number(v, 'g', 9);
        }
        text += "\n";
    }
    QSaveFile f(path);
    const QByteArray bytes = text.toUtf8();
    if (!f.open(QIODevice::WriteOnly) || f.write(bytes) != bytes.size() || !f.commit()) {
        if (error) *error = QString("%1: cannot write: %2").arg(path, f.errorString());
        return false;
    }
    return true;
}

} // namespace mca::ui

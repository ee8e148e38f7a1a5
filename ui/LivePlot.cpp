// LivePlot: charts made from PlotSpecs and fed incrementally from the SeriesHistory.
#include "LivePlot.hpp"

#include <QChart>
#include <QChartView>
#include <QLineSeries>
#include <QValueAxis>

#include <algorithm>
#include <cmath>

namespace mca::ui {

LivePlot::LivePlot(QWidget* parent) : QTabWidget(parent) {
    setObjectName("livePlot");
    setMinimumHeight(200);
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
        p.chart->addAxis(p.x, Qt::AlignBottom);
        p.chart->addAxis(p.y, Qt::AlignLeft);
        auto* view = new QChartView(p.chart);
        view->setObjectName("plot:" + spec.title);
        view->setRenderHint(QPainter::Antialiasing);
        addTab(view, spec.title);
        plots_.push_back(p);
    }
}

// Finds the plot's columns in the history, once it has them, and makes one curve per y column.
void LivePlot::bind(Plot& p, const SeriesHistory& h) {
    if (p.bound || h.columns.empty()) return;
    p.bound = true;
    p.xColumn = h.column(p.spec.xColumn.toStdString());
    for (const QString& y : p.spec.yColumns) {
        const int c = h.column(y.toStdString());
        if (c < 0 || p.xColumn < 0) continue;
        auto* s = new QLineSeries;
        s->setName(y);
        p.chart->addSeries(s);
        s->attachAxis(p.x);
        s->attachAxis(p.y);
        p.curves.push_back(s);
        p.yColumns.push_back(c);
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
        for (qsizetype c = 0; c < p.curves.size(); ++c) {
            QList<QPointF> points;
            points.reserve(static_cast<qsizetype>(rows - rowsShown_));
            for (std::size_t r = rowsShown_; r < rows; ++r) {
                const double x = h.at(r, static_cast<std::size_t>(p.xColumn)) * xs;
                const double y = h.at(r, static_cast<std::size_t>(p.yColumns[c])) * ys;
                if (!std::isfinite(x) || !std::isfinite(y)) continue;
                points.append({x, y});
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
            p.curves[c]->append(points);
        }
        if (!p.ranged) continue;
        const double dx = std::max((p.xMax - p.xMin) * 0.02, 1e-12);
        const double dy = std::max((p.yMax - p.yMin) * 0.05, 1e-12);
        p.x->setRange(p.xMin - dx, p.xMax + dx);
        p.y->setRange(p.yMin - dy, p.yMax + dy);
        p.x->applyNiceNumbers(); // ticks at round values
        p.y->applyNiceNumbers();
    }
    rowsShown_ = rows;
}

QList<QPointF> LivePlot::points(int plot, int curve) const {
    if (plot < 0 || plot >= plotCount()) return {};
    const Plot& p = plots_[static_cast<std::size_t>(plot)];
    if (curve < 0 || curve >= p.curves.size()) return {};
    return p.curves[curve]->points();
}

} // namespace mca::ui

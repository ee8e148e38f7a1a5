// LivePlot: the run's time series drawn while it runs, one chart per PlotSpec of the scene type
// (for the chain: driven-end stress against deformation, and the energies against time).
//
// update() reads only the rows added to the SeriesHistory since the last call and hands each curve
// its points in one replace(): Qt 6.4's QXYSeries::append(list) redraws the whole line once per
// point it adds, which took seconds for the few thousand rows of a fast run's last snapshot (the
// window froze with its tool bar and plots behind the view). A plot whose columns the run does
// not have is left out.
//
// Axes span the data (time from 0; a quantity that never changes sign keeps its axis on its side
// of zero), with ticks at round values; curves carry human names (PlotSpec::yNames) and the axes
// their display units. A drag with the left button zooms into a rectangle, the right button zooms
// out, a double click shows the whole run again; the pointer over a curve shows its value. A plot
// exports as a PNG picture (as shown) and as CSV (every point, in the axes' units).
//
// The panel asks for little height (sizeHint): an empty or full chart never grows its dock.
//
// Object names: the tab widget "livePlot"; each chart view "plot:" + the plot's title.
#pragma once

#include "SceneTypes.hpp"

#include "mca/Snapshot.hpp"

#include <QTabWidget>

#include <vector>

class QChart;
class QLineSeries;
class QValueAxis;

namespace mca::ui {

class LivePlot : public QTabWidget {
    Q_OBJECT

public:
    explicit LivePlot(QWidget* parent = nullptr);

    // The plots to draw from now on; clears what was drawn.
    void setPlots(const QList<PlotSpec>& plots);
    void clear();
    void update(const SeriesHistory& history);

    int plotCount() const { return static_cast<int>(plots_.size()); }
    QList<QPointF> points(int plot, int curve) const;
    QStringList curveNames(int plot) const;
    // The axes' ranges and titles (display units).
    QPointF xRange(int plot) const;
    QPointF yRange(int plot) const;
    QString xTitle(int plot) const;
    QString yTitle(int plot) const;
    // Rows shown so far (0 before the run's first).
    std::size_t rowsShown() const { return rowsShown_; }

    // Plot `plot` (-1: the tab shown) as a PNG of the chart as shown, or as CSV: a header of the x
    // axis' title and each curve's name with its unit, then one row per sample (display units;
    // an empty cell where a value is not finite). Atomic (QSaveFile); no question asked.
    bool exportPng(int plot, const QString& path, QString* error = nullptr) const;
    bool exportCsv(int plot, const QString& path, QString* error = nullptr) const;

    QSize sizeHint() const override { return {640, 220}; }
    QSize minimumSizeHint() const override { return {240, 150}; }

private:
    struct Plot {
        PlotSpec spec;
        QChart* chart = nullptr;
        QValueAxis* x = nullptr;
        QValueAxis* y = nullptr;
        QList<QLineSeries*> curves;
        QList<QList<QPointF>> points; // each curve's, handed over whole (replace)
        QList<int> yColumns;          // history column of each curve
        QStringList names;            // each curve's name
        int xColumn = -1;
        double xMin = 0, xMax = 0, yMin = 0, yMax = 0;
        bool bound = false;       // columns looked up in the history
        bool ranged = false;      // the min/max above hold a point
        std::vector<double> rows; // x, then each curve's y, per row shown (display units)
    };
    void bind(Plot& p, const SeriesHistory& h);
    void fitAxes(Plot& p);
    int index(int plot) const { return plot < 0 ? currentIndex() : plot; }

    QList<PlotSpec> specs_;
    std::vector<Plot> plots_;
    std::size_t rowsShown_ = 0;
};

// A step of 1, 2 or 5 times a power of ten that cuts `span` into about `parts` intervals.
double niceStep(double span, int parts = 5);

} // namespace mca::ui

// LivePlot: the run's time series drawn while it runs, one chart per PlotSpec of the scene type
// (for the chain: driven-end stress against deformation, and the energies against time).
//
// update() appends only the rows added to the SeriesHistory since the last call, so a frame costs
// what is new, not the whole run. A plot whose columns the run does not have is left out.
//
// Object names: the tab widget "livePlot"; each chart view "plot:" + the plot's title.
#pragma once

#include "SceneTypes.hpp"

#include "mca/Snapshot.hpp"

#include <QTabWidget>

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

private:
    struct Plot {
        PlotSpec spec;
        QChart* chart = nullptr;
        QValueAxis* x = nullptr;
        QValueAxis* y = nullptr;
        QList<QLineSeries*> curves;
        QList<int> yColumns; // history column of each curve
        int xColumn = -1;
        double xMin = 0, xMax = 0, yMin = 0, yMax = 0;
        bool bound = false;  // columns looked up in the history
        bool ranged = false; // the min/max above hold a point
    };
    void bind(Plot& p, const SeriesHistory& h);

    QList<PlotSpec> specs_;
    std::vector<Plot> plots_;
    std::size_t rowsShown_ = 0;
};

} // namespace mca::ui

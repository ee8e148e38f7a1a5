// Plot: a study's charts as PNG without Qt or a plotting program: a small RGB rasteriser (lines,
// markers, error bars, a built-in 5x7 pixel font for the axes' numbers and labels) and a PNG
// encoder on zlib (already a dependency of HDF5; zlib1g-dev is in packaging/debian-packages.txt).
// Chosen over gnuplot or matplotlib so that `mca study` on a bare Debian needs nothing at run time.
#pragma once

#include <string>
#include <vector>

namespace mca::study {

struct Series {
    std::string label;
    std::vector<double> x, y, err; // err empty: no error bars
    bool line = false;             // a polyline (a fit) rather than markers
};

struct Chart {
    std::string title, xLabel, yLabel;
    std::vector<Series> series;
    std::vector<double> vlines; // vertical marks (e.g. the ballistic limit)
};

// Writes the chart as a PNG of width x height pixels; false if the file cannot be written.
bool writeChartPng(const Chart& chart, const std::string& file, int width = 800, int height = 560);

} // namespace mca::study

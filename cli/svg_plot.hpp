// Minimal SVG line plots for `avis bench`: one polyline with markers per series, log or linear
// axes with decade / even ticks, a legend. No dependencies; the output is a standalone .svg.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace avis::cli {

struct PlotSeries {
    std::string name;
    std::vector<std::pair<double, double>> points;  // (x, y); sorted by x when drawn
    bool line = true;                               // false: markers only (a scatter plot)
};

struct PlotAxes {
    std::string title, xlabel, ylabel;
    bool logx = true, logy = true;  // points with a non-positive coordinate on a log axis are skipped
};

std::string svg_plot(const PlotAxes& axes, const std::vector<PlotSeries>& series);

}  // namespace avis::cli

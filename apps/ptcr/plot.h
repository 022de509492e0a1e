#pragma once
// Log-log line plots drawn into an RGB float buffer (written as PNG by renderer/image_io):
// decade grid lines with labels, one polyline with point markers per series, a legend.
#include <optional>
#include <string>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/math.h"

namespace ptcr::cli {

struct PlotSeries {
    std::string name;
    std::vector<double> x, y;  ///< positive values (others are skipped)
};

struct PlotSpec {
    std::string title, x_label, y_label;
    int width = 720, height = 480;
    std::vector<PlotSeries> series;
};

/// Draws and writes the plot to `png_path`; returns an error message on failure.
Failure write_loglog_plot(const PlotSpec& spec, const std::string& png_path);

}  // namespace ptcr::cli

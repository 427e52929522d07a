// Minimal SVG line plots for the host tools: one or more panels stacked vertically, each with
// its own y axis, several labelled series, a shared x axis, ticks and a legend. No dependency.
#pragma once

#include <string>
#include <vector>

namespace leeway::loop {

/// One line in a panel.
struct Series {
  std::string label;
  std::vector<double> x, y;
  std::string color = "#1f77b4";
  bool dashed = false;
};

/// One panel: a y axis with its series.
struct Panel {
  std::string y_label;
  std::vector<Series> series;
};

/// A figure of stacked panels sharing the x axis; `equal_axes` draws an x-y map (one panel,
/// same scale on both axes, for routes and tracks).
struct Figure {
  std::string title;
  std::string x_label;
  std::vector<Panel> panels;
  bool equal_axes = false;
  int width = 900;
  int panel_height = 260;
};

/// Writes the figure as a standalone SVG file; throws std::runtime_error if it cannot.
void write_svg(const std::string& path, const Figure& fig);

}  // namespace leeway::loop

// Minimal SVG line plots for the host tools: panels in a grid (one column by default), each
// with its own y axis and title, several labelled series, a shared x axis, ticks and a
// legend. No dependency.
// - A non-finite x or y breaks a series' line: nothing is drawn across excluded samples.
// - Decimation: each piece of a line keeps at most two points per pixel column (the lowest
//   and the highest sample of the column, in time order), so a file's size is bounded by
//   the panel width, not by the number of samples; coordinates are rounded to 0.1 px.
// - A panel with a fixed y range clips what lies outside it (its title should say so).
#pragma once

#include <string>
#include <vector>

namespace leeway::loop {

/// One line in a panel.
struct Series {
  std::string label;
  std::vector<double> x, y;
  std::string color = "#0072B2";
  bool dashed = false;
  double width = 1.3;  ///< stroke width [px]
};

/// One panel: a y axis with its series.
struct Panel {
  std::string title;    ///< drawn above the panel (empty: none)
  std::string y_label;
  std::vector<Series> series;
  bool fixed_range = false;  ///< use [y_lo, y_hi] instead of the data's range; clip outside
  double y_lo = 0, y_hi = 1;
};

/// An x interval shaded in every panel, behind the series (`label`: its tooltip).
struct Shade {
  double from = 0, to = 0;
  std::string label;
};

/// A figure of panels in a grid sharing the x range; `equal_axes` draws an x-y map (one
/// panel, same scale on both axes, for routes and tracks).
struct Figure {
  std::string title;
  std::string x_label;
  std::vector<Panel> panels;
  bool equal_axes = false;
  int columns = 1;         ///< panels per row, filled row by row
  int width = 900;         ///< plot area width of one panel plus margins [px]
  int panel_height = 260;  ///< [px]
  bool legend = true;      ///< a legend column right of each panel
  std::vector<Shade> shades;  ///< drawn as <rect class='shade'> with a <title>
};

/// Writes the figure as a standalone SVG file; throws std::runtime_error if it cannot.
void write_svg(const std::string& path, const Figure& fig);

/// The points of one line piece as drawn: x, y in pixels after decimation (at most two per
/// pixel column). Exposed for the tests.
struct PixelPoint {
  double x, y;
};
std::vector<PixelPoint> decimate(const std::vector<PixelPoint>& piece);

}  // namespace leeway::loop

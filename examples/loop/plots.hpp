// The plots of the closed-loop tools: one colour per wind source, the same in every file
// (Okabe-Ito's colour-blind-safe palette plus a grey), and the figures fixed_wing_loop
// writes for one scenario, guidance law and seed:
// - route: the planned survey and one flown track (the map; differences between wind sources
//   are metres on a kilometre, so they are shown by the two figures below);
// - cross-track: one panel per wind source, the true cross-track error on the scored samples
//   only (the line breaks over the turn-arounds and the settle time), one shared y range;
// - wind: the true wind (north and east), then one panel per wind source with the size of its
//   horizontal error against the truth, |estimate - true wind|, one shared y range.
// A shared range (symmetric about 0 for signed errors, from 0 for sizes) is 1.5 x the median
// over the panels of their 99th percentile of |value|,
// rounded up to 1, 2 or 5 x 10^k; a panel whose values go beyond it is clipped and says so.
#pragma once

#include <string>
#include <vector>

#include "runner.hpp"
#include "scenario.hpp"
#include "svg.hpp"

namespace leeway::loop {

/// The colour of a wind source in every plot (indexed by the WindSource enum).
const char* wind_source_color(WindSource w);
/// The colour of the truth (the true wind, the planned route).
constexpr const char* kTruthColor = "#000000";

/// One flown run to plot.
struct PlotRun {
  WindSource wind;
  const std::vector<LogRow>* log;
};

Figure route_figure(const Scenario& sc, GuidanceLaw g, std::uint64_t seed, const PlotRun& run);
Figure cross_track_figure(const Scenario& sc, GuidanceLaw g, std::uint64_t seed, const std::vector<PlotRun>& runs);
Figure wind_figure(const Scenario& sc, GuidanceLaw g, std::uint64_t seed, const std::vector<PlotRun>& runs);

/// The shared range rule above, for per-panel samples (NaN ignored).
double shared_range(const std::vector<std::vector<double>>& panels);

}  // namespace leeway::loop

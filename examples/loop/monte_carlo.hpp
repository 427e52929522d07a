// Monte Carlo over seeds on all cores: runs many closed-loop flights and reduces them to means
// with 95% confidence intervals (normal approximation, mean +- 1.96 s / sqrt(n)).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "runner.hpp"

namespace leeway::loop {

/// Mean and half-width of its 95% confidence interval.
struct Estimate {
  double mean = 0, ci95 = 0;
  std::size_t n = 0;
};

/// Estimate of a list of per-run values.
Estimate estimate(const std::vector<double>& v);

/// The reduced results of one configuration over many seeds.
struct CellResult {
  RunConfig config;  ///< seed = the first seed
  Estimate deviation_true;  ///< mean |cross-track| on the legs against the true position [m]
  Estimate deviation_own;   ///< the same against the autopilot's own position [m]
  Estimate altitude_rms;    ///< [m]
  Estimate wind_rms;        ///< [m/s]
  int runs = 0;
  int unfinished = 0;       ///< runs that hit the time cap
  int non_finite = 0;       ///< runs with a non-finite value (must be 0)
  int rejections = 0;       ///< autopilot steps rejected, summed (must be 0)
  std::vector<RunResult> per_run;  ///< in seed order
  std::vector<std::vector<LogRow>> logs;  ///< the 10 Hz logs of the first `logged_seeds` seeds
};

/// Runs every config for seeds first_seed .. first_seed + seeds - 1 on `threads` threads
/// (0: all cores). `progress` (optional) is called after each run with (done, total), one
/// call at a time. The runs of the first `logged_seeds` seeds of each config also keep their
/// log (CellResult::logs); a logged run scores exactly as an unlogged one.
std::vector<CellResult> run_cells(const std::vector<RunConfig>& configs, int seeds, std::uint64_t first_seed,
                                  unsigned threads = 0,
                                  const std::function<void(std::size_t, std::size_t)>& progress = {},
                                  int logged_seeds = 0);

}  // namespace leeway::loop

// Faults in closed loop: named sensor faults and a gust placed on a survey line of
// a scenario (gentle by default) after the estimators have settled, each flown beside its
// fault-free twin (same seed, identical up to the onset), and scored: the largest deviation
// from the route during and after the fault, whether and how soon the estimators reported a
// problem through their Status (Autopilot::diagnostics()), and the time to recover.
// Definitions (docs/faults.md):
// - onset: 20 s after the aircraft enters the fourth survey line (mission segment 9) in the
//   twin; every fault here lasts at most 30 s, so it starts and clears on that line;
// - "during": max |true cross-track| over [onset, clear]; "after": max over the leg samples
//   (survey lines past their settle time) in (clear, clear + 60 s];
// - flagged: AutopilotDiagnostics::sensor_problem(1 s) true without a break for at least
//   1 s, in a stretch that starts in [onset, clear + 10 s]; latency: its start - onset;
//   a false flag: such a stretch starting before the onset;
// - pre-fault deviation: RMS of the true cross-track over the leg samples in [30 s, onset);
//   recovered: the first time t >= clear at which the last 5 s are all leg samples and their
//   RMS true cross-track is within 1.2x the pre-fault deviation; recovery time: t - clear.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "runner.hpp"

namespace leeway::loop {

/// One named fault.
struct FaultSpec {
  std::string name;
  std::string description;
  double duration = 0;  ///< from onset to clearance [s]
};

/// The faults of the table, in table order.
const std::vector<FaultSpec>& fault_specs();

/// Adds fault `name` at `onset` [s] to a scenario; returns the clearance time. Throws
/// std::invalid_argument naming an unknown fault.
double apply_fault(Scenario& sc, const std::string& name, double onset);

/// What one faulted run measured (NaN where a quantity does not exist, e.g. no flag).
struct FaultRunResult {
  std::string fault;
  std::uint64_t seed = 0;
  double onset = 0, clear = 0;
  double pre_fault_rms = 0;       ///< [m]
  double max_during = 0;          ///< [m]
  double max_after = 0;           ///< [m]
  double nominal_max_during = 0;  ///< the twin, same windows [m]
  double nominal_max_after = 0;   ///< [m]
  bool flagged = false;
  double flag_latency = 0;        ///< [s]
  bool false_flag = false;        ///< a problem reported before the onset
  bool recovered = false;
  double recovery_time = 0;       ///< [s]
  bool all_finite = true;
  int rejections = 0;             ///< autopilot steps rejected (must be 0)
};

/// One configuration flown through every fault of `faults` (empty: all), for one seed.
/// cfg.scenario names the base scenario.
std::vector<FaultRunResult> run_faults(const RunConfig& cfg, const std::vector<std::string>& faults = {});

/// The reduced results of one (fault, guidance, wind source) cell over seeds.
struct FaultCell {
  std::string fault;
  GuidanceLaw guidance = GuidanceLaw::npfg;
  WindSource wind = WindSource::wind_ekf;
  std::vector<FaultRunResult> runs;  ///< in seed order
  double median_during = 0, worst_during = 0, median_nominal_during = 0;
  double median_after = 0, worst_after = 0, median_nominal_after = 0;
  int flagged = 0;
  double median_latency = 0, worst_latency = 0;  ///< over the flagged runs (NaN if none)
  int false_flags = 0;
  int recovered = 0;
  double median_recovery = 0, worst_recovery = 0;  ///< over the recovered runs (NaN if none)
  int non_finite = 0, rejections = 0;
};

/// Every law x source x fault for seeds first_seed .. first_seed + seeds - 1, on `threads`
/// threads (0: all cores); cells in the order law, source, fault. `progress` (optional) is
/// called after each (law, source, seed) job with (done, total), one call at a time.
std::vector<FaultCell> run_fault_cells(const std::string& scenario, const std::vector<GuidanceLaw>& laws,
                                       const std::vector<WindSource>& sources, const std::vector<std::string>& faults,
                                       int seeds, std::uint64_t first_seed, unsigned threads = 0,
                                       const std::function<void(std::size_t, std::size_t)>& progress = {});

/// Median of a list (NaN if empty).
double median(std::vector<double> v);

}  // namespace leeway::loop

// The closed loop: the plant (aircraft, wind, sensors at their rates, 50 Hz) flown by the
// autopilot step (10 Hz) with one guidance law and one wind source, for a scenario and a seed;
// scored on the straight survey lines, on the capture of each line after a turn-around and on
// the whole route. Same seed, same numbers, bit for bit.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "capture.hpp"
#include "leeway/autopilot/autopilot.hpp"
#include "scenario.hpp"

namespace leeway::loop {

/// The baseline of the paper's claim: what stock PX4 flies, the EKF2-like wind NPFG receives
/// from the `wind` topic (px4_ekf2, a reduced filter: there are no EKF2 reference outputs here),
/// on the same guidance law. The airspeed selector's estimator (wind_ekf) is a second PX4 row.
constexpr WindSource kBaselineWindSource = WindSource::px4_ekf2;

using LoopAutopilot = Autopilot<double, kMaxSegments>;

/// One run to make.
struct RunConfig {
  std::string scenario = "gentle";
  GuidanceLaw guidance = GuidanceLaw::vector_field;
  WindSource wind = WindSource::triangle;
  std::uint64_t seed = 1;
  /// Optional change to the autopilot's parameters after the scenario has set them (studies,
  /// tests); empty for the benchmark, which flies every configuration with the same gains.
  std::function<void(LoopAutopilot::Params&)> adjust{};
  /// Optional look at the autopilot and the plant after each accepted autopilot step (studies,
  /// tests: estimator states against the truth); empty for the benchmark.
  std::function<void(const LoopAutopilot&, const SimPlant&)> observe{};
};

/// Statistics of one error signal.
struct ErrorStats {
  double mean_abs = 0, rms = 0, p95 = 0, max = 0;
  std::size_t samples = 0;
};

/// What a run measured, sampled at 10 Hz, each against the true position ("true": the physical
/// deviation) and against the autopilot's own position ("own": what a flight log shows).
/// - Leg metrics: survey lines only, excluding the scenario's settle time after each switch.
/// - Capture (capture.hpp, CaptureRule's defaults): every survey line entered from a
///   turn-around (the first line, entered from the start, is not one), from its switch to the
///   next switch or the end of the run.
/// - Route: every segment, lines and turn-arounds, from the moment the true position passes
///   the first line's start (its along-track distance reaches 0) to the end of the mission.
/// The last sample (the one that finishes the mission) is in none of them.
struct RunResult {
  ErrorStats cross_track_true;  ///< against the TRUE position: the physical deviation
  ErrorStats cross_track_own;   ///< against the autopilot's own position: what a flight log shows
  ErrorStats altitude;          ///< true altitude - mission altitude, whole flight after 30 s
  ErrorStats wind_error;        ///< |published - true wind| (horizontal, gusts included), whole flight after 30 s
  double distance = 0;          ///< flown over ground [m]
  double time = 0;              ///< flight time [s]
  bool finished = false;        ///< the mission was completed within the time cap
  bool all_finite = true;       ///< no non-finite value anywhere in the run
  int autopilot_rejections = 0; ///< steps the autopilot rejected (must be 0)
  std::vector<LineCapture> captures_own, captures_true;  ///< per line, in flight order
  CaptureSummary capture_own, capture_true;              ///< reduced over the lines
  ErrorStats route_own, route_true;                      ///< |cross-track| over the whole route
};

/// One sample of a run log (10 Hz).
struct LogRow {
  double t, north, east, alt, own_north, own_east, xtrack_true, xtrack_own, roll_cmd, airspeed_cmd;
  double wind_n, wind_e, wind_d, true_wind_n, true_wind_e, true_wind_d;
  int segment, imaging;
  int on_leg;                           ///< 1: a sample of the leg metrics (a survey line, past the settle time)
  LoopAutopilot::Diagnostics diag;      ///< what the estimators said in this step
  /// What the autopilot read in this step, at readings.time_us (t is the end of the step, one
  /// autopilot period later): its attitude, rates, GNSS fix, airspeed and barometer.
  LoopAutopilot::Readings readings;
  Vector2<double> wind_variance;        ///< the published wind's variance (north, east) [m^2/s^2]
  Vector2<double> velocity;             ///< the autopilot's own ground velocity (north, east) [m/s]
  double course_cmd;                    ///< the course the guidance law commands [rad]
};

/// A run as the closed-loop tables fly it (bench_closed_loop, fixed_wing_loop): `wind_ekf` is
/// the airspeed selector's estimator as PX4 v1.14 ships it (WindEkf::Params::px4_v114(): its
/// defaults and once-a-second process noise), a second PX4 row beside px4_ekf2; every other
/// source, and tracker_warm's warm start, with the library's own defaults.
RunConfig table_config(const std::string& scenario, GuidanceLaw guidance, WindSource wind, std::uint64_t seed);

/// The autopilot's inputs from the sensor readings of one step (`taken`: fresh since the last
/// step) and the plant's true wind and clock; with oracle_calibrated the readings without the
/// scenario's air-data calibration errors (sim::Sensors::without_calibration_errors).
LoopAutopilot::Readings autopilot_readings(const Scenario& sc, WindSource wind, const SimPlant& plant,
                                           const sim::SensorReadings<double>& taken);

/// Runs one flight of the named scenario; `log` (optional) receives a row per autopilot step.
RunResult run(const RunConfig& cfg, std::vector<LogRow>* log = nullptr);
/// Runs one flight of a scenario built (or modified) by the caller; cfg.scenario is ignored.
RunResult run(const Scenario& sc, const RunConfig& cfg, std::vector<LogRow>* log = nullptr);

/// Parses "l1", "vector_field"/"vf" ...; throws std::invalid_argument naming the value.
GuidanceLaw parse_guidance(const std::string& s);
/// Parses a wind source name; throws std::invalid_argument naming the value.
WindSource parse_wind_source(const std::string& s);
/// All guidance laws and all wind sources, in table order.
const std::vector<GuidanceLaw>& all_guidance_laws();
const std::vector<WindSource>& all_wind_sources();
/// The name of a wind source as the tables show it: the CLI name, with what PX4 module it
/// stands for where it stands for one ("px4_ekf2 (stock PX4, EKF2-like)", "wind_ekf (PX4
/// airspeed selector's WindEstimator)").
std::string wind_source_label(WindSource w);

}  // namespace leeway::loop

// A real flight as the replay tools use it, and the mappings that read one: `alfa` (the ALFA
// dataset's merged 5 Hz CSVs, ../shared/data/alfa/README.md), `px4` (the per-topic CSVs that
// PX4's ulog2csv writes) and `ulog` (a PX4 .ulg read natively, ulog.hpp): the last two are one
// topic mapping, resampled here onto a 5 Hz grid.
//
// Real logs have holes: a topic that starts late or ends early leaves empty cells, PX4 writes
// `nan` for an invalid airspeed. A missing or non-finite cell is a missing sample of that
// signal at that time, never a reason to reject the file: it takes the latest valid sample of
// the signal if that is at most `max_sample_age_s` old, else it stays NaN and every estimator
// skips the update that needs it (docs/replay.md). Time must increase from row to row; a gap
// longer than `max_gap_s` between rows with the score's inputs ends a scoring segment.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace leeway::loop {

/// Default age limit of a sample standing in for a missing one [s].
constexpr double kMaxSampleAge = 1.0;
/// Default gap between rows with the score's inputs that ends a scoring segment [s].
constexpr double kMaxGap = 1.0;
/// A time step within this fraction of the nominal step is the nominal step: the rounding of
/// the time column, not a change of rate.
constexpr double kEvenStep = 1e-3;

/// How a log is read.
struct ReadOptions {
  double max_sample_age_s = kMaxSampleAge;  ///< a missing sample takes the latest valid one at most this old
  double max_gap_s = kMaxGap;               ///< a longer gap ends a scoring segment
};

/// What was missing of one signal (a column of an ALFA file, a topic's field set for px4).
struct MissingSamples {
  std::string signal;        ///< the column or topic.field it was read from
  std::size_t missing = 0;   ///< cells (alfa) or topic samples (px4) empty, not finite or flagged invalid
  std::size_t read = 0;      ///< cells or topic samples read
  std::size_t skipped = 0;   ///< rows left without a value (no valid sample within the age limit)
};

/// One flight, sample by sample (all vectors have the same length). NED, SI, radians. A NaN is
/// a sample that is missing (no valid one within the age limit).
struct FlightLog {
  std::string name;                  ///< file stem, for output names
  double dt = 0.2;                   ///< nominal step: the mean step between gaps above max_gap_s [s]
  std::vector<double> t;             ///< time since the first sample [s], strictly increasing
  std::vector<double> tas;           ///< true airspeed [m/s] (0 where there is no sensor)
  std::vector<double> roll, pitch, yaw;  ///< attitude, body FRD w.r.t. NED [rad]
  std::vector<double> p, q, r;       ///< body rates FRD [rad/s] (0 when not logged)
  std::vector<double> gps_vn, gps_ve;    ///< GNSS ground velocity north, east [m/s]
  std::vector<double> vd;            ///< vertical ground velocity, down [m/s] (alfa: the EKF's; px4: GNSS)
  std::vector<double> alt;           ///< altitude up [m]
  std::vector<double> ap_wind_n, ap_wind_e;  ///< the autopilot's own wind estimate (toward) [m/s]
  std::vector<int> fault;            ///< 1 after an injected fault or where unknown (use fault == 0 only)
  std::vector<int> segment;          ///< scoring segment of each row (0, 1, ...)
  bool has_airspeed = false;         ///< an airspeed sensor was logged (non-zero)
  bool has_autopilot_wind = false;   ///< the autopilot's wind estimate was logged
  ReadOptions options;               ///< the limits it was read with
  std::vector<MissingSamples> missing;  ///< one entry per signal read, in reading order
  std::vector<std::string> sources;     ///< px4/ulog: the topic (and instance) each signal was read from, one line each

  std::size_t size() const { return t.size(); }
  /// Time step into row i: the nominal step for row 0 and for a step within kEvenStep of it,
  /// else the step itself [s].
  double step(std::size_t i) const {
    if (i == 0) return dt;
    const double s = t[i] - t[i - 1];
    return std::abs(s - dt) <= kEvenStep * dt ? dt : s;
  }
  /// The score's inputs at row i are there: GNSS velocity north and east, pitch and yaw, and the
  /// airspeed when the flight has a sensor.
  bool scored_inputs(std::size_t i) const;
  /// Rows that count for scores: fault == 0, the score's inputs there, and airspeed above 5 m/s
  /// (or, without an airspeed sensor, ground speed above 5 m/s).
  bool usable(std::size_t i) const;
  /// Number of scoring segments.
  std::size_t segments() const { return segment.empty() ? 0 : static_cast<std::size_t>(segment.back()) + 1; }
};

/// Reads an ALFA CSV. True airspeed = 1.02 x `aspd_meas` (the pitot reads about equivalent
/// airspeed; the README gives true airspeed as about 1.02 x at the flights' altitude).
/// Throws CsvError naming the file and row for an empty time cell or time that does not
/// increase, and naming the file, column or value on any other problem.
FlightLog load_alfa(const std::string& path, const ReadOptions& options = {});

/// Reads a PX4 log converted by ulog2csv: `path` is any of its topic files
/// (<log>_vehicle_attitude_0.csv, or vehicle_attitude_0.csv in a folder of one log); the others
/// are found beside it by topic name and instance (<log>_<topic>_<instance>.csv). The px4
/// mapping, shared with load_ulog, takes for each signal the first topic of a list that has an
/// instance with two samples or more, and of it the lowest such instance: vehicle_attitude
/// (q[0..3]); vehicle_gps_position or sensor_gps (vel_n_m_s, vel_e_m_s, vel_d_m_s; a sample
/// with vel_ned_valid 0 or fix_type below 3 is invalid); optionally airspeed_validated
/// (true_airspeed_m_s; NaN or a selected_airspeed_index below 1 is invalid) or airspeed
/// (true_airspeed_m_s), wind, airspeed_wind or wind_estimate (windspeed_north, windspeed_east:
/// the autopilot's wind), vehicle_local_position (z) and vehicle_angular_velocity (xyz[0..2]).
/// FlightLog::sources names what was used. Timestamps in microseconds. Every signal is
/// resampled onto a 5 Hz grid over the attitude's time span: interpolated between the valid
/// samples around a grid time when both are within the age limit of it, else the latest valid
/// sample within the limit, else NaN. Throws CsvError naming the missing attitude or GNSS
/// file, a missing column, or a topic whose time does not increase.
FlightLog load_px4(const std::string& path, const ReadOptions& options = {});

/// Reads a PX4 .ulg with the ULog reader (only the mapping's topics kept) and maps it as
/// load_px4 does. A last message cut off by the end of the file ends the reading (the data
/// before it kept, a line in `sources` says so). Throws ulog::UlogError for a file that is not
/// ULog or is corrupt, std::runtime_error naming the file when the attitude or GNSS velocity
/// is missing, a missing field or a topic whose time does not increase.
FlightLog load_ulog(const std::string& path, const ReadOptions& options = {});

/// Loads with the named mapping ("alfa", "px4" or "ulog"); throws CsvError for an unknown mapping.
FlightLog load_flight(const std::string& path, const std::string& mapping, const ReadOptions& options = {});

/// The summary of what was missing, one line per signal with a missing sample ("missing
/// samples: none" when none was), and the scoring segments.
std::string missing_summary(const FlightLog& f);

}  // namespace leeway::loop

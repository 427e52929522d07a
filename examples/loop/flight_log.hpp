// A real flight on a uniform time grid, as the replay tools use it, and the mappings that read
// one: `alfa` (the ALFA dataset's merged 5 Hz CSVs, ../shared/data/alfa/README.md) and `px4`
// (the per-topic CSVs that PX4's ulog2csv writes, resampled here onto a 5 Hz grid).
#pragma once

#include <string>
#include <vector>

namespace leeway::loop {

/// One flight, sample by sample (all vectors have the same length). NED, SI, radians.
struct FlightLog {
  std::string name;                  ///< file stem, for output names
  double dt = 0.2;                   ///< grid step [s]
  std::vector<double> t;             ///< time since the first sample [s]
  std::vector<double> tas;           ///< true airspeed [m/s] (0 where there is no sensor)
  std::vector<double> roll, pitch, yaw;  ///< attitude, body FRD w.r.t. NED [rad]
  std::vector<double> p, q, r;       ///< body rates FRD [rad/s] (0 when not logged)
  std::vector<double> gps_vn, gps_ve;    ///< GNSS ground velocity north, east [m/s]
  std::vector<double> vd;                ///< vertical ground velocity, down [m/s] (the autopilot's EKF)
  std::vector<double> alt;           ///< altitude up [m]
  std::vector<double> ap_wind_n, ap_wind_e;  ///< the autopilot's own wind estimate (toward) [m/s]
  std::vector<int> fault;            ///< 1 after an injected fault (use fault == 0 only)
  bool has_airspeed = false;         ///< an airspeed sensor was logged (non-zero)
  bool has_autopilot_wind = false;   ///< the autopilot's wind estimate was logged

  std::size_t size() const { return t.size(); }
  /// Rows that count for scores: fault == 0 and airspeed above 5 m/s (or, without an airspeed
  /// sensor, fault == 0 and ground speed above 5 m/s).
  bool usable(std::size_t i) const;
};

/// Reads an ALFA CSV. True airspeed = 1.02 x `aspd_meas` (the pitot reads about equivalent
/// airspeed; the README gives true airspeed as about 1.02 x at the flights' altitude).
/// Throws CsvError naming the file, column or value on any problem.
FlightLog load_alfa(const std::string& path);

/// Reads a PX4 log converted by ulog2csv: `path` is any of its topic files
/// (<log>_vehicle_attitude_0.csv, ...); the others are found beside it by topic name:
/// vehicle_attitude (q[0..3]), vehicle_local_position (vx, vy, vz, z), airspeed_validated
/// (true_airspeed_m_s) or airspeed (true_airspeed_m_s), wind or wind_estimate (windspeed_north,
/// windspeed_east), optionally vehicle_angular_velocity (xyz[0..2]). Timestamps in
/// microseconds; everything is interpolated onto a 5 Hz grid over the attitude's time span.
/// Throws CsvError naming the missing file or column.
FlightLog load_px4(const std::string& path);

/// Loads with the named mapping ("alfa" or "px4"); throws CsvError for an unknown mapping.
FlightLog load_flight(const std::string& path, const std::string& mapping);

}  // namespace leeway::loop

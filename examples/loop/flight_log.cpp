#include "flight_log.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "csv.hpp"
#include "leeway/core/rotation.hpp"

namespace leeway::loop {

bool FlightLog::usable(std::size_t i) const {
  if (fault[i] != 0) return false;
  if (has_airspeed) return tas[i] > 5.0;
  return std::hypot(gps_vn[i], gps_ve[i]) > 5.0;
}

namespace {
std::string stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }
}  // namespace

FlightLog load_alfa(const std::string& path) {
  const CsvTable t = CsvTable::read(path);
  FlightLog f;
  f.name = stem(path);
  f.t = t.numbers("t_s");
  const auto aspd = t.numbers("aspd_meas");
  f.roll = t.numbers("roll");
  f.pitch = t.numbers("pitch");
  f.yaw = t.numbers("yaw");
  f.p = t.numbers("p");
  f.q = t.numbers("q");
  f.r = t.numbers("r");
  f.gps_vn = t.numbers("gps_vn");
  f.gps_ve = t.numbers("gps_ve");
  f.vd = t.numbers("ekf_vd");
  f.alt = t.numbers("alt");
  f.ap_wind_n = t.numbers("wind_n");
  f.ap_wind_e = t.numbers("wind_e");
  const auto fault = t.numbers("fault");
  if (f.t.size() < 2) throw CsvError(path + ": fewer than two rows");
  f.dt = (f.t.back() - f.t.front()) / static_cast<double>(f.t.size() - 1);
  f.tas.resize(aspd.size());
  f.fault.resize(fault.size());
  double max_aspd = 0;
  for (std::size_t i = 0; i < aspd.size(); ++i) {
    f.tas[i] = 1.02 * aspd[i];
    f.fault[i] = fault[i] != 0.0 ? 1 : 0;
    max_aspd = std::max(max_aspd, aspd[i]);
  }
  f.has_airspeed = max_aspd > 1.0;
  f.has_autopilot_wind = true;
  return f;
}

namespace {
// Linear interpolation of (ts, v) at time x (clamped at the ends); ts increasing.
double interp(const std::vector<double>& ts, const std::vector<double>& v, double x) {
  if (x <= ts.front()) return v.front();
  if (x >= ts.back()) return v.back();
  const auto it = std::upper_bound(ts.begin(), ts.end(), x);
  const std::size_t j = static_cast<std::size_t>(it - ts.begin());
  const double a = (x - ts[j - 1]) / (ts[j] - ts[j - 1]);
  return v[j - 1] + a * (v[j] - v[j - 1]);
}

struct Topic {
  CsvTable table;
  std::vector<double> t;  // seconds
};

Topic read_topic(const std::string& file) {
  if (!std::filesystem::exists(file)) throw CsvError(file + ": missing file (px4 mapping)");
  Topic tp{CsvTable::read(file), {}};
  tp.t = tp.table.numbers("timestamp");
  for (double& v : tp.t) v *= 1e-6;
  if (tp.t.size() < 2) throw CsvError(file + ": fewer than two rows");
  return tp;
}
}  // namespace

FlightLog load_px4(const std::string& path) {
  static const char* topics[] = {"vehicle_attitude",   "vehicle_local_position", "airspeed_validated",
                                 "wind_estimate",      "wind",                   "airspeed",
                                 "vehicle_angular_velocity"};
  const std::filesystem::path p(path);
  const std::string file = p.filename().string();
  std::string prefix;
  for (const char* topic : topics) {
    const std::string key = std::string("_") + topic + "_";
    const auto at = file.rfind(key);
    if (at != std::string::npos) {
      prefix = (p.parent_path() / file.substr(0, at)).string();
      break;
    }
  }
  if (prefix.empty()) throw CsvError(path + ": not a ulog2csv topic file (<log>_<topic>_0.csv)");
  auto topic_file = [&](const std::string& topic) { return prefix + "_" + topic + "_0.csv"; };
  auto first_existing = [&](std::initializer_list<const char*> names) {
    for (const char* n : names) {
      if (std::filesystem::exists(topic_file(n))) return topic_file(n);
    }
    return topic_file(*names.begin());
  };

  const Topic att = read_topic(topic_file("vehicle_attitude"));
  const Topic lpos = read_topic(topic_file("vehicle_local_position"));
  const Topic aspd = read_topic(first_existing({"airspeed_validated", "airspeed"}));
  const Topic wind = read_topic(first_existing({"wind", "wind_estimate"}));
  const bool have_rates = std::filesystem::exists(topic_file("vehicle_angular_velocity"));

  FlightLog f;
  f.name = std::filesystem::path(prefix).filename().string();
  f.dt = 0.2;
  const double t0 = att.t.front(), t1 = att.t.back();
  const auto n = static_cast<std::size_t>(std::floor((t1 - t0) / f.dt + 1e-6)) + 1;
  const auto q0 = att.table.numbers("q[0]"), q1 = att.table.numbers("q[1]"), q2 = att.table.numbers("q[2]"),
             q3 = att.table.numbers("q[3]");
  const auto vx = lpos.table.numbers("vx"), vy = lpos.table.numbers("vy"), vz = lpos.table.numbers("vz"),
             z = lpos.table.numbers("z");
  const auto tas = aspd.table.numbers("true_airspeed_m_s");
  const auto wn = wind.table.numbers("windspeed_north"), we = wind.table.numbers("windspeed_east");
  std::vector<double> rt, rx, ry, rz;
  if (have_rates) {
    const Topic rates = read_topic(topic_file("vehicle_angular_velocity"));
    rt = rates.t;
    rx = rates.table.numbers("xyz[0]");
    ry = rates.table.numbers("xyz[1]");
    rz = rates.table.numbers("xyz[2]");
  }
  double max_tas = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ti = t0 + f.dt * static_cast<double>(i);
    // Quaternions: interpolate componentwise (samples are close), then normalize.
    Quaternion<double> q(interp(att.t, q0, ti), interp(att.t, q1, ti), interp(att.t, q2, ti), interp(att.t, q3, ti));
    Quaternion<double> qn;
    if (normalized(q, qn) != Status::ok) throw CsvError(topic_file("vehicle_attitude") + ": degenerate quaternion");
    const Euler<double> e = euler_from_quat(qn);
    f.t.push_back(ti - t0);
    f.roll.push_back(e.roll);
    f.pitch.push_back(e.pitch);
    f.yaw.push_back(e.yaw);
    f.gps_vn.push_back(interp(lpos.t, vx, ti));
    f.gps_ve.push_back(interp(lpos.t, vy, ti));
    f.vd.push_back(interp(lpos.t, vz, ti));
    f.alt.push_back(-interp(lpos.t, z, ti));
    f.tas.push_back(interp(aspd.t, tas, ti));
    max_tas = std::max(max_tas, f.tas.back());
    f.ap_wind_n.push_back(interp(wind.t, wn, ti));
    f.ap_wind_e.push_back(interp(wind.t, we, ti));
    f.p.push_back(have_rates ? interp(rt, rx, ti) : 0.0);
    f.q.push_back(have_rates ? interp(rt, ry, ti) : 0.0);
    f.r.push_back(have_rates ? interp(rt, rz, ti) : 0.0);
    f.fault.push_back(0);
  }
  f.has_airspeed = max_tas > 1.0;
  f.has_autopilot_wind = true;
  return f;
}

FlightLog load_flight(const std::string& path, const std::string& mapping) {
  if (mapping == "alfa") return load_alfa(path);
  if (mapping == "px4") return load_px4(path);
  throw CsvError("unknown mapping '" + mapping + "' (alfa or px4)");
}

}  // namespace leeway::loop

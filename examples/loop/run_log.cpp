#include "run_log.hpp"

#include "csv.hpp"

namespace leeway::loop {

std::string run_name(const std::string& scenario, GuidanceLaw g, WindSource w, std::uint64_t seed) {
  return scenario + "_" + to_string(g) + "_" + to_string(w) + "_seed" + std::to_string(seed);
}

const std::vector<std::string>& run_log_columns() {
  static const std::vector<std::string> c{
      "t_s",          "north_m",         "east_m",          "alt_m",           "own_north_m",  "own_east_m",
      "xtrack_true_m", "xtrack_own_m",   "roll_cmd_rad",    "airspeed_cmd_mps", "wind_n_mps",  "wind_e_mps",
      "wind_d_mps",   "true_wind_n_mps", "true_wind_e_mps", "true_wind_d_mps", "segment_idx", "imaging_flag",
      "on_leg_flag"};
  return c;
}

void write_run_log(const std::string& path, const std::vector<LogRow>& log) {
  std::vector<std::vector<double>> rows;
  rows.reserve(log.size());
  for (const auto& r : log) {
    rows.push_back({r.t, r.north, r.east, r.alt, r.own_north, r.own_east, r.xtrack_true, r.xtrack_own, r.roll_cmd,
                    r.airspeed_cmd, r.wind_n, r.wind_e, r.wind_d, r.true_wind_n, r.true_wind_e, r.true_wind_d,
                    double(r.segment), double(r.imaging), double(r.on_leg)});
  }
  write_csv(path, run_log_columns(), rows);
}

bool has_unit_suffix(const std::string& column) {
  static const char* suffixes[] = {"_s", "_m", "_rad", "_deg", "_mps", "_mps2", "_pct", "_idx", "_flag", "_count", "_name"};
  for (const char* s : suffixes) {
    const std::string suffix(s);
    if (column.size() > suffix.size() && column.compare(column.size() - suffix.size(), suffix.size(), suffix) == 0) {
      return true;
    }
  }
  return false;
}

}  // namespace leeway::loop

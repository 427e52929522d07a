// The replay's ulog mapping on the PX4 sample logs: sample_log_small.ulg (the one with airspeed
// and wind_estimate) read natively gives the samples that an independent resampling of its
// expected CSVs (what pyulog reads) gives; replay_flight picks the mapping from the .ulg
// suffix, prints the topics and instances it used, and ends with a one-line error and exit
// code 2 where a log has no GNSS velocity or nothing to score.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <sys/wait.h>

#include <catch2/catch.hpp>

#include "support/test_data.hpp"

#include "csv.hpp"
#include "flight_log.hpp"

using namespace leeway::loop;

namespace {

// A column of an expected CSV (unquoted numbers, nan and inf as Python prints them).
std::vector<double> column(const CsvTable& t, const std::string& name) {
  std::vector<double> v;
  const std::size_t c = t.column(name);
  for (std::size_t r = 0; r < t.rows(); ++r) v.push_back(std::strtod(t.cell(r, c).c_str(), nullptr));
  return v;
}

// The replay's resampling rule (docs/replay.md), written out here: at time x, the valid samples
// before and after x interpolated when both are at most `age` away, else the one before when it
// is, else NaN.
struct Series {
  std::vector<double> t;
  std::vector<std::vector<double>> v;
  std::vector<double> at(double x, double age) const {
    std::vector<double> out(v.size(), std::nan(""));
    std::size_t before = t.size();
    for (std::size_t k = 0; k < t.size() && t[k] <= x; ++k) before = k;
    if (before == t.size() || x - t[before] > age) return out;
    const bool after = before + 1 < t.size() && t[before + 1] - x <= age;
    for (std::size_t f = 0; f < v.size(); ++f) {
      out[f] = after ? v[f][before] + (x - t[before]) / (t[before + 1] - t[before]) * (v[f][before + 1] - v[f][before])
                     : v[f][before];
    }
    return out;
  }
};

Series series(const std::string& csv, const std::vector<std::string>& fields, bool (*valid)(const CsvTable&, std::size_t) = nullptr) {
  const CsvTable t = CsvTable::read(csv);
  const std::vector<double> ts = column(t, "timestamp");
  std::vector<std::vector<double>> cols;
  for (const auto& f : fields) cols.push_back(column(t, f));
  Series s;
  s.v.resize(fields.size());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    bool ok = valid == nullptr || valid(t, r);
    for (const auto& c : cols) ok = ok && std::isfinite(c[r]);
    if (!ok) continue;
    s.t.push_back(ts[r] * 1e-6);
    for (std::size_t f = 0; f < fields.size(); ++f) s.v[f].push_back(cols[f][r]);
  }
  return s;
}

bool same(double got, double expected) {
  if (std::isnan(expected)) return std::isnan(got);
  return std::abs(got - expected) <= 1e-9 * (1.0 + std::abs(expected));
}

struct Run {
  int code = -1;
  std::string out, err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Run replay(const std::string& ulg, const std::string& name) {
  const std::string dir = std::string(LEEWAY_TEST_OUT) + "/ulog_replay/" + name;
  std::filesystem::create_directories(dir);
  const std::string cmd = std::string(LEEWAY_REPLAY_FLIGHT) + " " + ulg + " --out " + dir + " >" + dir +
                          "/stdout.txt 2>" + dir + "/stderr.txt";
  const int st = std::system(cmd.c_str());
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(dir + "/stdout.txt"), slurp(dir + "/stderr.txt")};
}

std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

}  // namespace

TEST_CASE("ulog mapping: sample_log_small.ulg gives the expected CSVs' values resampled onto the 5 Hz grid", "[replay]") {
  LEEWAY_REQUIRE_DATA_SET(dir, "ulog");
  const std::string x = dir + "/sample_log_small.expected/";
  const FlightLog f = load_flight(dir + "/sample_log_small.ulg", "ulog");
  // The topics and instances used; sample counts from summary.csv (wind_estimate has two
  // instances with 8 samples each: the lower one is taken).
  CHECK(f.sources == std::vector<std::string>{"attitude: vehicle_attitude instance 0, 1298 samples",
                                              "GNSS velocity: vehicle_gps_position instance 0, 32 samples",
                                              "airspeed: airspeed_validated instance 0, 8 samples",
                                              "autopilot wind: wind_estimate instance 0, 8 samples",
                                              "altitude: vehicle_local_position instance 0, 636 samples",
                                              "body rates: vehicle_angular_velocity instance 0, 1812 samples"});
  const Series q = series(x + "vehicle_attitude_0.csv", {"q[0]", "q[1]", "q[2]", "q[3]"});
  const Series gps = series(x + "vehicle_gps_position_0.csv", {"vel_n_m_s", "vel_e_m_s", "vel_d_m_s"},
                            [](const CsvTable& t, std::size_t r) {
                              return t.cell(r, t.column("vel_ned_valid")) != "0" &&
                                     std::stoi(t.cell(r, t.column("fix_type"))) >= 3;
                            });
  const Series tas = series(x + "airspeed_validated_0.csv", {"true_airspeed_m_s"}, [](const CsvTable& t, std::size_t r) {
    return std::stoi(t.cell(r, t.column("selected_airspeed_index"))) >= 1;
  });
  const Series wind = series(x + "wind_estimate_0.csv", {"windspeed_north", "windspeed_east"});
  const Series z = series(x + "vehicle_local_position_0.csv", {"z"});
  const Series rates = series(x + "vehicle_angular_velocity_0.csv", {"xyz[0]", "xyz[1]", "xyz[2]"});

  // The grid: every 0.2 s from the first attitude sample to the last (20.326716 s to
  // 26.822868 s: 33 rows).
  const double t0 = q.t.front();
  REQUIRE(f.size() == 33u);
  std::size_t with_gnss = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    INFO("row " << i);
    const double ti = t0 + 0.2 * static_cast<double>(i);
    CHECK(same(f.t[i], ti - t0));
    const auto qi = q.at(ti, 1.0);
    const double n = std::sqrt(qi[0] * qi[0] + qi[1] * qi[1] + qi[2] * qi[2] + qi[3] * qi[3]);
    const double w = qi[0] / n, a = qi[1] / n, b = qi[2] / n, c = qi[3] / n;
    CHECK(same(f.roll[i], std::atan2(2 * (w * a + b * c), 1 - 2 * (a * a + b * b))));
    CHECK(same(f.pitch[i], std::asin(2 * (w * b - c * a))));
    CHECK(same(f.yaw[i], std::atan2(2 * (w * c + a * b), 1 - 2 * (b * b + c * c))));
    const auto g = gps.at(ti, 1.0);
    CHECK(same(f.gps_vn[i], g[0]));
    CHECK(same(f.gps_ve[i], g[1]));
    CHECK(same(f.vd[i], g[2]));
    if (std::isfinite(g[0])) ++with_gnss;
    CHECK(same(f.tas[i], tas.at(ti, 1.0)[0]));
    const auto wi = wind.at(ti, 1.0);
    CHECK(same(f.ap_wind_n[i], wi[0]));
    CHECK(same(f.ap_wind_e[i], wi[1]));
    CHECK(same(f.alt[i], -z.at(ti, 1.0)[0]));
    const auto r = rates.at(ti, 1.0);
    CHECK(same(f.p[i], r[0]));
    CHECK(same(f.q[i], r[1]));
    CHECK(same(f.r[i], r[2]));
  }
  CHECK(with_gnss == 32u);  // GNSS from 20.471648 s: the first row has none
  // On the ground: the airspeed is about -2 m/s, so no sensor in use; PX4's wind is there.
  CHECK_FALSE(f.has_airspeed);
  CHECK(f.has_autopilot_wind);
}

TEST_CASE("replay_flight LOG.ulg: the ulog mapping by suffix, the topics used printed, one-line errors", "[replay]") {
  LEEWAY_REQUIRE_DATA_SET(dir, "ulog");
  // sample_log_small: read, its topics printed, then nothing to score on the ground.
  const Run small = replay(dir + "/sample_log_small.ulg", "small");
  CHECK(small.code == 2);
  CHECK(small.out.find("attitude: vehicle_attitude instance 0, 1298 samples\n") != std::string::npos);
  CHECK(small.out.find("autopilot wind: wind_estimate instance 0, 8 samples\n") != std::string::npos);
  CHECK(lines(small.err) == 1);
  CHECK(small.err.rfind("replay_flight: --horizon 1: 0 scorable pairs", 0) == 0);

  // sample.ulg and sample_appended_multiple.ulg have no GNSS topic (summary.csv): one line.
  for (const char* name : {"sample", "sample_appended_multiple"}) {
    const std::string ulg = dir + "/" + name + ".ulg";
    const Run r = replay(ulg, name);
    CHECK(r.code == 2);
    CHECK(r.err == "replay_flight: " + ulg + ": no vehicle_gps_position or sensor_gps with two samples or more (ulog mapping)\n");
  }

  // The two SITL logs: no airspeed, no wind topic; GNSS ground speed below the 5 m/s a row
  // needs without an airspeed sensor all along (vel_m_s of the expected CSV), so the
  // horizon has no pairs: one line, exit code 2, after the topics used.
  for (const char* name : {"sample_logging_tagged_and_default_params", "sample_px4_events"}) {
    const std::vector<double> speed =
        column(CsvTable::read(dir + "/" + name + ".expected/vehicle_gps_position_0.csv"), "vel_m_s");
    REQUIRE(*std::max_element(speed.begin(), speed.end()) < 5.0);
    const Run r = replay(dir + "/" + name + ".ulg", name);
    CHECK(r.code == 2);
    CHECK(r.out.find("airspeed: none\nautopilot wind: none\n") != std::string::npos);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.rfind("replay_flight: --horizon 1: 0 scorable pairs", 0) == 0);
  }
}

TEST_CASE("ulog mapping: a file that is not ULog is a one-line error naming it", "[replay]") {
  const std::string dir = std::string(LEEWAY_TEST_OUT) + "/ulog_replay";
  std::filesystem::create_directories(dir);
  const std::string bad = dir + "/not_a_log.ulg";
  std::ofstream(bad) << "t_s,aspd_meas\n0,1\n";
  const Run r = replay(bad, "bad");
  CHECK(r.code == 2);
  CHECK(r.err == "replay_flight: " + bad + ": byte 0: not a ULog file (bad magic)\n");
}

TEST_CASE("ulog mapping: a .ulg whose writing stopped mid-message is read up to the cut, and says so", "[replay]") {
  LEEWAY_REQUIRE_DATA_SET(dir, "ulog");
  const std::string out = std::string(LEEWAY_TEST_OUT) + "/ulog_replay";
  std::filesystem::create_directories(out);
  const std::string cut = out + "/sample_log_small_cut.ulg";
  const std::size_t keep = 900000;  // of 921631 bytes: within the data section
  {
    std::ifstream in(dir + "/sample_log_small.ulg", std::ios::binary);
    std::string bytes(keep, '\0');
    in.read(&bytes[0], static_cast<std::streamsize>(keep));
    REQUIRE(static_cast<std::size_t>(in.gcount()) == keep);
    std::ofstream(cut, std::ios::binary) << bytes;
  }
  const FlightLog f = load_flight(cut, "ulog");
  REQUIRE(f.sources.size() == 7u);
  const std::string prefix = "file cut off at byte ";
  REQUIRE(f.sources.back().rfind(prefix, 0) == 0);
  const std::size_t at = std::stoul(f.sources.back().substr(prefix.size()));
  CHECK(at < keep);
  CHECK(keep - at < 3 + 65535u);  // the last message began there: at most one message long
  CHECK(f.size() >= 30u);         // most of the 6.5 s of attitude are before the cut
}

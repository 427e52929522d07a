// The ULog writer: a tiny file compared byte by byte with one laid out by hand from the PX4
// v1.14 spec, misuse rejected, and a closed-loop run written as .ulg and read back through
// the ULog reader: every topic, field, sample count, timestamp and value as the run logged it.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "faults.hpp"
#include "leeway/core/angles.hpp"
#include "leeway/core/rotation.hpp"
#include "runner.hpp"
#include "ulog.hpp"
#include "ulog_writer.hpp"

using namespace leeway;
using namespace leeway::loop;

namespace {
std::string out_path(const std::string& name) {
  const std::string d = std::string(LEEWAY_TEST_OUT) + "/ulog_writer";
  std::filesystem::create_directories(d);
  return d + "/" + name;
}
std::vector<std::uint8_t> file_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}
void append(std::vector<std::uint8_t>& v, const std::string& s) { v.insert(v.end(), s.begin(), s.end()); }
void append(std::vector<std::uint8_t>& v, std::initializer_list<int> bytes) {
  for (int b : bytes) v.push_back(static_cast<std::uint8_t>(b));
}
// A value as the file holds it: rounded to float.
double f32(double v) { return static_cast<double>(static_cast<float>(v)); }

// The short closed-loop run of the round trip: gentle for 150 s with the Pitot drifting to zero from 60 s
// to 90 s (an event to log, cleared within the run).
struct FaultedRun {
  Scenario sc;
  std::vector<LogRow> log;
  FaultedRun() : sc(make_scenario("gentle")) {
    sc.duration = 150;
    apply_fault(sc, "pitot-drift", 60);
    run(sc, RunConfig{"", GuidanceLaw::npfg, WindSource::wind_ekf, 7}, &log);
  }
};
}  // namespace

TEST_CASE("ulog_writer: a tiny file, byte by byte as the spec lays it out", "[loop][ulog]") {
  const std::string path = out_path("tiny.ulg");
  {
    UlogWriter w(path, 0x0102030405060708ULL);
    w.format("t", {{"uint64_t", "timestamp"}, {"float", "x"}});
    w.info("sys_name", "leeway");
    w.parameter("P1", 1.5f);
    const std::uint16_t id = w.subscribe("t");
    CHECK(id == 0);
    w.data(id, UlogRecord().u64(1000).f32(0.5));
    w.log(UlogLevel::info, 2000, "hi");
    w.sync();
    w.close();
  }
  std::vector<std::uint8_t> e;
  // Header: magic "ULog" 01 12 35, version 1, the start timestamp little endian.
  append(e, {0x55, 0x4c, 0x6f, 0x67, 0x01, 0x12, 0x35, 0x01, 0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01});
  // 'B': msg_size 40 (8 compat + 8 incompat flag bytes + 3 x uint64 appended offsets), all zero.
  append(e, {40, 0, 'B'});
  e.insert(e.end(), 40, 0);
  // 'F': "t:" + "uint64_t timestamp;" (19) + "float x;" (8) + the padding of 12 bytes to 16,
  // "uint8_t[4] _padding0;" (21): 50 characters.
  append(e, {50, 0, 'F'});
  append(e, "t:uint64_t timestamp;float x;uint8_t[4] _padding0;");
  // 'I': key_len 16, key "char[6] sys_name", value "leeway": 1 + 16 + 6 = 23 bytes.
  append(e, {23, 0, 'I', 16});
  append(e, "char[6] sys_name");
  append(e, "leeway");
  // 'P': key_len 8, "float P1", 1.5f = 0x3fc00000: 13 bytes.
  append(e, {13, 0, 'P', 8});
  append(e, "float P1");
  append(e, {0x00, 0x00, 0xc0, 0x3f});
  // 'A': multi_id 0, msg_id 0, "t": 4 bytes.
  append(e, {4, 0, 'A', 0, 0, 0, 't'});
  // 'D': msg_id 0, timestamp 1000 = 0x3e8, x 0.5f = 0x3f000000, the trailing padding not
  // logged: 2 + 8 + 4 = 14 bytes.
  append(e, {14, 0, 'D', 0, 0, 0xe8, 0x03, 0, 0, 0, 0, 0, 0, 0x00, 0x00, 0x00, 0x3f});
  // 'L': level '6', timestamp 2000 = 0x7d0, "hi": 1 + 8 + 2 = 11 bytes.
  append(e, {11, 0, 'L', '6', 0xd0, 0x07, 0, 0, 0, 0, 0, 0, 'h', 'i'});
  // 'S': the sync magic.
  append(e, {8, 0, 'S', 0x2f, 0x73, 0x13, 0x20, 0x25, 0x0c, 0xbb, 0x12});
  CHECK(file_bytes(path) == e);

  // The reader sees the same: the format's size with and without its padding, the values.
  const ulog::Log log = ulog::read(path);
  CHECK(log.metadata.version == 1);
  CHECK(log.metadata.start_timestamp == 0x0102030405060708ULL);
  REQUIRE(log.subscriptions.size() == 1);
  CHECK(log.subscriptions[0].size == 12);
  CHECK(log.subscriptions[0].full_size == 16);
  const ulog::TopicData* t = log.find("t");
  REQUIRE(t != nullptr);
  CHECK(t->timestamp == std::vector<std::uint64_t>{1000});
  CHECK(t->column("x") == std::vector<double>{0.5});
  CHECK(log.metadata.info.at("sys_name").value == "leeway");
  CHECK(log.metadata.parameters.at("P1").value == 1.5);
  REQUIRE(log.messages.size() == 1);
  CHECK(log.messages[0].text == "hi");
  CHECK(log.messages[0].level == '6');
  CHECK(log.stats.syncs == 1);
}

TEST_CASE("ulog_writer: misuse and I/O failures are errors naming them", "[loop][ulog]") {
  const std::string path = out_path("misuse.ulg");
  UlogWriter w(path);
  CHECK_THROWS_AS(w.format("x", {{"float", "x"}}), std::invalid_argument);                      // no timestamp first
  CHECK_THROWS_AS(w.format("x", {{"uint64_t", "timestamp"}, {"double", "d"}}), std::invalid_argument);  // unsupported type
  CHECK_THROWS_AS(w.format("x", {{"uint64_t", "timestamp"}, {"float", "a b"}}), std::invalid_argument); // bad field name
  CHECK_THROWS_AS(w.format("float", {{"uint64_t", "timestamp"}}), std::invalid_argument);       // a basic type's name
  CHECK_THROWS_AS(w.subscribe("x"), std::invalid_argument);                                     // undefined
  w.format("x", {{"uint64_t", "timestamp"}, {"float", "v"}});
  CHECK_THROWS_AS(w.format("x", {{"uint64_t", "timestamp"}}), std::invalid_argument);           // twice
  CHECK_THROWS_AS(w.parameter("bad name", 1.0f), std::invalid_argument);
  const std::uint16_t id = w.subscribe("x");
  CHECK_THROWS_AS(w.format("y", {{"uint64_t", "timestamp"}}), std::logic_error);  // after the data started
  CHECK_THROWS_AS(w.data(id, UlogRecord().u64(1).i32(2)), std::invalid_argument);  // int32 for a float
  CHECK_THROWS_AS(w.data(id, UlogRecord().u64(1)), std::invalid_argument);         // a field short
  CHECK_THROWS_AS(w.data(id + 1, UlogRecord().u64(1).f32(0)), std::invalid_argument);  // unknown msg_id
  w.data(id, UlogRecord().u64(5).f32(0));
  CHECK_THROWS_WITH(w.data(id, UlogRecord().u64(5).f32(0)), Catch::Contains("'x'") && Catch::Contains("does not increase"));
  w.close();

  try {
    UlogWriter bad(out_path("no_such_folder/x.ulg"));
    FAIL("a file in a missing folder was created");
  } catch (const UlogWriteError& e) {
    CHECK_THAT(e.what(), Catch::Contains("no_such_folder/x.ulg") && Catch::Contains("offset 0"));
  }
}

TEST_CASE("ulog_writer: a closed-loop run read back through the reader, every topic and value", "[loop][ulog]") {
  const FaultedRun fr;
  const std::vector<LogRow>& rows = fr.log;
  REQUIRE(rows.size() > 1000);
  const std::string path = out_path("gentle_pitot_drift.ulg");
  write_run_ulog(path, UlogRun{&fr.sc, GuidanceLaw::npfg, WindSource::wind_ekf, 7}, rows);
  const ulog::Log log = ulog::read(path);

  // Definitions: info, parameters (the scenario's and the configuration's).
  const auto& info = log.metadata.info;
  CHECK(info.at("sys_name").value == "leeway");
  CHECK(info.at("leeway_scenario").value == fr.sc.name);
  CHECK(info.at("leeway_guidance").value == "npfg");
  CHECK(info.at("leeway_wind_source").value == "wind_ekf");
  CHECK(info.at("leeway_seed").value == "7");
  const auto& par = log.metadata.parameters;
  CHECK(par.at("FW_AIRSPD_TRIM").value == f32(fr.sc.airspeed));
  CHECK(par.at("FW_AIRSPD_MAX").value == f32(fr.sc.plant.aircraft.airspeed_max));
  CHECK(par.at("FW_R_LIM").value == Approx(rad_to_deg(fr.sc.plant.aircraft.roll_limit)).epsilon(1e-6));
  CHECK(par.at("FW_R_LIM").type == ulog::Type::float32);
  CHECK(par.at("LW_GUIDANCE").type == ulog::Type::int32);
  CHECK(all_guidance_laws()[static_cast<std::size_t>(par.at("LW_GUIDANCE").value)] == GuidanceLaw::npfg);
  CHECK(all_wind_sources()[static_cast<std::size_t>(par.at("LW_WIND_SRC").value)] == WindSource::wind_ekf);

  // Every topic subscribed once, in order, instance 0.
  REQUIRE(log.subscriptions.size() == run_ulog_topics().size());
  for (std::size_t i = 0; i < log.subscriptions.size(); ++i) {
    CHECK(log.subscriptions[i].topic == run_ulog_topics()[i]);
    CHECK(log.subscriptions[i].multi_id == 0);
  }

  // Expected samples: every step at the time the autopilot read its inputs, the GNSS topics at
  // the steps with a fresh fix, the truth at the end of each step.
  std::vector<std::uint64_t> step_t, fix_t, end_t;
  std::vector<const LogRow*> fix_rows;
  for (const LogRow& r : rows) {
    step_t.push_back(static_cast<std::uint64_t>(r.readings.time_us));
    end_t.push_back(static_cast<std::uint64_t>(std::llround(r.t * 1e6)));
    if (r.readings.gnss_fresh) {
      fix_t.push_back(step_t.back());
      fix_rows.push_back(&r);
    }
  }
  REQUIRE(fix_rows.size() > 500);
  REQUIRE(fix_rows.size() < rows.size());  // 5 Hz fixes, 10 Hz steps
  const auto topic = [&](const char* name, const std::vector<std::uint64_t>& times,
                         const std::vector<std::string>& fields) -> const ulog::TopicData& {
    const ulog::TopicData* t = log.find(name);
    INFO(name);
    REQUIRE(t != nullptr);
    CHECK(t->timestamp == times);
    std::vector<std::string> names;
    for (const auto& f : t->subscription.fields) names.push_back(f.name);
    CHECK(names == fields);
    return *t;
  };
  // A column against the float-rounded values of the run (exact: a float read back as double).
  const auto column = [](const ulog::TopicData& t, const char* field, const std::vector<double>& expected) {
    INFO(t.subscription.topic << "." << field);
    const auto& c = t.column(field);
    REQUIRE(c.size() == expected.size());
    std::size_t bad = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const double e = f32(expected[i]);
      if (!(c[i] == e || (std::isnan(c[i]) && std::isnan(e)))) ++bad;
    }
    CHECK(bad == 0);
  };
  const auto of = [&](auto get) {
    std::vector<double> v;
    for (const LogRow& r : rows) v.push_back(static_cast<double>(get(r)));
    return v;
  };
  const auto of_fix = [&](auto get) {
    std::vector<double> v;
    for (const LogRow* r : fix_rows) v.push_back(static_cast<double>(get(*r)));
    return v;
  };

  const auto& att = topic("vehicle_attitude", step_t, {"timestamp", "q[0]", "q[1]", "q[2]", "q[3]"});
  column(att, "q[0]", of([](const LogRow& r) { return quat_from_euler(r.readings.attitude).w(); }));
  column(att, "q[1]", of([](const LogRow& r) { return quat_from_euler(r.readings.attitude).x(); }));
  column(att, "q[2]", of([](const LogRow& r) { return quat_from_euler(r.readings.attitude).y(); }));
  column(att, "q[3]", of([](const LogRow& r) { return quat_from_euler(r.readings.attitude).z(); }));
  // The quaternion as read back gives the attitude the autopilot read (float rounding of q).
  double worst_angle = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Quaternion<double> q(att.columns[1][i], att.columns[2][i], att.columns[3][i], att.columns[4][i]);
    const Euler<double> e = euler_from_quat(q.normalized()), a = rows[i].readings.attitude;
    worst_angle = std::max({worst_angle, std::abs(e.roll - a.roll), std::abs(e.pitch - a.pitch),
                            std::abs(wrap_pi(e.yaw - a.yaw))});
  }
  CHECK(worst_angle < 1e-6);  // a few float epsilons (6e-8) of a unit quaternion

  const auto& rates = topic("vehicle_angular_velocity", step_t, {"timestamp", "xyz[0]", "xyz[1]", "xyz[2]"});
  column(rates, "xyz[0]", of([](const LogRow& r) { return r.readings.body_rates(0); }));
  column(rates, "xyz[1]", of([](const LogRow& r) { return r.readings.body_rates(1); }));
  column(rates, "xyz[2]", of([](const LogRow& r) { return r.readings.body_rates(2); }));

  const auto& gps = topic("vehicle_gps_position", fix_t,
                          {"timestamp", "timestamp_sample", "vel_m_s", "vel_n_m_s", "vel_e_m_s", "vel_d_m_s", "cog_rad",
                           "fix_type", "vel_ned_valid"});
  column(gps, "vel_n_m_s", of_fix([](const LogRow& r) { return r.readings.gnss_velocity(0); }));
  column(gps, "vel_e_m_s", of_fix([](const LogRow& r) { return r.readings.gnss_velocity(1); }));
  column(gps, "vel_d_m_s", of_fix([](const LogRow& r) { return r.readings.gnss_velocity(2); }));
  column(gps, "vel_m_s", of_fix([](const LogRow& r) { return r.readings.gnss_velocity.head<2>().norm(); }));
  column(gps, "cog_rad",
         of_fix([](const LogRow& r) { return std::atan2(r.readings.gnss_velocity(1), r.readings.gnss_velocity(0)); }));
  column(gps, "fix_type", of_fix([](const LogRow& r) { return r.readings.gnss_valid ? 3 : 0; }));
  column(gps, "vel_ned_valid", of_fix([](const LogRow& r) { return r.readings.gnss_valid ? 1 : 0; }));
  column(gps, "timestamp_sample",
         of_fix([](const LogRow& r) { return static_cast<double>(r.readings.gnss_time_of_validity_us); }));
  const auto& pos = topic("leeway_gnss_position", fix_t, {"timestamp", "timestamp_sample", "x", "y", "z"});
  column(pos, "x", of_fix([](const LogRow& r) { return r.readings.gnss_position(0); }));
  column(pos, "y", of_fix([](const LogRow& r) { return r.readings.gnss_position(1); }));
  column(pos, "z", of_fix([](const LogRow& r) { return r.readings.gnss_position(2); }));

  const auto& asp = topic("airspeed_validated", step_t,
                          {"timestamp", "true_airspeed_m_s", "airspeed_sensor_measurement_valid", "selected_airspeed_index"});
  column(asp, "true_airspeed_m_s", of([](const LogRow& r) { return r.readings.airspeed_valid ? r.readings.airspeed : std::nan(""); }));
  column(asp, "airspeed_sensor_measurement_valid", of([](const LogRow& r) { return r.readings.airspeed_valid ? 1 : 0; }));
  column(asp, "selected_airspeed_index", of([](const LogRow& r) { return r.readings.airspeed_valid ? 1 : -1; }));

  const auto& lpos = topic("vehicle_local_position", step_t,
                           {"timestamp", "x", "y", "z", "vx", "vy", "xy_valid", "z_valid", "v_xy_valid"});
  column(lpos, "x", of([](const LogRow& r) { return r.own_north; }));
  column(lpos, "y", of([](const LogRow& r) { return r.own_east; }));
  column(lpos, "z", of([](const LogRow& r) { return -r.readings.baro_altitude; }));
  column(lpos, "vx", of([](const LogRow& r) { return r.velocity(0); }));
  column(lpos, "vy", of([](const LogRow& r) { return r.velocity(1); }));
  column(lpos, "z_valid", of([](const LogRow& r) { return r.readings.baro_valid ? 1 : 0; }));

  const auto& wind = topic("wind", step_t, {"timestamp", "windspeed_north", "windspeed_east", "variance_north", "variance_east"});
  column(wind, "windspeed_north", of([](const LogRow& r) { return r.wind_n; }));
  column(wind, "windspeed_east", of([](const LogRow& r) { return r.wind_e; }));
  column(wind, "variance_north", of([](const LogRow& r) { return r.wind_variance(0); }));
  column(wind, "variance_east", of([](const LogRow& r) { return r.wind_variance(1); }));

  const auto& gd = topic("leeway_guidance", step_t,
                         {"timestamp", "cross_track", "roll_setpoint", "airspeed_setpoint", "course_setpoint", "segment",
                          "imaging", "on_leg"});
  column(gd, "cross_track", of([](const LogRow& r) { return r.xtrack_own; }));
  column(gd, "roll_setpoint", of([](const LogRow& r) { return r.roll_cmd; }));
  column(gd, "airspeed_setpoint", of([](const LogRow& r) { return r.airspeed_cmd; }));
  column(gd, "course_setpoint", of([](const LogRow& r) { return r.course_cmd; }));
  column(gd, "segment", of([](const LogRow& r) { return r.segment; }));
  column(gd, "imaging", of([](const LogRow& r) { return r.imaging; }));
  column(gd, "on_leg", of([](const LogRow& r) { return r.on_leg; }));

  const auto& ws = topic("leeway_wind_source", step_t,
                         {"timestamp", "windspeed_down", "gnss_silence", "gnss_gated", "position_resets", "wind_reinits",
                          "wind_status", "airspeed_status", "sideslip_status", "gnss_status", "airspeed_fault"});
  column(ws, "windspeed_down", of([](const LogRow& r) { return r.wind_d; }));
  column(ws, "gnss_silence", of([](const LogRow& r) { return r.diag.gnss_silence; }));
  column(ws, "gnss_gated", of([](const LogRow& r) { return r.diag.gnss_gated; }));
  column(ws, "position_resets", of([](const LogRow& r) { return r.diag.position_resets; }));
  column(ws, "wind_reinits", of([](const LogRow& r) { return r.diag.wind_reinits; }));
  column(ws, "wind_status", of([](const LogRow& r) { return static_cast<int>(r.diag.wind); }));
  column(ws, "airspeed_status", of([](const LogRow& r) { return static_cast<int>(r.diag.airspeed); }));
  column(ws, "sideslip_status", of([](const LogRow& r) { return static_cast<int>(r.diag.sideslip); }));
  column(ws, "gnss_status", of([](const LogRow& r) { return static_cast<int>(r.diag.gnss); }));
  column(ws, "airspeed_fault", of([](const LogRow& r) { return r.diag.airspeed_fault ? 1 : 0; }));

  const auto& truth = topic("leeway_truth", end_t,
                            {"timestamp", "x", "y", "z", "windspeed_north", "windspeed_east", "windspeed_down", "cross_track"});
  column(truth, "x", of([](const LogRow& r) { return r.north; }));
  column(truth, "y", of([](const LogRow& r) { return r.east; }));
  column(truth, "z", of([](const LogRow& r) { return -r.alt; }));
  column(truth, "windspeed_north", of([](const LogRow& r) { return r.true_wind_n; }));
  column(truth, "windspeed_east", of([](const LogRow& r) { return r.true_wind_e; }));
  column(truth, "windspeed_down", of([](const LogRow& r) { return r.true_wind_d; }));
  column(truth, "cross_track", of([](const LogRow& r) { return r.xtrack_true; }));

  // Logged strings, in time order: the fault's onset and clearance at their times, each
  // segment switch at its step, the wind source's verdicts on the Pitot.
  std::vector<std::string> expected;
  std::size_t switches = 0, verdicts = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (i == 0 || rows[i].segment != rows[i - 1].segment) ++switches;
    if (rows[i].diag.airspeed_fault != (i > 0 && rows[i - 1].diag.airspeed_fault)) ++verdicts;
  }
  std::size_t seen_switches = 0, seen_verdicts = 0;
  std::uint64_t last = 0;
  for (const auto& m : log.messages) {
    CHECK(m.timestamp >= last);
    last = m.timestamp;
    if (m.text.rfind("segment ", 0) == 0) ++seen_switches;
    if (m.text.rfind("wind source: airspeed sensor", 0) == 0) ++seen_verdicts;
  }
  CHECK(seen_switches == switches);
  CHECK(seen_verdicts == verdicts);
  CHECK(verdicts >= 1);  // the WindEkf declares the drifting Pitot faulty (docs/faults.md)
  const auto find_message = [&](const std::string& text) -> const ulog::LoggedMessage* {
    for (const auto& m : log.messages) {
      if (m.text == text) return &m;
    }
    return nullptr;
  };
  const ulog::LoggedMessage* onset = find_message("fault injected: Pitot drifting to zero");
  const ulog::LoggedMessage* clear = find_message("fault cleared: Pitot drifting to zero");
  REQUIRE(onset != nullptr);
  REQUIRE(clear != nullptr);
  CHECK(onset->timestamp == 60000000);
  CHECK(onset->level == '4');
  CHECK(clear->timestamp == 90000000);
  CHECK(clear->level == '6');

  // A sync message at the first sample and at the first sample of every later second.
  std::set<std::uint64_t> seconds;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    seconds.insert(step_t[i] / 1000000);
    seconds.insert(end_t[i] / 1000000);
  }
  CHECK(log.stats.syncs == seconds.size());
  CHECK(log.stats.unknown_messages == 0);
}

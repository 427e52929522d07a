// The ULog writer: a tiny file compared byte by byte with one laid out by hand from the PX4
// v1.14 spec, misuse rejected, a closed-loop run written as .ulg and read back through the
// ULog reader (every topic, field, sample count, timestamp and value as the run logged it),
// and the replay's ULog mapping on such a run, against the simulation's true wind.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "faults.hpp"
#include "flight_log.hpp"
#include "leeway/core/angles.hpp"
#include "leeway/core/rotation.hpp"
#include "runner.hpp"
#include "ulog.hpp"
#include "ulog_writer.hpp"
#include "wind_replay.hpp"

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
    CHECK(w.offset() == 16 + 43 + 53 + 26 + 16 + 7 + 17 + 14 + 11);  // the messages below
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
  CHECK_THROWS_WITH(w.data(id, UlogRecord().u64(5).f32(0)),
                    Catch::Contains("misuse.ulg: offset ") && Catch::Contains("'x'") &&
                        Catch::Contains("does not increase"));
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
                          {"timestamp", "true_airspeed_m_s", "airspeed_sensor_measurement_valid",
                           "selected_airspeed_index"});
  column(asp, "true_airspeed_m_s",
         of([](const LogRow& r) { return r.readings.airspeed_valid ? r.readings.airspeed : std::nan(""); }));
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

  const auto& wind =
      topic("wind", step_t, {"timestamp", "windspeed_north", "windspeed_east", "variance_north", "variance_east"});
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
                            {"timestamp", "x", "y", "z", "windspeed_north", "windspeed_east", "windspeed_down",
                             "cross_track"});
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

TEST_CASE("ulog_writer: end to end, the replay's ULog mapping on a simulated run against its true wind", "[loop][ulog]") {
  // gentle: 4 m/s wind turning slowly, light turbulence, the PX4-class sensors (docs/scenarios.md).
  Scenario sc = make_scenario("gentle");
  sc.duration = 400;
  std::vector<LogRow> rows;
  const RunConfig cfg = table_config("gentle", GuidanceLaw::npfg, WindSource::px4_ekf2, 3);
  run(sc, cfg, &rows);
  const std::string path = out_path("gentle_npfg_px4_ekf2_seed3.ulg");
  write_run_ulog(path, UlogRun{&sc, cfg.guidance, cfg.wind, cfg.seed}, rows);

  const FlightLog f = load_ulog(path);
  const ulog::Log lg = ulog::read(path, {"vehicle_attitude", "leeway_truth", "leeway_guidance"});
  const ulog::TopicData* att = lg.find("vehicle_attitude");
  const ulog::TopicData* truth = lg.find("leeway_truth");
  const ulog::TopicData* guid = lg.find("leeway_guidance");
  REQUIRE(att != nullptr);
  REQUIRE(truth != nullptr);
  REQUIRE(guid != nullptr);
  REQUIRE(f.has_airspeed);
  REQUIRE(f.has_autopilot_wind);
  // The replay's 5 Hz grid starts at the first attitude sample; every grid time is a step
  // time (10 Hz), and the truth at a step time is the one logged at the end of the step before.
  const std::uint64_t t0 = att->timestamp.front();
  std::map<std::uint64_t, std::size_t> truth_at, step_at;
  for (std::size_t k = 0; k < truth->timestamp.size(); ++k) truth_at[truth->timestamp[k]] = k;
  for (std::size_t k = 0; k < guid->timestamp.size(); ++k) step_at[guid->timestamp[k]] = k;

  // The raw triangle's error is the air data's. Measured TAS = (1 + s) V + b (Pitot scale
  // error s, offset b) along the measured heading, the true one turned by the heading bias d,
  // and tilted by the measured pitch; the true air velocity is V along the true heading, level
  // on a survey line. In the measured heading's frame, triangle - true wind is then
  //   along: V cos d - TAS cos(pitch),   right: -V sin d,   V = (TAS - b) / (1 + s),
  // plus white noise: GNSS velocity (sigma_v per axis), Pitot (sigma_a) along, heading noise
  // (V sigma_psi) across.
  const auto& sensors = sc.plant.sensors;
  const double s_err = sensors.pitot.scale_error, b_err = sensors.pitot.offset, d_err = sensors.attitude.yaw_bias;
  const WindTrack tri = raw_triangle(f);
  const WindTrack zero = zero_wind(f);
  WindTrack true_wind{"truth", "the simulation's true wind"};
  std::vector<double> along, right, want_along, want_right;
  std::size_t ap_equal = 0;
  double v_sum = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const std::uint64_t t = t0 + static_cast<std::uint64_t>(std::llround(f.t[i] * 1e6));
    const auto k = truth_at.find(t);
    const auto s = step_at.find(t);
    REQUIRE(s != step_at.end());
    // The `wind` topic read back is the autopilot's wind of that step.
    const LogRow& row = rows[s->second];
    if (f.ap_wind_n[i] == f32(row.wind_n) && f.ap_wind_e[i] == f32(row.wind_e)) ++ap_equal;
    const bool have_truth = k != truth_at.end();
    true_wind.n.push_back(have_truth ? truth->column("windspeed_north")[k->second] : std::nan(""));
    true_wind.e.push_back(have_truth ? truth->column("windspeed_east")[k->second] : std::nan(""));
    // Straight survey lines only (in a turn the nose is off the air course by about
    // alpha sin(bank), which the triangle does not model).
    if (!have_truth || guid->column("on_leg")[s->second] != 1 || !f.usable(i)) continue;
    const double en = tri.n[i] - true_wind.n.back(), ee = tri.e[i] - true_wind.e.back();
    const double c = std::cos(f.yaw[i]), sn = std::sin(f.yaw[i]);
    along.push_back(en * c + ee * sn);
    right.push_back(-en * sn + ee * c);
    const double v = (f.tas[i] - b_err) / (1 + s_err);
    want_along.push_back(v * std::cos(d_err) - f.tas[i] * std::cos(f.pitch[i]));
    want_right.push_back(-v * std::sin(d_err));
    v_sum += v;
  }
  CHECK(ap_equal == f.size());
  REQUIRE(along.size() > 500);
  const auto n = static_cast<double>(along.size());
  const auto mean = [n](const std::vector<double>& x) {
    double sum = 0;
    for (double xi : x) sum += xi;
    return sum / n;
  };
  const auto sd = [n](const std::vector<double>& x, double m) {
    double ss = 0;
    for (double xi : x) ss += (xi - m) * (xi - m);
    return std::sqrt(ss / n);
  };
  const double m_along = mean(along), m_right = mean(right), v_mean = v_sum / n;
  const double sd_along = sd(along, m_along), sd_right = sd(right, m_right);
  const double sigma_v = sensors.gnss.velocity_noise_h, sigma_a = sensors.pitot.noise;
  const double white_along = std::hypot(sigma_v, sigma_a);
  const double white_right = std::hypot(sigma_v, v_mean * sensors.attitude.yaw_noise);
  INFO("triangle - true wind on " << n << " line samples: mean along " << m_along << " (model " << mean(want_along)
                                  << "), right " << m_right << " (model " << mean(want_right) << "); sd " << sd_along
                                  << " / " << sd_right << " (white noise " << white_along << " / " << white_right << ")");
  // The spread is the sensors' white noise, within 10 % (turbulence met with the GNSS latency).
  CHECK(sd_along == Approx(white_along).epsilon(0.1));
  CHECK(sd_right == Approx(white_right).epsilon(0.1));
  // The mean is the model's, within 4 standard errors (counting every other sample as
  // independent: the 5 Hz grid on 10 Hz steps).
  CHECK(std::abs(m_along - mean(want_along)) < 4 * sd_along / std::sqrt(n / 2));
  CHECK(std::abs(m_right - mean(want_right)) < 4 * sd_right / std::sqrt(n / 2));

  // The scores: with the air data's model common to every estimator, even the true wind
  // predicts the ground velocity only up to that model's bias; zero wind does worse.
  const double bias = std::hypot(mean(want_along), mean(want_right));
  const Score s_true = prediction_score(f, true_wind, 10, AirModel::common);
  const Score s_zero = prediction_score(f, zero, 10, AirModel::common);
  INFO("H = 10 s: true wind " << s_true.rms << ", zero wind " << s_zero.rms << ", air-data bias " << bias);
  CHECK(s_true.pairs > 500);
  CHECK(s_true.rms > bias);
  CHECK(s_zero.rms > s_true.rms);
  // Against the true wind: px4_ekf2 replayed from the file (5 Hz) errs as the same filter did
  // in the loop (10 Hz, the `wind` topic), within 10 %; every estimator of the replay that
  // uses the Pitot is nearer the truth than zero wind.
  const auto err = [&](const WindTrack& w) { return rms_difference(f, w, true_wind).rms; };
  const std::vector<WindTrack> tracks = all_estimators(f);
  const auto track = [&](const std::string& key) -> const WindTrack& {
    for (const WindTrack& w : tracks) {
      if (w.key == key) return w;
    }
    FAIL("no estimator " << key);
    return tracks.front();
  };
  CHECK(err(track("px4_ekf2")) == Approx(err(track("autopilot"))).epsilon(0.1));
  // Against each other, the two differ by far less than the GNSS velocity noise (0.3 m/s).
  CHECK(rms_difference(f, track("px4_ekf2"), track("autopilot")).rms < 0.1);
  for (const WindTrack& w : tracks) {
    INFO(w.key << ": RMS from the true wind " << err(w));
    CHECK(std::isfinite(err(w)));
    if (w.key != "zero" && w.key != "gnss_only") CHECK(err(w) < err(zero));
  }
}

TEST_CASE("ulog_writer: without an airspeed sensor there is no airspeed_validated", "[loop][ulog]") {
  Scenario sc = make_scenario("no-pitot");
  sc.duration = 60;
  std::vector<LogRow> rows;
  run(sc, RunConfig{"", GuidanceLaw::npfg, WindSource::gnss_only, 2}, &rows);
  const std::string path = out_path("no_pitot.ulg");
  write_run_ulog(path, UlogRun{&sc, GuidanceLaw::npfg, WindSource::gnss_only, 2}, rows);
  const ulog::Log log = ulog::read(path);
  std::vector<std::string> topics, want;
  for (const auto& s : log.subscriptions) topics.push_back(s.topic);
  for (const auto& t : run_ulog_topics()) {
    if (t != "airspeed_validated") want.push_back(t);
  }
  CHECK(topics == want);
  const FlightLog f = load_ulog(path);
  CHECK_FALSE(f.has_airspeed);
  CHECK(f.size() > 200);
}

#include "ulog_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "leeway/core/angles.hpp"
#include "leeway/core/rotation.hpp"
#include "leeway/version.hpp"
#include "csv.hpp"

namespace leeway::loop {
namespace {

// The basic types a record writes: the ULog type name, its letter in UlogRecord::types() and
// its size in bytes.
struct BasicType {
  const char* name;
  char letter;
  std::size_t size;
};
constexpr BasicType kTypes[] = {{"uint64_t", 'Q', 8}, {"int32_t", 'i', 4}, {"uint8_t", 'B', 1},
                                {"int8_t", 'b', 1},   {"bool", '?', 1},    {"float", 'f', 4}};

const BasicType* basic_type(const std::string& name) {
  for (const BasicType& t : kTypes) {
    if (name == t.name) return &t;
  }
  return nullptr;
}

// Names as the spec allows them: field names of [a-zA-Z0-9_], message and key names also '-' and '/'.
bool valid_name(const std::string& s, bool field) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [field](char c) {
    const bool alnum = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    return alnum || (!field && (c == '-' || c == '/'));
  });
}

void append_le(std::vector<std::uint8_t>& b, std::uint64_t v, int size) {
  for (int i = 0; i < size; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

void append_text(std::vector<std::uint8_t>& b, const std::string& s) { b.insert(b.end(), s.begin(), s.end()); }

std::uint64_t float_bits(float f) {
  std::uint32_t u = 0;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

constexpr std::uint8_t kMagic[8] = {0x55, 0x4c, 0x6f, 0x67, 0x01, 0x12, 0x35, 0x01};  // "ULog" 01 12 35, version 1
constexpr std::uint8_t kSyncMagic[8] = {0x2F, 0x73, 0x13, 0x20, 0x25, 0x0C, 0xBB, 0x12};

}  // namespace

UlogRecord& UlogRecord::u64(std::uint64_t v) { return put(v, 8, 'Q'); }
UlogRecord& UlogRecord::i32(std::int32_t v) { return put(static_cast<std::uint32_t>(v), 4, 'i'); }
UlogRecord& UlogRecord::u8(std::uint8_t v) { return put(v, 1, 'B'); }
UlogRecord& UlogRecord::i8(std::int8_t v) { return put(static_cast<std::uint8_t>(v), 1, 'b'); }
UlogRecord& UlogRecord::boolean(bool v) { return put(v ? 1u : 0u, 1, '?'); }
UlogRecord& UlogRecord::f32(double v) { return put(float_bits(static_cast<float>(v)), 4, 'f'); }
UlogRecord& UlogRecord::put(std::uint64_t bits, int size, char type) {
  append_le(bytes_, bits, size);
  types_.push_back(type);
  return *this;
}

UlogWriter::UlogWriter(const std::string& path, std::uint64_t start_us) : path_(path) {
  out_.open(path, std::ios::binary | std::ios::trunc);
  if (!out_) fail("cannot create the file");
  std::vector<std::uint8_t> header(std::begin(kMagic), std::end(kMagic));
  append_le(header, start_us, 8);
  out_.write(reinterpret_cast<const char*>(header.data()), static_cast<std::streamsize>(header.size()));
  if (!out_) fail("cannot write the header");
  offset_ = header.size();
  // Flag bits: compat_flags[8], incompat_flags[8], appended_offsets[3], all zero.
  message('B', std::vector<std::uint8_t>(40, 0));
}

void UlogWriter::format(const std::string& name, const std::vector<UlogField>& fields) {
  if (data_started_) misuse("format '" + name + "' after the data section started");
  if (!valid_name(name, false) || basic_type(name) != nullptr) misuse("bad format name '" + name + "'");
  if (formats_.count(name) != 0) misuse("format '" + name + "' defined twice");
  if (fields.empty() || fields[0].type != "uint64_t" || fields[0].name != "timestamp" || fields[0].count != 0) {
    misuse("format '" + name + "' must start with 'uint64_t timestamp'");
  }
  Format f;
  std::string text = name + ":";
  for (const UlogField& field : fields) {
    const BasicType* t = basic_type(field.type);
    if (t == nullptr) misuse("format '" + name + "': unsupported type '" + field.type + "'");
    if (!valid_name(field.name, true) || field.name.rfind("_padding", 0) == 0 || field.count < 0) {
      misuse("format '" + name + "': bad field '" + field.name + "'");
    }
    const std::size_t n = field.count > 0 ? static_cast<std::size_t>(field.count) : 1;
    f.types.append(n, t->letter);
    f.logged_size += n * t->size;
    text.append(field.type);
    if (field.count > 0) text.append("[").append(std::to_string(field.count)).append("]");
    text.append(" ").append(field.name).append(";");
  }
  if (f.logged_size % 8 != 0) text.append("uint8_t[").append(std::to_string(8 - f.logged_size % 8)).append("] _padding0;");
  message('F', std::vector<std::uint8_t>(text.begin(), text.end()));
  formats_[name] = f;
}

void UlogWriter::key_value(char type, const std::string& key_type, const std::string& name,
                           const std::vector<std::uint8_t>& value) {
  if (!valid_name(name, false)) misuse("bad key '" + name + "'");
  const std::string key = key_type + " " + name;
  if (key.size() > 255) misuse("key '" + key + "' is longer than 255 characters");
  std::vector<std::uint8_t> body{static_cast<std::uint8_t>(key.size())};
  append_text(body, key);
  body.insert(body.end(), value.begin(), value.end());
  message(type, body);
}

void UlogWriter::info(const std::string& key, const std::string& value) {
  key_value('I', "char[" + std::to_string(value.size()) + "]", key, std::vector<std::uint8_t>(value.begin(), value.end()));
}

void UlogWriter::parameter(const std::string& name, float value) {
  std::vector<std::uint8_t> v;
  append_le(v, float_bits(value), 4);
  key_value('P', "float", name, v);
}

void UlogWriter::parameter(const std::string& name, std::int32_t value) {
  std::vector<std::uint8_t> v;
  append_le(v, static_cast<std::uint32_t>(value), 4);
  key_value('P', "int32_t", name, v);
}

std::uint16_t UlogWriter::subscribe(const std::string& format_name, std::uint8_t multi_id) {
  const auto it = formats_.find(format_name);
  if (it == formats_.end()) misuse("subscription to undefined format '" + format_name + "'");
  if (subscriptions_.size() > std::numeric_limits<std::uint16_t>::max()) misuse("too many subscriptions");
  const auto id = static_cast<std::uint16_t>(subscriptions_.size());
  std::vector<std::uint8_t> body{multi_id};
  append_le(body, id, 2);
  append_text(body, format_name);
  data_started_ = true;
  message('A', body);
  subscriptions_.push_back(Subscription{&it->second, format_name, false, 0});
  return id;
}

void UlogWriter::data(std::uint16_t msg_id, const UlogRecord& record) {
  if (msg_id >= subscriptions_.size()) misuse("data for unknown msg_id " + std::to_string(msg_id));
  Subscription& s = subscriptions_[msg_id];
  if (record.types() != s.format->types) {
    misuse("a record of types '" + record.types() + "' for '" + s.name + "' of types '" + s.format->types + "'");
  }
  std::uint64_t t = 0;
  for (int i = 0; i < 8; ++i) t |= std::uint64_t(record.bytes()[static_cast<std::size_t>(i)]) << (8 * i);
  if (s.any && t <= s.last) {
    misuse("'" + s.name + "': timestamp " + std::to_string(t) + " does not increase (last " + std::to_string(s.last) +
           ")");
  }
  s.any = true;
  s.last = t;
  std::vector<std::uint8_t> body;
  body.reserve(2 + record.bytes().size());
  append_le(body, msg_id, 2);
  body.insert(body.end(), record.bytes().begin(), record.bytes().end());
  message('D', body);
}

void UlogWriter::log(UlogLevel level, std::uint64_t timestamp_us, const std::string& text) {
  std::vector<std::uint8_t> body{static_cast<std::uint8_t>(level)};
  append_le(body, timestamp_us, 8);
  append_text(body, text);
  data_started_ = true;
  message('L', body);
}

void UlogWriter::sync() { message('S', std::vector<std::uint8_t>(std::begin(kSyncMagic), std::end(kSyncMagic))); }

void UlogWriter::close() {
  out_.flush();
  if (!out_) fail("cannot write");
  out_.close();
  if (out_.fail()) fail("cannot close");
}

void UlogWriter::message(char type, const std::vector<std::uint8_t>& body) {
  if (body.size() > std::numeric_limits<std::uint16_t>::max()) {
    misuse(std::string("a '") + type + "' message of " + std::to_string(body.size()) + " bytes (at most 65535)");
  }
  std::vector<std::uint8_t> header;
  append_le(header, body.size(), 2);
  header.push_back(static_cast<std::uint8_t>(type));
  out_.write(reinterpret_cast<const char*>(header.data()), 3);
  out_.write(reinterpret_cast<const char*>(body.data()), static_cast<std::streamsize>(body.size()));
  if (!out_) fail(std::string("cannot write a '") + type + "' message");
  offset_ += 3 + body.size();
}

void UlogWriter::fail(const std::string& what) const {
  throw UlogWriteError(path_ + ": offset " + std::to_string(offset_) + ": " + what);
}

void UlogWriter::misuse(const std::string& what) const {
  throw std::invalid_argument(path_ + ": offset " + std::to_string(offset_) + ": " + what);
}

// ---- a closed-loop run as a .ulg ----

namespace {

enum Topic : std::uint16_t {
  attitude,
  angular_velocity,
  gps,
  airspeed,
  local_position,
  wind,
  gnss_position,
  guidance,
  wind_source,
  truth,
  topic_count
};

// The formats of the run's topics, in Topic order.
const std::vector<std::pair<std::string, std::vector<UlogField>>>& run_formats() {
  const UlogField ts{"uint64_t", "timestamp"};
  auto f = [](const char* name) { return UlogField{"float", name}; };
  static const std::vector<std::pair<std::string, std::vector<UlogField>>> v{
      {"vehicle_attitude", {ts, {"float", "q", 4}}},
      {"vehicle_angular_velocity", {ts, {"float", "xyz", 3}}},
      {"vehicle_gps_position",
       {ts, {"uint64_t", "timestamp_sample"}, f("vel_m_s"), f("vel_n_m_s"), f("vel_e_m_s"), f("vel_d_m_s"), f("cog_rad"),
        {"uint8_t", "fix_type"}, {"bool", "vel_ned_valid"}}},
      {"airspeed_validated",
       {ts, f("true_airspeed_m_s"), {"bool", "airspeed_sensor_measurement_valid"}, {"int8_t", "selected_airspeed_index"}}},
      {"vehicle_local_position",
       {ts, f("x"), f("y"), f("z"), f("vx"), f("vy"), {"bool", "xy_valid"}, {"bool", "z_valid"}, {"bool", "v_xy_valid"}}},
      {"wind", {ts, f("windspeed_north"), f("windspeed_east"), f("variance_north"), f("variance_east")}},
      {"leeway_gnss_position", {ts, {"uint64_t", "timestamp_sample"}, f("x"), f("y"), f("z")}},
      {"leeway_guidance",
       {ts, f("cross_track"), f("roll_setpoint"), f("airspeed_setpoint"), f("course_setpoint"), {"uint8_t", "segment"},
        {"bool", "imaging"}, {"bool", "on_leg"}}},
      {"leeway_wind_source",
       {ts, f("windspeed_down"), f("gnss_silence"), {"int32_t", "gnss_gated"}, {"int32_t", "position_resets"},
        {"int32_t", "wind_reinits"}, {"uint8_t", "wind_status"}, {"uint8_t", "airspeed_status"},
        {"uint8_t", "sideslip_status"}, {"uint8_t", "gnss_status"}, {"bool", "airspeed_fault"}}},
      {"leeway_truth",
       {ts, f("x"), f("y"), f("z"), f("windspeed_north"), f("windspeed_east"), f("windspeed_down"), f("cross_track")}},
  };
  return v;
}

struct Event {
  std::uint64_t time;
  UlogLevel level;
  std::string text;
};

// The scenario's sensor faults as events: onset (warning) and, where it ends, clearance (info).
void fault_events(const Scenario& sc, std::vector<Event>& ev) {
  const auto& fl = sc.plant.sensors.faults;
  auto add = [&](bool on, double start, double end, const std::string& what) {
    if (!on) return;
    ev.push_back({static_cast<std::uint64_t>(sim::to_us(start)), UlogLevel::warning, "fault injected: " + what});
    if (end > start) ev.push_back({static_cast<std::uint64_t>(sim::to_us(end)), UlogLevel::info, "fault cleared: " + what});
  };
  add(fl.pitot == sim::PitotFault::frozen, fl.pitot_start, fl.pitot_end, "Pitot frozen");
  add(fl.pitot == sim::PitotFault::drift_to_zero, fl.pitot_start, fl.pitot_end, "Pitot drifting to zero");
  add(fl.gnss_outage, fl.gnss_outage_start, fl.gnss_outage_end, "GNSS outage");
  add(fl.gnss_jump, fl.gnss_jump_start, fl.gnss_jump_end,
      "GNSS position jump of " + format_general(fl.gnss_jump_offset.norm(), 4) + " m");
  add(fl.heading_step, fl.heading_step_start, fl.heading_step_end,
      "heading bias step of " + format_general(rad_to_deg(fl.heading_step_size), 4) + " deg");
}

std::uint64_t step_time(const LogRow& r) { return static_cast<std::uint64_t>(r.readings.time_us); }
std::uint64_t end_time(const LogRow& r) { return static_cast<std::uint64_t>(std::llround(r.t * 1e6)); }
std::uint8_t code(Status s) { return static_cast<std::uint8_t>(s); }
// The position of a guidance law or wind source in the tools' lists (--help's order).
template <class T>
std::int32_t list_index(const std::vector<T>& list, T v) {
  return static_cast<std::int32_t>(std::find(list.begin(), list.end(), v) - list.begin());
}

}  // namespace

const std::vector<std::string>& run_ulog_topics() {
  static const std::vector<std::string> v = [] {
    std::vector<std::string> names;
    for (const auto& f : run_formats()) names.push_back(f.first);
    return names;
  }();
  return v;
}

void write_run_ulog(const std::string& path, const UlogRun& run, const std::vector<LogRow>& log) {
  if (run.scenario == nullptr) throw std::invalid_argument("write_run_ulog: no scenario");
  const Scenario& sc = *run.scenario;
  UlogWriter w(path, 0);
  for (const auto& f : run_formats()) w.format(f.first, f.second);
  w.info("sys_name", "leeway");
  w.info("ver_sw", LEEWAY_VERSION_STRING);
  w.info("leeway_scenario", sc.name);
  w.info("leeway_guidance", to_string(run.guidance));
  w.info("leeway_wind_source", to_string(run.wind));
  w.info("leeway_seed", std::to_string(run.seed));
  w.parameter("FW_AIRSPD_TRIM", static_cast<float>(sc.airspeed));
  w.parameter("FW_AIRSPD_MAX", static_cast<float>(sc.plant.aircraft.airspeed_max));
  w.parameter("FW_R_LIM", static_cast<float>(rad_to_deg(sc.plant.aircraft.roll_limit)));
  w.parameter("LW_GUIDANCE", list_index(all_guidance_laws(), run.guidance));
  w.parameter("LW_WIND_SRC", list_index(all_wind_sources(), run.wind));
  std::uint16_t id[topic_count] = {};
  for (std::uint16_t t = 0; t < topic_count; ++t) {
    if (t != airspeed || sc.has_pitot) id[t] = w.subscribe(run_formats()[t].first);
  }

  // Events in time order, each written before the first sample at or after its time (none
  // after the last sample: the run did not see them).
  std::vector<Event> events;
  fault_events(sc, events);
  for (std::size_t i = 0; i < log.size(); ++i) {
    const LogRow& r = log[i];
    if (i == 0 || r.segment != log[i - 1].segment) {
      events.push_back({step_time(r), UlogLevel::info,
                        "segment " + std::to_string(r.segment) + ": " + (r.imaging ? "survey line" : "turn-around")});
    }
    const bool was = i > 0 && log[i - 1].diag.airspeed_fault;
    if (r.diag.airspeed_fault != was) {
      events.push_back({step_time(r), r.diag.airspeed_fault ? UlogLevel::warning : UlogLevel::info,
                        r.diag.airspeed_fault ? "wind source: airspeed sensor declared faulty"
                                              : "wind source: airspeed sensor trusted again"});
    }
  }
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.time < b.time; });
  std::size_t next_event = 0;
  std::uint64_t next_sync = 0;
  auto before = [&](std::uint64_t t) {
    while (next_event < events.size() && events[next_event].time <= t) {
      w.log(events[next_event].level, events[next_event].time, events[next_event].text);
      ++next_event;
    }
    if (t >= next_sync) {
      w.sync();
      next_sync = t - t % 1000000 + 1000000;
    }
  };

  for (const LogRow& r : log) {
    const auto& in = r.readings;
    const std::uint64_t t = step_time(r);
    before(t);
    const Quaternion<double> q = quat_from_euler(in.attitude);
    w.data(id[attitude], UlogRecord().u64(t).f32(q.w()).f32(q.x()).f32(q.y()).f32(q.z()));
    w.data(id[angular_velocity],
           UlogRecord().u64(t).f32(in.body_rates(0)).f32(in.body_rates(1)).f32(in.body_rates(2)));
    if (in.gnss_fresh) {
      const auto& v = in.gnss_velocity;
      const auto sample = static_cast<std::uint64_t>(in.gnss_time_of_validity_us);
      w.data(id[gps], UlogRecord()
                          .u64(t)
                          .u64(sample)
                          .f32(std::hypot(v(0), v(1)))
                          .f32(v(0))
                          .f32(v(1))
                          .f32(v(2))
                          .f32(std::atan2(v(1), v(0)))
                          .u8(in.gnss_valid ? 3 : 0)
                          .boolean(in.gnss_valid));
      w.data(id[gnss_position],
             UlogRecord().u64(t).u64(sample).f32(in.gnss_position(0)).f32(in.gnss_position(1)).f32(in.gnss_position(2)));
    }
    if (sc.has_pitot) {
      w.data(id[airspeed], UlogRecord()
                               .u64(t)
                               .f32(in.airspeed_valid ? in.airspeed : std::numeric_limits<double>::quiet_NaN())
                               .boolean(in.airspeed_valid)
                               .i8(in.airspeed_valid ? 1 : -1));
    }
    w.data(id[local_position], UlogRecord()
                                   .u64(t)
                                   .f32(r.own_north)
                                   .f32(r.own_east)
                                   .f32(-in.baro_altitude)
                                   .f32(r.velocity(0))
                                   .f32(r.velocity(1))
                                   .boolean(true)
                                   .boolean(in.baro_valid)
                                   .boolean(true));
    w.data(id[wind],
           UlogRecord().u64(t).f32(r.wind_n).f32(r.wind_e).f32(r.wind_variance(0)).f32(r.wind_variance(1)));
    w.data(id[guidance], UlogRecord()
                             .u64(t)
                             .f32(r.xtrack_own)
                             .f32(r.roll_cmd)
                             .f32(r.airspeed_cmd)
                             .f32(r.course_cmd)
                             .u8(static_cast<std::uint8_t>(r.segment))
                             .boolean(r.imaging != 0)
                             .boolean(r.on_leg != 0));
    const auto& d = r.diag;
    w.data(id[wind_source], UlogRecord()
                                .u64(t)
                                .f32(r.wind_d)
                                .f32(d.gnss_silence)
                                .i32(d.gnss_gated)
                                .i32(d.position_resets)
                                .i32(d.wind_reinits)
                                .u8(code(d.wind))
                                .u8(code(d.airspeed))
                                .u8(code(d.sideslip))
                                .u8(code(d.gnss))
                                .boolean(d.airspeed_fault));
    const std::uint64_t te = end_time(r);
    before(te);
    w.data(id[truth], UlogRecord()
                          .u64(te)
                          .f32(r.north)
                          .f32(r.east)
                          .f32(-r.alt)
                          .f32(r.true_wind_n)
                          .f32(r.true_wind_e)
                          .f32(r.true_wind_d)
                          .f32(r.xtrack_true));
  }
  w.close();
}

}  // namespace leeway::loop

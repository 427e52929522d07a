#include "flight_log.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>

#include "csv.hpp"
#include "leeway/core/rotation.hpp"
#include "ulog.hpp"

namespace leeway::loop {

bool FlightLog::scored_inputs(std::size_t i) const {
  return std::isfinite(gps_vn[i]) && std::isfinite(gps_ve[i]) && std::isfinite(pitch[i]) && std::isfinite(yaw[i]) &&
         (!has_airspeed || std::isfinite(tas[i]));
}

bool FlightLog::usable(std::size_t i) const {
  if (fault[i] != 0 || !scored_inputs(i)) return false;
  if (has_airspeed) return tas[i] > 5.0;
  return std::hypot(gps_vn[i], gps_ve[i]) > 5.0;
}

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

// Throws unless `t` increases strictly; rows are named as in the file (header = row 1; a
// ULog topic's samples from 1), times with `digits` significant digits.
void require_increasing(const std::vector<double>& t, const std::string& file, const std::string& column, int digits,
                        const char* row = "row", std::size_t first_row = 2) {
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!(t[i] > t[i - 1])) {
      std::string what = file;
      what += ": time does not increase at ";
      what += row;
      what += ' ';
      what += std::to_string(i + first_row);
      what += " (";
      what += column;
      what += ' ';
      what += format_general(t[i], digits);
      what += " after ";
      what += format_general(t[i - 1], digits);
      what += ')';
      throw CsvError(what);
    }
  }
}

// A missing sample (NaN) takes the latest valid one if it is at most `age` older; the others stay NaN.
MissingSamples hold_missing(std::vector<double>& v, const std::vector<double>& t, double age, const std::string& name) {
  MissingSamples m{name, 0, v.size(), 0};
  double last_t = 0, last_v = kNaN;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (std::isfinite(v[i])) {
      last_t = t[i];
      last_v = v[i];
      continue;
    }
    ++m.missing;
    if (std::isfinite(last_v) && t[i] - last_t <= age) {
      v[i] = last_v;
    } else {
      ++m.skipped;
    }
  }
  return m;
}

// The nominal step and the scoring segments, once every signal is in. The nominal step is the
// mean step of the runs of rows between gaps (above max_gap_s): on a log without a gap,
// (t_last - t_first) / (rows - 1).
void finish(FlightLog& f) {
  const std::size_t n = f.size();
  double span = 0;
  std::size_t steps = 0, start = 0;
  for (std::size_t i = 1; i <= n; ++i) {
    if (i < n && f.t[i] - f.t[i - 1] <= f.options.max_gap_s) continue;
    span += f.t[i - 1] - f.t[start];
    steps += i - 1 - start;
    start = i;
  }
  f.dt = steps > 0 ? span / static_cast<double>(steps) : (f.t.back() - f.t.front()) / static_cast<double>(n - 1);
  f.segment.assign(f.size(), 0);
  int seg = 0;
  double last = kNaN;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f.scored_inputs(i)) {
      if (std::isfinite(last) && f.t[i] - last > f.options.max_gap_s) ++seg;
      last = f.t[i];
    }
    f.segment[i] = seg;
  }
}
}  // namespace

FlightLog load_alfa(const std::string& path, const ReadOptions& options) {
  const CsvTable t = CsvTable::read(path);
  FlightLog f;
  f.name = stem(path);
  f.options = options;
  f.t = t.numbers("t_s");
  require_increasing(f.t, path, "t_s", 10);
  auto column = [&](const char* name) {
    std::vector<double> v = t.samples(name);
    f.missing.push_back(hold_missing(v, f.t, options.max_sample_age_s, name));
    return v;
  };
  const auto aspd = column("aspd_meas");
  const std::pair<std::vector<double>*, const char*> columns[] = {
      {&f.roll, "roll"},     {&f.pitch, "pitch"},   {&f.yaw, "yaw"},   {&f.p, "p"},
      {&f.q, "q"},           {&f.r, "r"},           {&f.gps_vn, "gps_vn"}, {&f.gps_ve, "gps_ve"},
      {&f.vd, "ekf_vd"},     {&f.alt, "alt"},       {&f.ap_wind_n, "wind_n"}, {&f.ap_wind_e, "wind_e"}};
  for (const auto& [target, name] : columns) *target = column(name);
  const auto fault = column("fault");
  f.tas.resize(aspd.size());
  f.fault.resize(fault.size());
  double max_aspd = 0;
  for (std::size_t i = 0; i < aspd.size(); ++i) {
    f.tas[i] = 1.02 * aspd[i];
    f.fault[i] = fault[i] == 0.0 ? 0 : 1;  // NaN (unknown): not scored
    if (std::isfinite(aspd[i])) max_aspd = std::max(max_aspd, aspd[i]);
  }
  f.has_airspeed = max_aspd > 1.0;
  f.has_autopilot_wind = true;
  if (f.size() < 2) throw CsvError(path + ": fewer than two rows");
  finish(f);
  return f;
}

namespace {
// A topic instance as the px4 mapping reads it, from a ulog2csv file or from a .ulg.
struct Topic {
  std::string name;   // the topic
  std::string label;  // what it was read from: the CSV file, or the topic and its instance
  std::vector<double> t;  // [s], strictly increasing
  std::function<bool(const std::string&)> has;                     // a field exists
  std::function<std::vector<double>(const std::string&)> samples;  // a field, NaN where missing
};

// Where the px4 mapping finds its topics: the instances of a topic, each read on demand.
class TopicSource {
 public:
  virtual ~TopicSource() = default;
  virtual std::vector<int> instances(const std::string& topic) const = 0;
  virtual Topic get(const std::string& topic, int instance) const = 0;
  // The error for a required signal none of whose topics has two samples.
  [[noreturn]] virtual void missing(const std::vector<std::string>& topics) const = 0;
};

std::string joined(const std::vector<std::string>& names, const char* sep) {
  std::string s;
  for (const auto& n : names) s.append(s.empty() ? "" : sep).append(n);
  return s;
}

// The ulog2csv files of one log: <dir>/<head><topic>_<instance>.csv.
class CsvTopics : public TopicSource {
 public:
  CsvTopics(std::filesystem::path dir, std::string head) : dir_(std::move(dir)), head_(std::move(head)) {}
  std::string file(const std::string& topic, int instance) const {
    return (dir_ / (head_ + topic + "_" + std::to_string(instance) + ".csv")).string();
  }
  std::vector<int> instances(const std::string& topic) const override {
    std::vector<int> out;
    for (int k = 0; k < 10; ++k) {
      if (std::filesystem::exists(file(topic, k))) out.push_back(k);
    }
    return out;
  }
  Topic get(const std::string& topic, int instance) const override {
    const std::string path = file(topic, instance);
    auto table = std::make_shared<CsvTable>(CsvTable::read(path));
    Topic tp{topic, std::filesystem::path(path).filename().string(), table->numbers("timestamp"),
             [table](const std::string& field) { return table->has(field); },
             [table](const std::string& field) { return table->samples(field); }};
    require_increasing(tp.t, path, "timestamp", 17);  // microseconds: every digit
    for (double& v : tp.t) v *= 1e-6;
    return tp;
  }
  [[noreturn]] void missing(const std::vector<std::string>& topics) const override {
    throw CsvError(file(topics.front(), 0) + ": missing file (px4 mapping; or " + joined(topics, ", ") +
                   " with two rows or more)");
  }

 private:
  std::filesystem::path dir_;
  std::string head_;
};

// A .ulg read by the ULog reader, only the topics the mapping uses kept.
class UlogTopics : public TopicSource {
 public:
  UlogTopics(const std::string& path, const std::vector<std::string>& topics, const ulog::ReaderOptions& options)
      : path_(path), log_(std::make_shared<ulog::Log>(ulog::read(path, ulog::TopicFilter(topics), options))) {}
  const ulog::Log& log() const { return *log_; }
  std::vector<int> instances(const std::string& topic) const override {
    std::vector<int> out;
    for (const auto& d : log_->topics) {
      if (d.subscription.topic == topic) out.push_back(d.subscription.multi_id);
    }
    return out;
  }
  Topic get(const std::string& topic, int instance) const override {
    const ulog::TopicData* d = log_->find(topic, instance);
    const std::string label = topic + " instance " + std::to_string(instance);
    Topic tp{topic, label, {}, [d](const std::string& field) { return d->subscription.find(field) >= 0; },
             [d, where = path_ + ": " + label](const std::string& field) {
               if (d->subscription.find(field) < 0) throw std::runtime_error(where + ": no field '" + field + "'");
               return d->column(field);
             }};
    tp.t.reserve(d->timestamp.size());
    for (const std::uint64_t us : d->timestamp) tp.t.push_back(static_cast<double>(us));
    require_increasing(tp.t, path_ + ": " + label, "timestamp", 17, "sample", 1);
    for (double& v : tp.t) v *= 1e-6;
    return tp;
  }
  [[noreturn]] void missing(const std::vector<std::string>& topics) const override {
    throw std::runtime_error(path_ + ": no " + joined(topics, " or ") + " with two samples or more (ulog mapping)");
  }

 private:
  std::string path_;
  std::shared_ptr<const ulog::Log> log_;
};

// The first of `topics` (in order of preference) that has an instance with two samples or
// more, its lowest such instance; false when none has.
bool choose(const TopicSource& src, const std::vector<std::string>& topics, Topic& out) {
  for (const auto& name : topics) {
    for (const int k : src.instances(name)) {
      Topic tp = src.get(name, k);
      if (tp.t.size() >= 2) {
        out = std::move(tp);
        return true;
      }
    }
  }
  return false;
}

// A topic's valid samples of some fields (all finite, and `valid(row)` where given), and where
// a grid time falls among them.
struct Signal {
  std::vector<double> t;
  std::vector<std::vector<double>> v;  // per field
  std::size_t count = 0;               // index of its entry in FlightLog::missing
  bool present = false;                // read from a topic (else every value is missing)
  // Set by at(): the samples around the grid time and the weight of the later one.
  std::size_t a = 0, b = 0;
  double wb = 0;
  bool ok = false;

  // Interpolated between the valid samples around x when both are within `age` of it, else
  // the latest valid sample within `age`, else missing (ok == false, counted as skipped).
  void at(double x, double age, std::vector<MissingSamples>& missing) {
    ok = false;
    if (!present) return;
    const auto j = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), x) - t.begin());
    ok = j > 0 && x - t[j - 1] <= age;
    if (!ok) {
      ++missing[count].skipped;
      return;
    }
    a = b = j - 1;
    wb = 0;
    if (j < t.size() && t[j] - x <= age) {
      b = j;
      wb = (x - t[a]) / (t[b] - t[a]);
    }
  }
  double value(std::size_t field) const { return ok ? v[field][a] + wb * (v[field][b] - v[field][a]) : kNaN; }
};

Signal valid_samples(const Topic& tp, const std::vector<std::string>& fields, std::vector<MissingSamples>& missing,
                     const std::function<bool(std::size_t)>& valid = {}) {
  std::vector<std::vector<double>> cols;
  cols.reserve(fields.size());
  for (const auto& field : fields) cols.push_back(tp.samples(field));
  missing.push_back({tp.name + "." + joined(fields, "/"), 0, tp.t.size(), 0});
  Signal s;
  s.count = missing.size() - 1;
  s.present = true;
  s.v.resize(fields.size());
  for (std::size_t r = 0; r < tp.t.size(); ++r) {
    bool ok = !valid || valid(r);
    for (const auto& c : cols) ok = ok && std::isfinite(c[r]);
    if (!ok) {
      ++missing.back().missing;
      continue;
    }
    s.t.push_back(tp.t[r]);
    for (std::size_t k = 0; k < cols.size(); ++k) s.v[k].push_back(cols[k][r]);
  }
  return s;
}

// The topics of the px4 mapping, in order of preference for each signal.
const std::vector<std::string> kAttitude = {"vehicle_attitude"};
const std::vector<std::string> kGnss = {"vehicle_gps_position", "sensor_gps"};
const std::vector<std::string> kAirspeed = {"airspeed_validated", "airspeed"};
const std::vector<std::string> kWind = {"wind", "airspeed_wind", "wind_estimate"};
const std::vector<std::string> kPosition = {"vehicle_local_position"};
const std::vector<std::string> kRates = {"vehicle_angular_velocity"};

// The px4 mapping on either source (docs/replay.md): the topics chosen, their valid samples
// resampled onto a 5 Hz grid over the attitude's time span.
FlightLog map_px4(const TopicSource& src, const std::string& name, const ReadOptions& options) {
  FlightLog f;
  f.name = name;
  f.options = options;
  f.dt = 0.2;
  Topic att, gps, aspd, wind, lpos, rate;
  if (!choose(src, kAttitude, att)) src.missing(kAttitude);
  if (!choose(src, kGnss, gps)) src.missing(kGnss);
  const bool have_aspd = choose(src, kAirspeed, aspd), have_wind = choose(src, kWind, wind);
  const bool have_lpos = choose(src, kPosition, lpos), have_rates = choose(src, kRates, rate);
  const auto used = [&](const char* signal, bool have, const Topic& tp) {
    f.sources.push_back(std::string(signal) + ": " +
                        (have ? tp.label + ", " + std::to_string(tp.t.size()) + " samples" : std::string("none")));
  };
  used("attitude", true, att);
  used("GNSS velocity", true, gps);
  used("airspeed", have_aspd, aspd);
  used("autopilot wind", have_wind, wind);
  used("altitude", have_lpos, lpos);
  used("body rates", have_rates, rate);

  Signal q = valid_samples(att, {"q[0]", "q[1]", "q[2]", "q[3]"}, f.missing);
  // GNSS velocity valid when vel_ned_valid and fix_type >= 3 (a 3-D fix; the fix_type codes of
  // PX4's msg/vehicle_gps_position.msg, carried on in msg/SensorGps.msg to v1.14; docs/px4.md).
  auto column_if = [](const Topic& tp, const char* field) {
    return tp.has(field) ? tp.samples(field) : std::vector<double>();
  };
  const std::vector<double> ned_valid = column_if(gps, "vel_ned_valid"), fix = column_if(gps, "fix_type");
  Signal vel = valid_samples(gps, {"vel_n_m_s", "vel_e_m_s", "vel_d_m_s"}, f.missing, [&](std::size_t r) {
    return (ned_valid.empty() || ned_valid[r] != 0.0) && (fix.empty() || fix[r] >= 3.0);
  });
  Signal tas, wnd, z, rates;
  if (have_aspd) {
    // selected_airspeed_index (PX4 v1.14 msg/AirspeedValidated.msg): -1 airspeed invalid (the
    // airspeeds then NaN), 0 ground speed minus the wind estimate (never an input to a wind
    // estimator: docs/px4.md), 1-3 a sensor.
    const std::vector<double> selected = column_if(aspd, "selected_airspeed_index");
    tas = valid_samples(aspd, {"true_airspeed_m_s"}, f.missing,
                        [&](std::size_t r) { return selected.empty() || selected[r] >= 1.0; });
  }
  if (have_wind) wnd = valid_samples(wind, {"windspeed_north", "windspeed_east"}, f.missing);
  if (have_lpos) z = valid_samples(lpos, {"z"}, f.missing);
  if (have_rates) rates = valid_samples(rate, {"xyz[0]", "xyz[1]", "xyz[2]"}, f.missing);

  const double t0 = att.t.front(), t1 = att.t.back(), age = options.max_sample_age_s;
  const auto n = static_cast<std::size_t>(std::floor((t1 - t0) / f.dt + 1e-6)) + 1;
  double max_tas = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ti = t0 + f.dt * static_cast<double>(i);
    for (Signal* s : {&q, &vel, &tas, &wnd, &z, &rates}) s->at(ti, age, f.missing);
    // Quaternions: interpolate componentwise (samples are close), then normalize.
    Euler<double> e{kNaN, kNaN, kNaN};
    Quaternion<double> qn;
    if (q.ok && normalized(Quaternion<double>(q.value(0), q.value(1), q.value(2), q.value(3)), qn) == Status::ok) {
      e = euler_from_quat(qn);
    }
    f.t.push_back(ti - t0);
    f.roll.push_back(e.roll);
    f.pitch.push_back(e.pitch);
    f.yaw.push_back(e.yaw);
    f.gps_vn.push_back(vel.value(0));
    f.gps_ve.push_back(vel.value(1));
    f.vd.push_back(vel.value(2));
    f.tas.push_back(tas.value(0));
    if (std::isfinite(f.tas.back())) max_tas = std::max(max_tas, f.tas.back());
    f.ap_wind_n.push_back(wnd.value(0));
    f.ap_wind_e.push_back(wnd.value(1));
    f.alt.push_back(-z.value(0));
    f.p.push_back(have_rates ? rates.value(0) : 0.0);
    f.q.push_back(have_rates ? rates.value(1) : 0.0);
    f.r.push_back(have_rates ? rates.value(2) : 0.0);
    f.fault.push_back(0);
  }
  if (f.size() < 2) throw CsvError(att.label + ": spans less than one grid step");
  f.has_airspeed = max_tas > 1.0;
  f.has_autopilot_wind = have_wind;
  finish(f);
  return f;
}
}  // namespace

FlightLog load_px4(const std::string& path, const ReadOptions& options) {
  // Longer names first: a file of one log may be named after the topic alone.
  static const char* topics[] = {"vehicle_attitude", "vehicle_gps_position", "sensor_gps",
                                 "vehicle_local_position", "airspeed_validated", "airspeed_wind", "airspeed",
                                 "wind_estimate", "wind", "vehicle_angular_velocity"};
  const std::filesystem::path p = std::filesystem::absolute(path);
  const std::string file = p.filename().string();
  std::string head;
  bool found = false;
  for (const char* topic : topics) {
    const std::string key = std::string("_") + topic + "_";
    const auto at = file.rfind(key);
    if (at != std::string::npos) {
      head = file.substr(0, at + 1);
      found = true;
      break;
    }
    if (file.rfind(std::string(topic) + "_", 0) == 0) {
      found = true;
      break;
    }
  }
  if (!found) throw CsvError(path + ": not a ulog2csv topic file (<log>_<topic>_0.csv)");
  const std::string name = head.empty() ? p.parent_path().filename().string() : head.substr(0, head.size() - 1);
  return map_px4(CsvTopics(p.parent_path(), head), name, options);
}

FlightLog load_ulog(const std::string& path, const ReadOptions& options) {
  std::vector<std::string> topics;
  for (const auto* list : {&kAttitude, &kGnss, &kAirspeed, &kWind, &kPosition, &kRates})
    topics.insert(topics.end(), list->begin(), list->end());
  ulog::ReaderOptions reading;
  reading.allow_truncated_end = true;
  const UlogTopics src(path, topics, reading);
  FlightLog f = map_px4(src, stem(path), options);
  if (src.log().stats.truncated_at != 0) {
    f.sources.push_back("file cut off at byte " + std::to_string(src.log().stats.truncated_at) +
                        " (a message written in part): read up to it");
  }
  return f;
}

FlightLog load_flight(const std::string& path, const std::string& mapping, const ReadOptions& options) {
  if (mapping == "alfa") return load_alfa(path, options);
  if (mapping == "px4") return load_px4(path, options);
  if (mapping == "ulog") return load_ulog(path, options);
  throw CsvError("unknown mapping '" + mapping + "' (alfa, px4 or ulog)");
}

std::string missing_summary(const FlightLog& f) {
  std::string s;
  for (const auto& m : f.missing) {
    if (m.missing == 0 && m.skipped == 0) continue;
    s += "- " + m.signal + ": " + std::to_string(m.missing) + " of " + std::to_string(m.read) +
         " samples missing or invalid; rows skipped: " + std::to_string(m.skipped) + "\n";
  }
  const std::string age = format_general(f.options.max_sample_age_s, 6);
  s = s.empty() ? std::string("missing samples: none\n")
                : "missing samples (a row without one takes the latest valid sample at most " + age +
                      " s old, else the estimators skip it):\n" + s;
  s += "scoring segments: " + std::to_string(f.segments()) + " (a gap above " + format_general(f.options.max_gap_s, 6) +
       " s between rows with GNSS velocity, attitude and airspeed ends one)\n";
  return s;
}

}  // namespace leeway::loop

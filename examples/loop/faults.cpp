#include "faults.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "leeway/core/angles.hpp"

namespace leeway::loop {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kFaultSegment = 9;         // the fourth survey line of the survey rectangle
constexpr double kOnsetIntoLine = 20;    // [s] after entering it
constexpr double kHorizon = 560;         // [s] flown per run (the onset is near 320-340 s)
constexpr double kGnssTimeout = 1;       // [s] without a fresh fix: a problem
constexpr double kPersist = 1;           // [s] a problem must last to count as a flag
constexpr double kFlagWindowAfter = 10;  // [s] after clearance in which a flag still counts
constexpr double kFalseFlagFrom = 0;     // [s] from which a flag before the onset is a false one
constexpr double kAfterWindow = 60;      // [s]
constexpr double kRecoveryWindow = 5;    // [s] moving RMS
constexpr double kRecoveryRatio = 1.2;

double rms(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

// The entry time of the fault segment in a fault-free log.
double fault_segment_entry(const std::vector<LogRow>& log) {
  for (const auto& r : log) {
    if (r.segment == kFaultSegment) return r.t;
  }
  throw std::logic_error("the run never reached the fourth survey line");
}

FaultRunResult score(const std::string& fault, std::uint64_t seed, double onset, double clear,
                     const std::vector<LogRow>& log, const std::vector<LogRow>& twin, const RunResult& rr) {
  FaultRunResult f;
  f.fault = fault;
  f.seed = seed;
  f.onset = onset;
  f.clear = clear;
  f.all_finite = rr.all_finite;
  f.rejections = rr.autopilot_rejections;
  const double eps = 1e-6;
  auto windows = [&](const std::vector<LogRow>& l, double& during, double& after) {
    during = after = 0;
    for (const auto& r : l) {
      if (r.t >= onset - eps && r.t <= clear + eps) during = std::max(during, std::abs(r.xtrack_true));
      if (r.t > clear + eps && r.t <= clear + kAfterWindow + eps && r.on_leg) after = std::max(after, std::abs(r.xtrack_true));
    }
  };
  windows(log, f.max_during, f.max_after);
  windows(twin, f.nominal_max_during, f.nominal_max_after);

  std::vector<double> pre;
  for (const auto& r : log) {
    if (r.t >= 30 && r.t < onset - eps && r.on_leg) pre.push_back(r.xtrack_true);
  }
  f.pre_fault_rms = rms(pre);

  // Flags: stretches of consecutive steps with a reported problem.
  double stretch_start = kNaN, last_t = -1;
  auto close_stretch = [&](double end) {
    if (std::isnan(stretch_start) || end - stretch_start < kPersist - eps) return;
    if (stretch_start >= kFalseFlagFrom && stretch_start < onset - eps) f.false_flag = true;
    if (!f.flagged && stretch_start >= onset - eps && stretch_start <= clear + kFlagWindowAfter + eps) {
      f.flagged = true;
      f.flag_latency = stretch_start - onset;
    }
  };
  for (const auto& r : log) {
    const bool problem = r.diag.sensor_problem(kGnssTimeout);
    const bool contiguous = r.t - last_t < 0.15;
    if (problem && (std::isnan(stretch_start) || !contiguous)) {
      if (!std::isnan(stretch_start)) close_stretch(last_t);
      stretch_start = r.t;
    } else if (!problem && !std::isnan(stretch_start)) {
      close_stretch(last_t);
      stretch_start = kNaN;
    }
    last_t = r.t;
  }
  close_stretch(last_t);
  if (!f.flagged) f.flag_latency = kNaN;

  // Recovery: the first time after clearance at which the last 5 s of leg samples have an RMS
  // within 1.2x the pre-fault deviation.
  f.recovery_time = kNaN;
  const std::size_t need = static_cast<std::size_t>(std::lround(kRecoveryWindow / 0.1));
  std::size_t run_len = 0;
  double sum2 = 0;
  std::vector<double> window;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const auto& r = log[i];
    const bool contiguous = i > 0 && r.t - log[i - 1].t < 0.15;
    if (!r.on_leg || !contiguous) {
      run_len = 0;
      sum2 = 0;
      window.clear();
      if (!r.on_leg) continue;
    }
    window.push_back(r.xtrack_true);
    sum2 += r.xtrack_true * r.xtrack_true;
    ++run_len;
    if (window.size() > need) {
      sum2 -= window[window.size() - need - 1] * window[window.size() - need - 1];
    }
    if (r.t < clear - eps || run_len < need) continue;
    const double w = std::sqrt(std::max(0.0, sum2) / static_cast<double>(need));
    if (w <= kRecoveryRatio * f.pre_fault_rms) {
      f.recovered = true;
      f.recovery_time = std::max(0.0, r.t - clear);
      break;
    }
  }
  return f;
}

}  // namespace

const std::vector<FaultSpec>& fault_specs() {
  static const std::vector<FaultSpec> v{
      {"pitot-frozen", "Pitot blocked, frozen at its reading (plus noise) for 30 s", 30},
      {"pitot-drift", "Pitot blocked, its reading drifting to zero (time constant 10 s) for 30 s", 30},
      {"gnss-outage-10", "no GNSS fix for 10 s", 10},
      {"gnss-outage-30", "no GNSS fix for 30 s", 30},
      {"gnss-jump-50", "GNSS position 50 m east (across the survey lines) for 10 s", 10},
      {"heading-step-10", "heading bias +10 deg for 30 s", 30},
      {"gust-15", "wind +15 m/s along the wind (toward about 60 deg): up over 2 s, held 3 s, down over 2 s", 7},
  };
  return v;
}

double apply_fault(Scenario& sc, const std::string& name, double onset) {
  auto& f = sc.plant.sensors.faults;
  const FaultSpec* spec = nullptr;
  for (const auto& s : fault_specs()) {
    if (s.name == name) spec = &s;
  }
  if (spec == nullptr) throw std::invalid_argument("unknown fault '" + name + "'");
  const double clear = onset + spec->duration;
  if (name == "pitot-frozen" || name == "pitot-drift") {
    f.pitot = name == "pitot-frozen" ? sim::PitotFault::frozen : sim::PitotFault::drift_to_zero;
    f.pitot_start = onset;
    f.pitot_end = clear;
    f.pitot_decay_time = 10;
  } else if (name == "gnss-outage-10" || name == "gnss-outage-30") {
    f.gnss_outage = true;
    f.gnss_outage_start = onset;
    f.gnss_outage_end = clear;
  } else if (name == "gnss-jump-50") {
    f.gnss_jump = true;
    f.gnss_jump_start = onset;
    f.gnss_jump_end = clear;
    f.gnss_jump_offset = Vector3<double>(0, 50, 0);
  } else if (name == "heading-step-10") {
    f.heading_step = true;
    f.heading_step_start = onset;
    f.heading_step_end = clear;
    f.heading_step_size = deg_to_rad(10.0);
  } else if (name == "gust-15") {
    auto& w = sc.plant.wind;
    if (w.ramp_count + 2 > 4) throw std::logic_error("scenario " + sc.name + ": no room for the gust ramps");
    w.ramps[w.ramp_count++] = sim::WindRamp<double>{onset, 2, 0, 15, 0};
    w.ramps[w.ramp_count++] = sim::WindRamp<double>{onset + 5, 2, 0, -15, 0};
  }
  sc.name += "+" + name;
  return clear;
}

std::vector<FaultRunResult> run_faults(const RunConfig& cfg, const std::vector<std::string>& faults) {
  std::vector<std::string> names = faults;
  if (names.empty()) {
    for (const auto& s : fault_specs()) names.push_back(s.name);
  }
  Scenario sc = make_scenario(cfg.scenario);
  sc.duration = kHorizon;
  std::vector<LogRow> twin;
  (void)run(sc, cfg, &twin);
  // The onset on the 10 Hz grid of the autopilot steps.
  const double onset = std::round((fault_segment_entry(twin) + kOnsetIntoLine) * 10) / 10;
  std::vector<FaultRunResult> out;
  for (const auto& name : names) {
    Scenario faulted = sc;
    const double clear = apply_fault(faulted, name, onset);
    std::vector<LogRow> log;
    const RunResult rr = run(faulted, cfg, &log);
    out.push_back(score(name, cfg.seed, onset, clear, log, twin, rr));
  }
  return out;
}

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<FaultCell> run_fault_cells(const std::string& scenario, const std::vector<GuidanceLaw>& laws,
                                       const std::vector<WindSource>& sources, const std::vector<std::string>& faults,
                                       int seeds, std::uint64_t first_seed, unsigned threads,
                                       const std::function<void(std::size_t, std::size_t)>& progress) {
  std::vector<std::string> names = faults;
  if (names.empty()) {
    for (const auto& s : fault_specs()) names.push_back(s.name);
  }
  struct Job {
    GuidanceLaw law;
    WindSource wind;
    std::uint64_t seed;
  };
  std::vector<Job> jobs;
  const std::size_t per = static_cast<std::size_t>(std::max(seeds, 0));
  for (GuidanceLaw g : laws) {
    for (WindSource w : sources) {
      for (std::size_t s = 0; s < per; ++s) jobs.push_back(Job{g, w, first_seed + s});
    }
  }
  std::vector<std::vector<FaultRunResult>> results(jobs.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex progress_mutex;
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  auto worker = [&] {
    for (std::size_t i = next++; i < jobs.size(); i = next++) {
      RunConfig c;
      c.scenario = scenario;
      c.guidance = jobs[i].law;
      c.wind = jobs[i].wind;
      c.seed = jobs[i].seed;
      results[i] = run_faults(c, names);
      const std::size_t d = ++done;
      if (progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress(d, jobs.size());
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();

  std::vector<FaultCell> cells;
  std::size_t base = 0;
  for (GuidanceLaw g : laws) {
    for (WindSource w : sources) {
      for (std::size_t k = 0; k < names.size(); ++k) {
        FaultCell c;
        c.fault = names[k];
        c.guidance = g;
        c.wind = w;
        std::vector<double> during, after, nd, na, lat, rec;
        c.worst_during = c.worst_after = 0;
        c.worst_latency = c.worst_recovery = kNaN;
        for (std::size_t s = 0; s < per; ++s) {
          const FaultRunResult& r = results[base + s][k];
          c.runs.push_back(r);
          during.push_back(r.max_during);
          after.push_back(r.max_after);
          nd.push_back(r.nominal_max_during);
          na.push_back(r.nominal_max_after);
          c.worst_during = std::max(c.worst_during, r.max_during);
          c.worst_after = std::max(c.worst_after, r.max_after);
          if (r.flagged) {
            ++c.flagged;
            lat.push_back(r.flag_latency);
            c.worst_latency = std::isnan(c.worst_latency) ? r.flag_latency : std::max(c.worst_latency, r.flag_latency);
          }
          c.false_flags += r.false_flag ? 1 : 0;
          if (r.recovered) {
            ++c.recovered;
            rec.push_back(r.recovery_time);
            c.worst_recovery = std::isnan(c.worst_recovery) ? r.recovery_time : std::max(c.worst_recovery, r.recovery_time);
          }
          c.non_finite += r.all_finite ? 0 : 1;
          c.rejections += r.rejections;
        }
        c.median_during = median(during);
        c.median_after = median(after);
        c.median_nominal_during = median(nd);
        c.median_nominal_after = median(na);
        c.median_latency = median(lat);
        c.median_recovery = median(rec);
        cells.push_back(std::move(c));
      }
      base += per;
    }
  }
  return cells;
}

}  // namespace leeway::loop

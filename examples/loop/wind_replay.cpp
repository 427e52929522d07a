#include "wind_replay.hpp"

#include <algorithm>
#include <stdexcept>

#include "leeway/core/rotation.hpp"
#include "leeway/wind/ekf2_wind.hpp"
#include "leeway/wind/wind_triangle.hpp"
#include "leeway/wind/gnss_wind_estimator.hpp"
#include "leeway/wind/spsa_wind_tracker.hpp"
#include "leeway/wind/wind_ekf.hpp"

namespace leeway::loop {

WindTrack raw_triangle(const FlightLog& f) {
  WindTrack w{"triangle", "raw 3-D triangle", {}, {}, {}, {}};
  Vector3<double> last = Vector3<double>::Zero();
  for (std::size_t i = 0; i < f.size(); ++i) {
    AirData<double> air;
    air.true_airspeed = f.tas[i];
    Vector3<double> v;
    if (wind_from_air_data(Vector3<double>(f.gps_vn[i], f.gps_ve[i], f.vd[i]), Euler<double>{f.roll[i], f.pitch[i], f.yaw[i]},
                           Vector3<double>(f.p[i], f.q[i], f.r[i]), Vector3<double>(Vector3<double>::Zero()), air, v) == Status::ok) {
      last = v;
    }
    w.n.push_back(last(0));
    w.e.push_back(last(1));
    w.d.push_back(last(2));
  }
  return w;
}

WindTrack pitot_triangle(const FlightLog& f) {
  WindTrack w{"triangle_2d", "raw 2-D triangle (level)", {}, {}, {}, {}};
  Vector2<double> last = Vector2<double>::Zero();
  for (std::size_t i = 0; i < f.size(); ++i) {
    Vector2<double> v;
    if (wind_from_airspeed(Vector2<double>(f.gps_vn[i], f.gps_ve[i]), f.yaw[i], f.tas[i], v) == Status::ok) last = v;
    w.n.push_back(last(0));
    w.e.push_back(last(1));
  }
  return w;
}

WindTrack low_pass(const FlightLog& f, double tau_s) {
  const WindTrack raw = raw_triangle(f);
  const int tau = static_cast<int>(std::lround(tau_s));
  WindTrack w{"lowpass" + std::to_string(tau), "low-pass of the triangle, tau " + std::to_string(tau) + " s", {}, {}, {}, {}};
  const double k = f.dt / (tau_s + f.dt);
  double n = raw.n.empty() ? 0.0 : raw.n[0], e = raw.e.empty() ? 0.0 : raw.e[0];
  for (std::size_t i = 0; i < f.size(); ++i) {
    n += k * (raw.n[i] - n);
    e += k * (raw.e[i] - e);
    w.n.push_back(n);
    w.e.push_back(e);
  }
  return w;
}

WindTrack autopilot_wind(const FlightLog& f) { return {"autopilot", "the autopilot's own estimate", f.ap_wind_n, f.ap_wind_e, {}, {}}; }

WindTrack zero_wind(const FlightLog& f) {
  return {"zero", "zero wind", std::vector<double>(f.size(), 0.0), std::vector<double>(f.size(), 0.0), {}, {}};
}

namespace {
// PX4's cycle: predict, fuse the true airspeed and a synthetic zero sideslip, each sample.
WindTrack wind_ekf_track(const FlightLog& f, WindTrack w, const WindEkf<double>::Params& params) {
  WindEkf<double> ekf;
  if (ekf.set_params(params) != Status::ok) throw std::logic_error("invalid WindEkf parameters");
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (ekf.initialized()) (void)ekf.predict(f.dt);
    const Vector3<double> vg(f.gps_vn[i], f.gps_ve[i], f.vd[i]);
    const Quaternion<double> q = quat_from_euler(Euler<double>{f.roll[i], f.pitch[i], f.yaw[i]});
    if (f.fault[i] == 0 && f.tas[i] > 5.0) {
      (void)ekf.fuse_airspeed(vg, q, f.tas[i]);
      if (ekf.initialized()) (void)ekf.fuse_sideslip(vg, q);
    }
    const Vector2<double> e = ekf.initialized() ? ekf.wind() : Vector2<double>::Zero();
    w.n.push_back(e(0));
    w.e.push_back(e(1));
  }
  return w;
}
}  // namespace

WindTrack wind_ekf(const FlightLog& f) {
  return wind_ekf_track(f, {"wind_ekf", "leeway WindEkf (leeway's defaults)", {}, {}, {}, {}}, WindEkf<double>::Params{});
}

WindTrack px4_wind_estimator(const FlightLog& f) {
  return wind_ekf_track(f, {"px4_wind_estimator", "PX4 airspeed selector's WindEstimator (WindEkf, PX4 v1.14 preset)", {}, {}, {}, {}},
                        WindEkf<double>::Params::px4_v114());
}

WindTrack px4_ekf2(const FlightLog& f) {
  // The autopilot's px4_ekf2 cycle at every sample: predict on the logged body rates' yaw rate,
  // then GNSS velocity, true airspeed (above EKF2_ARSP_THR) and the synthetic sideslip.
  WindTrack w{"px4_ekf2", "stock PX4, EKF2-like (leeway Ekf2Wind; not EKF2's own output)", {}, {}, {}, {}};
  Ekf2Wind<double> ekf;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double cp = std::cos(f.pitch[i]);
    const double yaw_rate = cp > 0.1 ? (f.q[i] * std::sin(f.roll[i]) + f.r[i] * std::cos(f.roll[i])) / cp : 0.0;
    if (ekf.initialized()) (void)ekf.predict(f.dt, std::max(-10.0, std::min(10.0, yaw_rate)));
    if (f.fault[i] == 0) {
      const Vector3<double> vg(f.gps_vn[i], f.gps_ve[i], f.vd[i]);
      if (!ekf.initialized()) {
        if (f.tas[i] > ekf.params().airspeed_threshold) (void)ekf.init(vg, f.yaw[i], f.tas[i]);
      } else {
        (void)ekf.fuse_gnss_velocity(Vector2<double>(vg.head<2>()));
        (void)ekf.fuse_airspeed(f.tas[i], f.vd[i]);
        (void)ekf.fuse_sideslip(quat_from_euler(Euler<double>{f.roll[i], f.pitch[i], f.yaw[i]}), f.vd[i]);
      }
    }
    const Vector2<double> e = ekf.initialized() ? ekf.wind() : Vector2<double>::Zero();
    w.n.push_back(e(0));
    w.e.push_back(e(1));
  }
  return w;
}

WindTrack gnss_only(const FlightLog& f) {
  WindTrack w{"gnss_only", "leeway GNSS-only (turns)", {}, {}, {}, {}};
  GnssWindEstimator<double> est;
  Vector2<double> last = Vector2<double>::Zero();
  double va = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (est.initialized()) (void)est.predict(f.dt);
    if (f.fault[i] == 0) (void)est.update(Vector2<double>(f.gps_vn[i], f.gps_ve[i]), f.yaw[i]);
    Vector2<double> e;
    double a = 0;
    if (est.estimate(e, a) == Status::ok) last = e, va = a;
    w.n.push_back(last(0));
    w.e.push_back(last(1));
    w.airspeed.push_back(va > 0 ? va : std::hypot(f.gps_vn[i], f.gps_ve[i]));
  }
  return w;
}

WindTrack spsa_tracker(const FlightLog& f) {
  WindTrack w{"tracker", "leeway SPSA tracker (engineered)", {}, {}, {}, {}};
  SpsaWindTracker<double> t;
  for (std::size_t i = 0; i < f.size(); ++i) {
    TrackerReadings<double> in;
    in.attitude = Euler<double>{f.roll[i], f.pitch[i], f.yaw[i]};
    in.attitude_valid = f.fault[i] == 0;
    in.gnss_velocity << f.gps_vn[i], f.gps_ve[i], f.vd[i];
    in.gnss_valid = in.gnss_fresh = f.fault[i] == 0;
    in.airspeed = f.tas[i];
    in.airspeed_valid = f.has_airspeed && f.fault[i] == 0;
    TrackerOutput<double> out;
    (void)t.step(in, f.dt, out);
    w.n.push_back(out.wind(0));
    w.e.push_back(out.wind(1));
    if (!f.has_airspeed) w.airspeed.push_back(out.airspeed > 0 ? out.airspeed : 16.0);
  }
  return w;
}

std::vector<WindTrack> all_estimators(const FlightLog& f) {
  std::vector<WindTrack> out;
  if (f.has_autopilot_wind) out.push_back(autopilot_wind(f));
  out.push_back(zero_wind(f));
  if (f.has_airspeed) {
    out.push_back(raw_triangle(f));
    out.push_back(pitot_triangle(f));
    out.push_back(low_pass(f, 10.0));
    out.push_back(low_pass(f, 30.0));
    out.push_back(px4_ekf2(f));
    out.push_back(px4_wind_estimator(f));
    out.push_back(wind_ekf(f));
  }
  out.push_back(gnss_only(f));
  out.push_back(spsa_tracker(f));
  return out;
}

namespace {
double mean_ground_speed(const FlightLog& f) {
  double s = 0;
  std::size_t c = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (!f.usable(i)) continue;
    s += std::hypot(f.gps_vn[i], f.gps_ve[i]);
    ++c;
  }
  return c ? s / static_cast<double>(c) : 0.0;
}
}  // namespace

Score prediction_score(const FlightLog& f, const WindTrack& w, double horizon_s) {
  const auto h = static_cast<std::size_t>(std::lround(horizon_s / f.dt));
  const double fallback_airspeed = f.has_airspeed ? 0.0 : mean_ground_speed(f);
  double sum = 0;
  Score s;
  for (std::size_t i = 0; i + h < f.size(); ++i) {
    const std::size_t j = i + h;
    if (!f.usable(i) || !f.usable(j)) continue;
    double va = f.tas[j];
    if (!f.has_airspeed) va = w.airspeed.empty() ? fallback_airspeed : w.airspeed[i];
    const Vector2<double> pred = ground_velocity(f.yaw[j], va * std::cos(f.pitch[j]), Vector2<double>(w.n[i], w.e[i]));
    const double en = f.gps_vn[j] - pred(0), ee = f.gps_ve[j] - pred(1);
    sum += en * en + ee * ee;
    ++s.pairs;
  }
  if (s.pairs) s.rms = std::sqrt(sum / static_cast<double>(s.pairs));
  return s;
}

Score rms_difference(const FlightLog& f, const WindTrack& a, const WindTrack& b) {
  double sum = 0;
  Score s;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (!f.usable(i)) continue;
    const double dn = a.n[i] - b.n[i], de = a.e[i] - b.e[i];
    sum += dn * dn + de * de;
    ++s.pairs;
  }
  if (s.pairs) s.rms = std::sqrt(sum / static_cast<double>(s.pairs));
  return s;
}

}  // namespace leeway::loop

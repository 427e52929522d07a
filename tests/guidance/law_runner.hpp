// Closed-loop runner for the guidance-law tests: one law (L1 through RollSetpoint, or the vector
// field through the heading hold with its heading-rate feed-forward) flying a line or an orbit
// on the kinematic plane, with step-response figures of the cross-track error. Allocation-free.
#pragma once

#include "leeway/guidance.hpp"
#include "leeway/control.hpp"
#include "kinematic_plane.hpp"

namespace leeway::test {

struct Tracker {
  double e0 = 0, band = 3.0, t = 0, T = 0;
  ResponseMetrics m;
  bool first = true;
  void add(double e, double time) {
    if (first) { e0 = e; first = false; }
    const double s0 = e0 > 0 ? 1.0 : -1.0;
    if (-s0 * e > m.overshoot) m.overshoot = -s0 * e;
    if (std::abs(e) > band) m.settling_time = time;
    m.final_error = std::abs(e);
    if (time > 0.75 * T && std::abs(e) > m.max_late_error) m.max_late_error = std::abs(e);
  }
};

enum class Law { l1, vector_field };

inline ResponseMetrics failed(Tracker& tr) {
  tr.m.failed = true;
  return tr.m;
}

/// Flies a line or an orbit with one law on the kinematic plane for T seconds at step dt;
/// guidance and control in precision S; `band` is the settling band [m]. The vector field gets
/// `wind_estimate`; L1 uses the ground velocity only (its integrator off unless asked for).
template <class S, bool Orbit>
inline ResponseMetrics fly(Law law, KinematicPlane p, const LinePath<S>& line, const OrbitPath<S>& orbit,
                           const Vector2<double>& wind_estimate, double T, double band, double dt = 0.02,
                           bool integrator = false) {
  using V = Vector2<S>;
  L1Guidance<S> l1;
  typename L1Guidance<S>::Params lp;
  if (!integrator) lp.xtrack_i_gain = S(0);
  (void)l1.set_params(lp);
  VectorFieldGuidance<S> vf;
  RollSetpoint<S> roll;
  HeadingHold<S> hold;
  Tracker tr;
  tr.band = band;
  tr.T = T;
  const int n = static_cast<int>(std::lround(T / dt));
  for (int i = 0; i <= n; ++i) {
    const double t = i * dt;
    const V pos = p.position().cast<S>();
    const V vel = p.ground_velocity().cast<S>();
    S roll_cmd = S(0);
    S e = S(0);
    if (law == Law::l1) {
      L1Output<S> o;
      Status s = Orbit ? l1.update_orbit(pos, vel, orbit, S(dt), o) : l1.update_line(pos, vel, line, S(dt), o);
      if (s != Status::ok) return failed(tr);
      if (roll.from_lateral_accel(o.lateral_accel, S(dt), roll_cmd) != Status::ok) return failed(tr);
      e = o.cross_track;
    } else {
      VectorFieldOutput<S> o;
      Status s = Orbit ? vf.update_orbit(pos, vel, orbit, S(p.airspeed), wind_estimate.cast<S>(), o)
                       : vf.update_line(pos, vel, line, S(p.airspeed), wind_estimate.cast<S>(), o);
      if (s != Status::ok) return failed(tr);
      if (hold.update(o.heading_command, S(p.heading), S(p.airspeed), o.heading_rate, S(dt), roll_cmd) != Status::ok)
        return failed(tr);
      e = o.cross_track;
    }
    tr.add(double(e), t);
    p.step(double(roll_cmd), dt);
  }
  return tr.m;
}

/// Extra figures of an NPFG run.
struct NpfgRun {
  ResponseMetrics m;
  double min_ground_speed_late = 1e300;  ///< smallest ground speed over the last quarter [m/s]
  double airspeed_ref_late = 0.0;        ///< airspeed reference at the end [m/s]
  double mean_late_error = 0.0;          ///< mean signed cross-track error over the last quarter [m]
};

/// Flies NPFG (roll through RollSetpoint, the plane's airspeed following the reference) on a
/// line or an orbit; the guidance gets `wind_estimate` (zero: no estimate), the plane flies in
/// its own `wind`.
template <class S, bool Orbit>
inline NpfgRun fly_npfg(KinematicPlane p, const LinePath<S>& line, const OrbitPath<S>& orbit,
                        const Vector2<double>& wind_estimate, double T, double band,
                        const typename Npfg<S>::Params& params = typename Npfg<S>::Params{}, double dt = 0.02) {
  using V = Vector2<S>;
  Npfg<S> npfg;
  NpfgRun run;
  if (npfg.set_params(params) != Status::ok) {
    run.m.failed = true;
    return run;
  }
  RollSetpoint<S> roll;
  Tracker tr;
  tr.band = band;
  tr.T = T;
  const int n = static_cast<int>(std::lround(T / dt));
  double sum = 0.0;
  int count = 0;
  for (int i = 0; i <= n; ++i) {
    const double t = i * dt;
    const V pos = p.position().cast<S>();
    const V vel = p.ground_velocity().cast<S>();
    NpfgOutput<S> o;
    const Status s = Orbit ? npfg.update_orbit(pos, vel, wind_estimate.cast<S>(), orbit, o)
                           : npfg.update_line(pos, vel, wind_estimate.cast<S>(), line, o);
    S roll_cmd = S(0);
    if (s != Status::ok || roll.from_roll(o.roll_setpoint, S(dt), roll_cmd) != Status::ok) {
      run.m = failed(tr);
      return run;
    }
    const double e = double(o.course.cross_track);
    tr.add(e, t);
    if (t > 0.75 * T) {
      sum += e;
      ++count;
      run.min_ground_speed_late = std::fmin(run.min_ground_speed_late, p.ground_velocity().norm());
    }
    run.airspeed_ref_late = double(o.heading.airspeed_reference);
    p.step(double(roll_cmd), dt, double(o.heading.airspeed_reference));
  }
  run.m = tr.m;
  run.mean_late_error = count > 0 ? sum / count : 0.0;
  return run;
}

}  // namespace leeway::test

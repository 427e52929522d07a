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

}  // namespace leeway::test

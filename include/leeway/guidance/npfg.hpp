// NPFG (Stastny and Siegwart, IROS 2019; Stastny, PhD thesis ETH 2020) in PX4's newer split:
// (1) course command: e_b = V_g period damping, look-ahead (pi/2)(1 - e/e_b)^2, feasibility,
// period bounds, curvature feed-forward; (2) course to heading through the wind triangle with
// the airspeed reference that keeps a minimum ground speed; (3) heading loop
// a = (4 pi damping / period) V_a sin(error), closed on the air velocity v_a = v_g - w_hat as PX4
// closes it (v1.14 src/lib/npfg/npfg.cpp, guideToPath: air_vel = ground_vel - wind_vel, then
// lateralAccel(air_vel, air_vel_ref); the newer split's caller passes controlHeading the heading
// atan2(v_g - w_hat) and the airspeed |v_g - w_hat|). The law is continuous in w_hat: at zero wind
// it is the course-over-ground law at the ground speed, with no switch. v1.14's wind-excess
// regulation (NPFG_WIND_REG: with a tailwind of at least the minimum ground speed along a
// bearing infeasible at the nominal airspeed, fly perpendicular to the bearing at |w x b|, or
// the infeasible law at V_max) is not implemented: leeway flies the newer split's infeasible law
// at the nominal airspeed there (1072 of the px4 data set's 20000 cases; px4_conformance_test).
// NED; wind blows toward; a > 0 and curvature > 0 right.
#pragma once

#include <cmath>
#include <limits>

#include "leeway/core/angles.hpp"
#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"
#include "leeway/guidance/path.hpp"

namespace leeway {

/// Stage 1 output: the course command and its diagnostics.
template <class Scalar>
struct NpfgCourse {
  Vector2<Scalar> bearing{Vector2<Scalar>::UnitX()};  ///< unit bearing vector (north, east): the course command
  Scalar lateral_accel_ff{0};        ///< curvature feed-forward, ramped in [m/s^2]
  Scalar track_error_bound{0};       ///< e_b [m]
  Scalar adapted_period{0};          ///< period after the stability bounds [s]
  Scalar look_ahead_angle{0};        ///< angle of the bearing from the track-error direction [rad]
  Scalar track_proximity{0};         ///< sin^2(look-ahead angle): 1 on the track, 0 beyond e_b
  Scalar feasibility{1};             ///< bearing feasibility in [0, 1] (0: the wind wins)
  Scalar feasibility_on_track{1};    ///< feasibility of the path tangent at the closest point
  Scalar cross_track{0};             ///< signed cross-track error [m]
  /// The course command [rad], from north clockwise (computed on demand: one atan2).
  Scalar course_command() const noexcept { return fast_atan2(bearing(1), bearing(0)); }
};

/// Stage 2 output: heading and airspeed reference for a course in a wind.
template <class Scalar>
struct NpfgHeading {
  Vector2<Scalar> air_direction{Vector2<Scalar>::UnitX()};  ///< unit air-velocity direction to fly: the heading command
  Scalar airspeed_reference{0};   ///< airspeed to fly [m/s], in [nominal, max]
  Scalar min_airspeed{0};         ///< airspeed that keeps the minimum forward ground speed [m/s]
  bool feasible{true};            ///< the course can be flown at the reference airspeed
  /// The heading command [rad], from north clockwise (computed on demand: one atan2).
  Scalar heading_command() const noexcept { return fast_atan2(air_direction(1), air_direction(0)); }
};

/// The period the heading loop's gain 4 pi damping / period is taken from.
enum class NpfgGainPeriod : unsigned char {
  nominal,  ///< NPFG_PERIOD, as the newer split (AirspeedDirectionController::setPGainFromPeriodAndDamping)
  adapted,  ///< the period after the stability bounds, as PX4 v1.14 (npfg.cpp guideToPath: pGain(adapted_period_))
};

/// Everything one NPFG step produces.
template <class Scalar>
struct NpfgOutput {
  NpfgCourse<Scalar> course{};    ///< stage 1
  NpfgHeading<Scalar> heading{};  ///< stage 2
  Scalar lateral_accel{0};        ///< heading loop plus curvature feed-forward [m/s^2]
  Scalar roll_setpoint{0};        ///< atan(a / g) within the roll limit [rad] (no slew limit)
};

/// NPFG with PX4's defaults.
template <class Scalar>
class Npfg {
 public:
  /// Parameters (PX4 names and defaults).
  struct Params {
    Scalar period{10};                        ///< NPFG_PERIOD [s], in [0.01, 1e4]
    Scalar damping{Scalar(0.7)};              ///< NPFG_DAMPING, in [0.01, 1]
    Scalar roll_time_constant{Scalar(0.5)};   ///< NPFG_ROLL_TC [s], in [0, 10] (0 disables the lower bound)
    Scalar roll_limit{Scalar(0.872664626f)};  ///< FW_R_LIM, 50 deg [rad], in (0, 80 deg]
    bool period_lower_bound{true};            ///< NPFG_LB_PERIOD
    bool period_upper_bound{true};            ///< NPFG_UB_PERIOD (only with the lower bound)
    Scalar period_safety_factor{Scalar(1.5)}; ///< NPFG_PERIOD_SF, in [1, 10]
    Scalar airspeed_nominal{15};              ///< nominal airspeed [m/s] (PX4 NPFG default 15), >= 1
    Scalar airspeed_max{20};                  ///< FW_AIRSPD_MAX [m/s], in [nominal, 300]
    Scalar min_ground_speed{5};               ///< FW_GND_SPD_MIN [m/s], in [0, 300]
    Scalar airspeed_buffer{Scalar(1.5)};      ///< feasibility transition width [m/s] (PX4 AIRSPEED_BUFFER), in (0, 100]
    /// Period of the heading-loop gain. Default nominal: the newer split's, whose heading loop
    /// is a separate controller tuned by NPFG_PERIOD alone; adapted reproduces v1.14. They differ
    /// only where the stability bounds move the period (tight orbits at high airspeed).
    NpfgGainPeriod gain_period{NpfgGainPeriod::nominal};
    /// True for finite values in range. The ranges (wider than PX4's parameter ranges) are what
    /// keeps every output of update() finite for inputs within kInputLimit (see update). The
    /// airspeeds are bounded to what an aircraft flies (1 to 300 m/s): a nominal airspeed near the
    /// smallest float made its square underflow and the heading stage's direction degenerate
    /// (found by fuzz_npfg).
    bool valid() const noexcept {
      return all_finite(period, damping, roll_time_constant, roll_limit, period_safety_factor, airspeed_nominal,
                        airspeed_max, min_ground_speed, airspeed_buffer) &&
             period >= Scalar(0.01f) && period <= Scalar(1e4f) && damping >= Scalar(0.01f) && damping <= Scalar(1) &&
             roll_time_constant >= Scalar(0) && roll_time_constant <= Scalar(10) && roll_limit > Scalar(0) &&
             roll_limit <= deg_to_rad(Scalar(80)) && period_safety_factor >= Scalar(1) &&
             period_safety_factor <= Scalar(10) && airspeed_nominal >= Scalar(1) && airspeed_max >= airspeed_nominal &&
             airspeed_max <= Scalar(300) && min_ground_speed >= Scalar(0) && min_ground_speed <= Scalar(300) &&
             airspeed_buffer > Scalar(0) && airspeed_buffer <= Scalar(100) &&
             (gain_period == NpfgGainPeriod::nominal || gain_period == NpfgGainPeriod::adapted);
    }
  };

  /// The largest root sum of squares of update()'s inputs (tangent, curvature, cross-track,
  /// ground velocity, wind) it accepts: no input is larger in magnitude.
  /// Within it and with valid parameters every output is finite (bounds worked through in
  /// update), so the step needs no check of its results.
  static constexpr Scalar kInputLimit = Scalar(1e6f);

  Npfg() noexcept : k_(Constants::of(params_)) {}

  /// Sets the parameters; invalid_params leaves the old ones.
  [[nodiscard]] Status set_params(const Params& p) noexcept {
    if (!p.valid()) return Status::invalid_params;
    params_ = p;
    k_ = Constants::of(p);
    return Status::ok;
  }
  const Params& params() const noexcept { return params_; }

  /// Stage 1 on a path point (from LinePath / OrbitPath::evaluate): the course command.
  /// ground_velocity and wind (north, east) [m/s]. rejected_non_finite, rejected_out_of_range
  /// (finite inputs so large the result overflows); `out` written on ok.
  [[nodiscard]] Status guide(const PathPoint<Scalar>& pp, const Vector2<Scalar>& ground_velocity,
                             const Vector2<Scalar>& wind, NpfgCourse<Scalar>& out) const noexcept {
    if (!all_finite(pp.tangent, pp.curvature, pp.cross_track, ground_velocity, wind)) {
      return Status::rejected_non_finite;
    }
    NpfgCourse<Scalar> c;
    course_stage(pp, ground_velocity, wind, c);
    if (!course_finite(c)) return Status::rejected_out_of_range;  // finite inputs that overflow
    out = c;
    return Status::ok;
  }

  /// Stage 2: the heading and airspeed reference that fly the course of the unit vector
  /// `bearing` in `wind`. The airspeed reference is the nominal airspeed, raised to keep
  /// min_ground_speed along the course (V_min = sqrt((V_g,min - w_along)^2 + w_cross^2)), at
  /// most airspeed_max. When the course cannot be flown even then, the heading that loses
  /// least ground (PX4's mitigation). rejected_non_finite, rejected_out_of_range (a wind so
  /// large the result overflows); `out` written on ok.
  [[nodiscard]] Status course_to_heading(const Vector2<Scalar>& bearing, const Vector2<Scalar>& wind,
                                         NpfgHeading<Scalar>& out) const noexcept {
    if (!all_finite(bearing, wind)) return Status::rejected_non_finite;
    NpfgHeading<Scalar> h;
    heading_stage(bearing, wind, h);
    if (!all_finite(h.air_direction, h.airspeed_reference, h.min_airspeed)) return Status::rejected_out_of_range;
    out = h;
    return Status::ok;
  }

  /// Stage 2 for a course angle [rad]; as above.
  [[nodiscard]] Status course_to_heading(Scalar course, const Vector2<Scalar>& wind,
                                         NpfgHeading<Scalar>& out) const noexcept {
    if (!is_finite(course)) return Status::rejected_non_finite;
    return course_to_heading(unit_vector(course), wind, out);
  }

  /// Stage 3: lateral acceleration from the heading error, (4 pi damping / period) V sin(err),
  /// held at its maximum beyond 90 deg of error, as the newer split's controlHeading: heading
  /// atan2(v_g - w_hat) and speed |v_g - w_hat| > 0 give update()'s closure. rejected_non_finite,
  /// rejected_out_of_range; `accel` on ok.
  [[nodiscard]] Status heading_to_lateral_accel(Scalar heading_command, Scalar heading, Scalar speed, Scalar period,
                                                Scalar& accel) const noexcept {
    if (!all_finite(heading_command, heading, speed, period)) return Status::rejected_non_finite;
    if (!(speed > Scalar(0)) || !(period > Scalar(0))) return Status::rejected_out_of_range;
    const Scalar a = loop(unit_vector(heading_command),
                          unit_vector(heading), speed, period);
    if (!is_finite(a)) return Status::rejected_out_of_range;  // a tiny period or huge speed overflows
    accel = a;
    return Status::ok;
  }

  /// One full step on a line: stages 1-3 and the roll setpoint, as PX4's guideToPath takes
  /// them: p position, ground_velocity and the wind estimate (north, east) [m/s], the path. The
  /// heading loop closes on the air velocity ground_velocity - wind (PX4's closure), so without a
  /// wind estimate pass zero wind: the loop then closes on the course over ground at the ground
  /// speed, and a steady wind leaves no steady cross-track error (PX4#22411 discusses flying
  /// NPFG without a wind estimate). Statuses: rejected_non_finite, rejected_out_of_range (inputs
  /// beyond kInputLimit), degenerate_geometry; `out` written on ok.
  [[nodiscard]] Status update_line(const Vector2<Scalar>& p, const Vector2<Scalar>& ground_velocity,
                                   const Vector2<Scalar>& wind, const LinePath<Scalar>& line,
                                   NpfgOutput<Scalar>& out) const noexcept {
    PathPoint<Scalar> pp;
    const Status s = line.evaluate(p, pp);
    if (s != Status::ok) return s;
    return update(pp, ground_velocity, wind, out);
  }

  /// One full step on an orbit; as update_line, plus invalid_params for a bad orbit and
  /// degenerate_geometry at the centre.
  [[nodiscard]] Status update_orbit(const Vector2<Scalar>& p, const Vector2<Scalar>& ground_velocity,
                                    const Vector2<Scalar>& wind, const OrbitPath<Scalar>& orbit,
                                    NpfgOutput<Scalar>& out) const noexcept {
    PathPoint<Scalar> pp;
    const Status s = orbit.evaluate_local(p, pp);
    if (s != Status::ok) return s;
    return update(pp, ground_velocity, wind, out);
  }

  /// One full step from a path point (tangent, curvature and cross-track from any path's
  /// evaluate), as PX4's guideToPath takes the closest point and tangent. Statuses as
  /// update_line without the geometry ones.
  [[nodiscard]] Status update(const PathPoint<Scalar>& pp, const Vector2<Scalar>& vg, const Vector2<Scalar>& wind,
                              NpfgOutput<Scalar>& result) const noexcept {
    // One range test for all eight inputs: their root sum of squares within kInputLimit (a NaN or
    // an infinity fails the comparison, a sum that overflows too); the finiteness test runs only
    // for a rejected call, to name the cause. So every input is within kInputLimit in magnitude.
    // Why the outputs then stay finite, with valid parameters (float): speeds are at most
    // 1.5e6 m/s, so squares stay below 1e13; the adapted period is at least
    // 4 pi damping_min / (2 |kappa| V_a) > 4e-14 s, so the loop gain stays below 3e14 (the
    // heading loop below 5e20) and the track-error bound above 4e-16 m; the curvature
    // feed-forward is at most V_a (1 + |w| / 1e-6) 2 V_t < 1e25 (the path-frame curvature never exceeds twice the
    // curvature's magnitude); the infeasible-heading direction has a component of at least the
    // airspeed (>= 1 m/s) and so a norm that cannot vanish. fuzz_npfg checks every output.
    const Scalar sum_sq = pp.tangent.squaredNorm() + pp.curvature * pp.curvature + pp.cross_track * pp.cross_track +
                          vg.squaredNorm() + wind.squaredNorm();
    if (!(sum_sq <= kInputLimit * kInputLimit)) {
      return all_finite(pp.tangent, pp.curvature, pp.cross_track, vg, wind) ? Status::rejected_out_of_range
                                                                           : Status::rejected_non_finite;
    }
    // No rejection past this point: the stages write the result directly.
    NpfgOutput<Scalar>& out = result;
    course_stage(pp, vg, wind, out.course);
    heading_stage(out.course.bearing, wind, out.heading);
    const Scalar period = params_.gain_period == NpfgGainPeriod::nominal ? params_.period : out.course.adapted_period;
    // Heading loop on the air velocity: gain x |v_a| sin(error) is gain x (v_a x unit reference),
    // held at +-gain |v_a| beyond 90 deg of error; at zero air velocity it is zero.
    const Vector2<Scalar> air = vg - wind;
    const Vector2<Scalar>& ref = out.heading.air_direction;
    const Scalar sn = cross(air, ref);
    const Scalar s = air.dot(ref) >= Scalar(0) ? sn : (sn < Scalar(0) ? -air.norm() : air.norm());
    out.lateral_accel = k_.gain_numerator / period * s + out.course.lateral_accel_ff;
    out.roll_setpoint = clamp(fast_atan(out.lateral_accel / gravity<Scalar>), -params_.roll_limit, params_.roll_limit);
    return Status::ok;
  }

 private:
  static Scalar cross(const Vector2<Scalar>& a, const Vector2<Scalar>& b) noexcept { return a(0) * b(1) - a(1) * b(0); }
  static bool course_finite(const NpfgCourse<Scalar>& c) noexcept {
    return all_finite(c.bearing, c.lateral_accel_ff, c.track_error_bound, c.adapted_period, c.look_ahead_angle,
                      c.track_proximity, c.feasibility, c.feasibility_on_track, c.cross_track);
  }
  static Scalar max_of(Scalar a, Scalar b) noexcept { return a < b ? b : a; }

  void course_stage(const PathPoint<Scalar>& pp, const Vector2<Scalar>& ground_velocity, const Vector2<Scalar>& wind,
                    NpfgCourse<Scalar>& out) const noexcept {
    const Vector2<Scalar>& t = pp.tangent;
    const Scalar vg = ground_velocity.norm();
    const Vector2<Scalar> air = ground_velocity - wind;
    const Scalar va = air.norm();
    const Scalar ws = wind.norm();
    const Scalar e = std::abs(pp.cross_track);
    const Scalar w_cross_t = cross(wind, t);
    const Scalar w_dot_t = wind.dot(t);
    const Scalar feas_track = feasibility(w_cross_t, w_dot_t, va, ws);
    const Scalar period = adapt_period(vg, va, ws, e, pp.curvature, feas_track);
    const Scalar bound = track_error_bound(vg, period * params_.damping);
    const Scalar look = look_ahead(e / bound);
    const SinCos<Scalar> sc_look = fast_sin_cos(look);
    const Scalar sl = sc_look.sin, cl = sc_look.cos;
    const Scalar proximity = sl * sl;
    // Toward the path across it (cos) and along the tangent (sin).
    const Scalar side = pp.cross_track < Scalar(0) ? Scalar(-1) : Scalar(1);
    const Vector2<Scalar> normal(-t(1), t(0));  // right of the tangent
    const Vector2<Scalar> bearing = -side * cl * normal + sl * t;
    const Scalar feas = feasibility(cross(wind, bearing), wind.dot(bearing), va, ws);
    // Curvature feed-forward at the closest point, as if on the track with zero angle error.
    Scalar ff = Scalar(0);
    const Scalar kappa = pp.curvature;
    if (kappa != Scalar(0)) {
      const Scalar frame_kappa =
          kappa / max_of(Scalar(1) - kappa * pp.cross_track, std::abs(kappa) * Scalar(0.5));  // 0.5 m min radius
      const Scalar v_tan = max_of(ground_velocity.dot(t), Scalar(0));
      const Scalar air_along = std::sqrt(max_of(va * va - w_cross_t * w_cross_t, Scalar(0)));
      const Scalar speed_ratio = Scalar(1) + w_dot_t / max_of(air_along, Scalar(1e-6f));
      ff = va * speed_ratio * frame_kappa * v_tan * feas * feas_track * proximity;
    }
    out.bearing = bearing;
    out.lateral_accel_ff = ff;
    out.track_error_bound = bound;
    out.adapted_period = period;
    out.look_ahead_angle = look;
    out.track_proximity = proximity;
    out.feasibility = feas;
    out.feasibility_on_track = feas_track;
    out.cross_track = pp.cross_track;
  }

  void heading_stage(const Vector2<Scalar>& bearing, const Vector2<Scalar>& wind,
                     NpfgHeading<Scalar>& out) const noexcept {
    const Vector2<Scalar>& b = bearing;
    const Scalar wc = cross(wind, b);
    const Scalar wd = wind.dot(b);
    Scalar v_min = Scalar(0);
    if (params_.min_ground_speed > wd) {
      const Scalar short_by = params_.min_ground_speed - wd;
      v_min = std::sqrt(short_by * short_by + wc * wc);
    }
    const Scalar va = clamp(v_min, params_.airspeed_nominal, params_.airspeed_max);
    const Scalar ws2 = wind.squaredNorm();
    Vector2<Scalar> air;
    const bool feasible = std::abs(wc) < va && (wd > Scalar(0) || ws2 < va * va);
    if (feasible) {
      const Scalar along = std::sqrt(max_of(va * va - wc * wc, Scalar(0)));
      air = (along * b + wc * Vector2<Scalar>(-b(1), b(0))) / va;  // cancels the wind across b
    } else {
      // stableNormalized: at winds near sqrt(float max) the squared norm overflows and
      // normalized() returns a zero vector (found by fuzz_npfg).
      air = (std::sqrt(max_of(ws2 - va * va, Scalar(0))) * b - wind).stableNormalized();
    }
    out.air_direction = air;
    out.airspeed_reference = va;
    out.min_airspeed = v_min;
    out.feasible = feasible;
  }

  // Heading loop on unit vectors: gain x speed x sin(error), held at +-gain x speed beyond 90 deg.
  Scalar loop(const Vector2<Scalar>& wanted, const Vector2<Scalar>& current, Scalar speed,
              Scalar period) const noexcept {
    const Scalar gain = k_.gain_numerator / period;
    const Scalar sn = cross(current, wanted);
    const Scalar s = current.dot(wanted) >= Scalar(0) ? sn : (sn < Scalar(0) ? Scalar(-1) : Scalar(1));
    return gain * speed * s;
  }

  // Feasibility of a bearing: sin^2 of (pi/2) clamp((V_a - w_cross) / buffer, 0, 1), with the
  // whole wind counted as crosswind when it has a component against the bearing.
  Scalar feasibility(Scalar w_cross, Scalar w_dot, Scalar va, Scalar ws) const noexcept {
    const Scalar wc = w_dot < Scalar(0) ? ws : std::abs(w_cross);
    const Scalar x = (va - wc) * k_.inv_buffer;
    if (x >= Scalar(1)) return Scalar(1);
    if (!(x > Scalar(0))) return Scalar(0);
    const Scalar sn = fast_sin(half_pi<Scalar> * x);
    return sn * sn;
  }

  static Scalar track_error_bound(Scalar vg, Scalar time_constant) noexcept {
    // Below 1 m/s a quadratic keeps the bound positive (the same blend as PX4).
    return vg > Scalar(1) ? vg * time_constant : Scalar(0.5) * time_constant * (vg * vg + Scalar(1));
  }

  static Scalar look_ahead(Scalar normalized_error) noexcept {
    const Scalar n = clamp(normalized_error, Scalar(0), Scalar(1)) - Scalar(1);
    return half_pi<Scalar> * n * n;
  }

  // 2 (1 - sqrt(1 - w/V_a)), 2 when the wind exceeds the airspeed.
  static Scalar wind_factor(Scalar va, Scalar ws) noexcept {
    if (ws > va || va < Scalar(1e-6f)) return Scalar(2);
    return Scalar(2) * (Scalar(1) - std::sqrt(Scalar(1) - ws / va));
  }

  Scalar period_lower_bound(Scalar turn_rate, Scalar wf, Scalar feas_track) const noexcept {
    if (turn_rate * wf < Scalar(1e-6f) || params_.damping < Scalar(0.5)) return k_.lb_straight;
    return k_.lb_curved * feas_track + (Scalar(1) - feas_track) * k_.lb_straight;
  }

  // The period bounds of PX4's DirectionalGuidance: lower bounds from the roll time constant
  // (pi tau / damping straight, 4 pi tau damping on curved paths in wind, the latter ramped in
  // with track proximity) times the safety factor, and an upper bound
  // 4 pi damping / (turn rate x wind factor x feasibility) for track keeping on curves.
  Scalar adapt_period(Scalar vg, Scalar va, Scalar ws, Scalar e, Scalar kappa, Scalar feas_track) const noexcept {
    const Scalar period = params_.period;
    if (!k_.lower_bound) return period;
    const Scalar sf = params_.period_safety_factor;
    const Scalar lb_straight = k_.lb_straight * sf;
    const Scalar turn_rate = std::abs(kappa * va);
    const bool curved = turn_rate > Scalar(1e-6f);
    // Quick exits without the wind factor: the curved lower bound never exceeds the larger of
    // its two end values, and the upper bound never falls below 4 pi damping / (2 turn rate)
    // (wind factor <= 2, feasibility <= 1).
    const Scalar lb_max = curved ? k_.lb_max_curved : lb_straight;
    const Scalar ub_num = k_.gain_numerator;
    const bool upper_possible = curved && turn_rate > k_.ub_turn_rate;
    if (lb_max <= period && !upper_possible) return period;
    Scalar lb_curved = lb_straight;
    Scalar ub = period;
    bool upper = false;
    if (curved) {
      const Scalar wf = wind_factor(va, ws);
      lb_curved = period_lower_bound(turn_rate, wf, feas_track) * sf;
      if (params_.period_upper_bound && turn_rate * wf * feas_track > Scalar(1e-6f)) {
        ub = ub_num / (turn_rate * wf * feas_track);
        upper = true;
      }
    }
    if (lb_straight <= period && lb_curved <= period && (!upper || ub >= period)) return period;
    // Track proximity under the straight-path bound ramps the curved bound in near the track.
    const Scalar bound = track_error_bound(vg, lb_straight * params_.damping);
    const Scalar sl = fast_sin(look_ahead(e / bound));
    const Scalar proximity = sl * sl;
    const Scalar lb = lb_curved * proximity + (Scalar(1) - proximity) * lb_straight;
    Scalar adapted = max_of(lb, period);
    if (upper && adapted > ub) adapted = max_of(lb, ub) * proximity + (Scalar(1) - proximity) * adapted;
    return adapted;
  }

  // Parameter combinations the step uses, computed once in set_params.
  struct Constants {
    Scalar gain_numerator;  // 4 pi damping: loop gain = gain_numerator / period
    Scalar inv_buffer;      // 1 / airspeed_buffer
    Scalar lb_straight;     // pi roll_tc / damping: period lower bound, straight or damping < 0.5
    Scalar lb_curved;       // 4 pi roll_tc damping: period lower bound, curved path in wind
    Scalar lb_max_curved;   // the largest lower bound on a curved path, with the safety factor
    Scalar ub_turn_rate;    // turn rate above which the upper bound can fall below the period
    bool lower_bound;       // the lower bound is on and the roll time constant is not zero
    static Constants of(const Params& p) noexcept {
      const Scalar gain = Scalar(4) * pi<Scalar> * p.damping;
      const Scalar straight = pi<Scalar> * p.roll_time_constant / p.damping;
      const Scalar curved = Scalar(4) * pi<Scalar> * p.roll_time_constant * p.damping;
      const Scalar lb_max = p.damping >= Scalar(0.5) && curved > straight ? curved : straight;
      return {gain,
              Scalar(1) / p.airspeed_buffer,
              straight,
              curved,
              lb_max * p.period_safety_factor,
              p.period_upper_bound ? gain / (Scalar(2) * p.period) : std::numeric_limits<Scalar>::infinity(),
              p.period_lower_bound && p.roll_time_constant > Scalar(1e-6f)};
    }
  };

  Params params_{};
  Constants k_;
};

}  // namespace leeway

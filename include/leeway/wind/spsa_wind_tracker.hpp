// SPSA wind-parameter tracker of Maltsev et al., "Using of the SPSA method to improve the
// accuracy of UAV following a given route under the action of wind loads", section 4.3.2, in
// two forms: the paper form exactly as printed, and an engineered form (SPSA on the measured
// model mismatch of the velocity triangle, on the generic leeway::Spsa in tracking mode).
// NED, SI, radians; the wind is where the air goes; altitudes are up.
//
// Paper form, as printed (docs/design.md's reading): estimates theta (direction), b (strength),
// h (vertical) start at 0; every step draws Delta_t, three independent +-beta; the control is
// u_t = u^_{t-1} + Delta_t; then theta -= alpha1 Delta1 eps_theta, b -= alpha2 Delta2 eps_b,
// h -= alpha3 Delta3 eps_h with eps_theta = wrap(wanted course - GNSS course), eps_b = the
// unsigned distance to the leg's line, eps_h = |altitude - target altitude|. Where the paper is
// silent we choose: u is the wind forecast (theta, b, h) that the guidance flies with (its
// course-to-heading mapping and the altitude hold's feed-forward), so u_t = forecast of the
// previous step + Delta_t; the published forecast u^_t is the updated (theta, b, h). As printed,
// eps_t is read before u_t acts, so E[Delta_t eps_t] = 0: the estimates random-walk with no
// drift toward the wind. We implement it exactly so that the benchmark can show this.
//
// Engineered form (SPSA on the model mismatch): the perturbation is in the estimate, not in the
// control, so it disturbs nothing. Parameters x = (wind north, wind east, airspeed scale k,
// heading bias delta) with an airspeed sensor, or (wind north, wind east, airspeed V, heading
// bias delta) without one. Loss over a window of recent GNSS samples (one every sample_period):
//   L(x) = mean_i |v_gnss,i - (k V_i R(psi_i + delta) + w)|^2 + prior terms on k, delta,
// with V_i = true airspeed x cos(pitch). Two-measurement SPSA with constant gains on the SAME
// window for both measurements (common random numbers: the difference carries no sensor
// noise), a few iterations per 10 Hz step. On a straight leg only the mismatch combination is
// observable; priors keep k and delta near their memory (a 60 s low-pass of their own
// estimates, starting at 1 and 0), so what the turns taught survives the straight legs.
// Samples are taken only with a fresh GNSS fix and a valid attitude (none in an outage); a
// warm start copies another estimate (WindEkf, triangle) into the wind when one exists.
// The published wind has the bandwidth the guidance needs: every fresh fix gives the triangle
// corrected by the identified air-data errors, w = v_gnss - k V R(psi + delta), low-passed
// with a short time constant (gusts of a few seconds matter to the course-to-heading mapping);
// without a fresh fix the window estimate is published. An airspeed scale driven to its bounds
// means the Pitot reads wrong (blocked, drifting): the tracker then latches a Pitot fault,
// reports sensor_fault once, and continues without airspeed (estimating it).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "leeway/core/angles.hpp"
#include "leeway/core/geometry.hpp"
#include "leeway/core/random.hpp"
#include "leeway/core/rotation.hpp"
#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"
#include "leeway/optim/spsa.hpp"

namespace leeway {

/// Which tracker runs.
enum class TrackerForm : std::uint8_t {
  paper,       ///< section 4.3.2 exactly as printed
  engineered,  ///< SPSA on the measured model mismatch
};

/// What the tracker reads each 10 Hz step (the PX4 topics of the paper's module).
template <class Scalar>
struct TrackerReadings {
  Euler<Scalar> attitude{};                               ///< vehicle_attitude [rad]
  bool attitude_valid{false};
  Vector3<Scalar> position{Vector3<Scalar>::Zero()};      ///< vehicle_local_position, NED [m]
  Vector3<Scalar> gnss_velocity{Vector3<Scalar>::Zero()}; ///< GNSS ground velocity, NED [m/s]
  bool gnss_valid{false};                                 ///< a fix is available
  bool gnss_fresh{false};                                 ///< a new fix since the last step
  Scalar airspeed{0};                                     ///< airspeed_validated, true [m/s]
  bool airspeed_valid{false};                             ///< false also for an aircraft without a Pitot
  Vector2<Scalar> leg_start{Vector2<Scalar>::Zero()};     ///< previous waypoint (north, east) [m]
  Vector2<Scalar> leg_end{Vector2<Scalar>::UnitX()};      ///< current waypoint [m]
  bool on_leg{false};                                     ///< a straight leg is active (not a turn-around)
  Scalar wanted_course{0};                                ///< course the guidance wants [rad]
  Scalar target_altitude{0};                              ///< altitude setpoint, up [m]
  Scalar air_climb_rate{0};  ///< climb rate through the air being flown (the altitude loop's setpoint) [m/s]
};

/// What the tracker publishes each step.
template <class Scalar>
struct TrackerOutput {
  Scalar direction{0};  ///< theta: direction the wind blows toward [rad]
  Scalar strength{0};   ///< b: horizontal speed [m/s]
  Scalar vertical{0};   ///< h: vertical component, NED down [m/s]
  Vector3<Scalar> wind{Vector3<Scalar>::Zero()};     ///< the published forecast, NED [m/s]
  Vector3<Scalar> control{Vector3<Scalar>::Zero()};  ///< the wind the guidance flies with (forecast + trial perturbation) [m/s]
  Vector3<Scalar> perturbation{Vector3<Scalar>::Zero()};  ///< the trial perturbation Delta_t (paper: on theta, b, h)
  Scalar airspeed_scale{1};   ///< engineered: true airspeed / measured airspeed (k)
  Scalar airspeed{0};         ///< engineered without airspeed sensor: estimated airspeed [m/s]; else 0
  Scalar heading_bias{0};     ///< engineered: true heading - measured heading (delta) [rad]
  int samples{0};             ///< engineered: samples in the window
  bool converged{false};      ///< engineered: the window is full enough to estimate
  bool pitot_fault{false};    ///< engineered: the airspeed sensor was declared faulty (latched)
};

/// The tracker. Window is the capacity of the engineered form's sample window. PaperForm
/// false leaves the paper form out of the build (set_params rejects it with not_compiled_in):
/// a firmware that flies the engineered form does not carry it.
template <class Scalar, int Window = 64, bool PaperForm = true>
class SpsaWindTracker {
  static_assert(Window >= 4, "the window needs a few samples");

 public:
  using Readings = TrackerReadings<Scalar>;
  using Output = TrackerOutput<Scalar>;
  /// Constant gains as a schedule of their own: the tracker never decays its gains, so no pow is linked.
  using Optimizer = Spsa<Scalar, 4, ConstantGains<Scalar>>;

  struct PaperParams {
    Scalar alpha1{Scalar(0.05)};  ///< direction gain [1/rad]: theta step = alpha1 beta eps_theta
    Scalar alpha2{Scalar(0.02)};  ///< strength gain [1/m]
    Scalar alpha3{Scalar(0.02)};  ///< vertical gain [1/m]
    Scalar beta{Scalar(0.1)};     ///< trial perturbation size, the same for theta [rad], b and h [m/s]
    bool valid() const noexcept {
      // At most 1: larger gains (per unit error) or trial perturbations (1 rad, 1 m/s) are no
      // longer small approximation steps, and with the readings' range (step()) every step stays
      // below 1e7 (found by fuzz_spsa_wind_tracker: gains near the largest double overflowed).
      return all_finite(alpha1, alpha2, alpha3, beta) && alpha1 > Scalar(0) && alpha2 > Scalar(0) &&
             alpha3 > Scalar(0) && beta > Scalar(0) && alpha1 <= Scalar(1) && alpha2 <= Scalar(1) &&
             alpha3 <= Scalar(1) && beta <= Scalar(1);
    }
  };

  struct EngineeredParams {
    Scalar sample_period{Scalar(0.2)};  ///< one window sample per this [s] (window 64: 12.8 s at 5 Hz GNSS)
    int min_samples{8};                 ///< samples before the first update
    int iterations_per_step{2};         ///< SPSA iterations per 10 Hz step
    Scalar gain{Scalar(0.15)};          ///< constant step gain a (the loss Hessian in the wind is 2 I)
    Scalar perturbation{Scalar(0.2)};   ///< constant perturbation size c (in units of `scale`)
    Scalar scale_sigma{Scalar(0.1)};    ///< prior sd of the airspeed scale about its memory
    Scalar bias_sigma{Scalar(0.1)};     ///< prior sd of the heading bias about its memory [rad]
    Scalar airspeed_sigma{Scalar(3)};   ///< prior sd of the airspeed about its memory (no sensor) [m/s]
    Scalar memory_time_constant{60};    ///< low-pass that forms the priors' centres [s]
    Scalar nominal_airspeed{16};        ///< airspeed assumed without a sensor [m/s]
    Scalar max_wind{25};                ///< bound on each wind component [m/s]
    Scalar vertical_time_constant{10};  ///< low-pass of the vertical triangle [s]
    Scalar publish_time_constant{Scalar(0.3)};  ///< low-pass of the published corrected triangle [s]
    Scalar pitot_fault_scale{Scalar(0.25)};     ///< |k - 1| above this latches a Pitot fault
    bool valid() const noexcept {
      return all_finite(sample_period, gain, perturbation, scale_sigma, bias_sigma, airspeed_sigma, nominal_airspeed,
                        max_wind, vertical_time_constant, memory_time_constant, publish_time_constant,
                        pitot_fault_scale) &&
             sample_period > Scalar(0) && min_samples >= 3 && min_samples <= Window && iterations_per_step >= 1 &&
             gain > Scalar(0) && perturbation > Scalar(0) && scale_sigma > Scalar(0) && bias_sigma > Scalar(0) &&
             airspeed_sigma > Scalar(0) && nominal_airspeed > Scalar(0) && max_wind > Scalar(0) &&
             vertical_time_constant > Scalar(0) && memory_time_constant > Scalar(0) && publish_time_constant > Scalar(0) &&
             pitot_fault_scale > Scalar(0) && pitot_fault_scale < Scalar(0.3) && physical();
    }
    /// Physical ranges that keep the loss and the parameter map finite for readings in step()'s
    /// range (found by fuzz_spsa_wind_tracker: a nominal airspeed of 1e-198 m/s overflowed
    /// z / V0, a prior sd of 1e-306 the prior term): nominal airspeed 1-300 m/s, wind bound at
    /// most 300 m/s, prior sds at least 1e-3 (scale, rad) and 1e-2 m/s.
    bool physical() const noexcept {
      return nominal_airspeed >= Scalar(1) && nominal_airspeed <= Scalar(300) && max_wind <= Scalar(300) &&
             scale_sigma >= Scalar(1e-3f) && bias_sigma >= Scalar(1e-3f) && airspeed_sigma >= Scalar(1e-2f);
    }
  };

  struct Params {
    TrackerForm form{TrackerForm::engineered};
    PaperParams paper{};
    EngineeredParams engineered{};
    Scalar min_airspeed{5};    ///< an airspeed reading below this is not used [m/s]
    /// A valid airspeed reading above this, or negative, is out of range: the step is rejected
    /// [m/s] (WindEkf's airspeed_max).
    Scalar max_airspeed{100};
    Scalar max_dt{Scalar(1)};  ///< longest accepted step [s]
    std::uint64_t seed{1};     ///< seed of the trial perturbations
    bool valid() const noexcept {
      return paper.valid() && engineered.valid() && is_finite(min_airspeed) && min_airspeed >= Scalar(0) &&
             is_finite(max_airspeed) && max_airspeed > min_airspeed && is_finite(max_dt) && max_dt > Scalar(0);
    }
  };

  SpsaWindTracker() noexcept { (void)set_params(Params{}); }

  /// Sets the parameters and restarts (estimates at zero); invalid_params, or not_compiled_in
  /// for the paper form without PaperForm, keeps everything.
  [[nodiscard]] Status set_params(const Params& p) noexcept {
    if (!PaperForm && p.form == TrackerForm::paper) return Status::not_compiled_in;
    if (!p.valid()) return Status::invalid_params;
    params_ = p;
    configure_optimizer();
    restart();
    return Status::ok;
  }
  const Params& params() const noexcept { return params_; }

  /// Back to the start: estimates zero, window empty, perturbation stream from the seed.
  void restart() noexcept {
    gen_ = Pcg32(params_.seed);
    theta_ = b_ = h_ = Scalar(0);
    forecast_ = Vector3<Scalar>::Zero();
    count_ = head_ = 0;
    since_sample_ = params_.engineered.sample_period;  // sample at the first fresh fix
    optimizer_started_ = false;
    mode_airspeed_ = true;
    vertical_ = Scalar(0);
    published_ = Vector2<Scalar>::Zero();
    published_started_ = false;
    pitot_fault_ = false;
    x_ << Scalar(0), Scalar(0), Scalar(1), Scalar(0);
    memory_ = Vector2<Scalar>(Scalar(1), Scalar(0));
  }

  /// Warm start from another estimate (WindEkf, triangle): the wind is set to `wind` and the
  /// engineered optimizer restarts there. rejected_non_finite / rejected_out_of_range keep the state.
  [[nodiscard]] Status warm_start(const Vector3<Scalar>& wind) noexcept {
    if (!all_finite(wind)) return Status::rejected_non_finite;
    if (!(wind.template head<2>().cwiseAbs().maxCoeff() <= params_.engineered.max_wind)) return Status::rejected_out_of_range;
    x_(0) = wind(0);
    x_(1) = wind(1);
    vertical_ = wind(2);
    theta_ = fast_atan2(wind(1), wind(0));
    b_ = wind.template head<2>().norm();
    h_ = wind(2);
    forecast_ = wind;
    optimizer_started_ = false;
    return Status::ok;
  }

  /// One 10 Hz step. rejected_non_finite / rejected_bad_dt, rejected_out_of_range (a valid
  /// airspeed reading that is negative or above max_airspeed) and, in the paper form,
  /// degenerate_geometry (a leg of coinciding waypoints) leave the state and `out` as they
  /// were; not_observable when the step had nothing to learn from (no fix, no attitude, or, in
  /// the paper form, no leg), with the forecast published unchanged.
  [[nodiscard]] Status step(const Readings& in, Scalar dt, Output& out) noexcept {
    if (!all_finite(dt)) return Status::rejected_non_finite;
    if (!(dt > Scalar(0)) || dt > params_.max_dt) return Status::rejected_bad_dt;
    if (!all_finite(in.attitude.roll, in.attitude.pitch, in.attitude.yaw, in.position, in.gnss_velocity, in.airspeed,
                    in.leg_start, in.leg_end, in.wanted_course, in.target_altitude, in.air_climb_rate))
      return Status::rejected_non_finite;
    // Physical range, as the autopilot's (found by fuzz_spsa_wind_tracker: a far position made
    // the paper form's cross-track error, and so its estimates, overflow): positions, leg
    // and altitude within 1000 km, speeds below 300 m/s; rejected_out_of_range changes nothing.
    const Scalar max_pos = Scalar(1e6f), max_speed = Scalar(300);
    if (!(in.position.cwiseAbs().maxCoeff() <= max_pos && in.leg_start.cwiseAbs().maxCoeff() <= max_pos &&
          in.leg_end.cwiseAbs().maxCoeff() <= max_pos && std::abs(in.target_altitude) <= max_pos &&
          in.gnss_velocity.cwiseAbs().maxCoeff() <= max_speed && std::abs(in.air_climb_rate) <= max_speed))
      return Status::rejected_out_of_range;
    if (in.airspeed_valid && !(in.airspeed >= Scalar(0) && in.airspeed <= params_.max_airspeed))
      return Status::rejected_out_of_range;
    Status st;
    if constexpr (PaperForm) {
      st = params_.form == TrackerForm::paper ? step_paper(in, out) : step_engineered(in, dt, out);
    } else {
      st = step_engineered(in, dt, out);
    }
    if (st == Status::degenerate_geometry) return st;  // rejected before anything changed
    out.direction = theta_;
    out.strength = b_;
    out.vertical = h_;
    out.wind = forecast_;
    return st;
  }

  /// The engineered form's current parameter vector (w_n, w_e, k or V, delta).
  const Vector<Scalar, 4>& parameters() const noexcept { return x_; }

 private:
  static Vector3<Scalar> polar_wind(Scalar theta, Scalar b, Scalar h) noexcept {
    return Vector3<Scalar>(b * fast_cos(theta), b * fast_sin(theta), h);
  }

  // Section 4.3.2 as printed.
  Status step_paper(const Readings& in, Output& out) noexcept {
    const PaperParams& pp = params_.paper;
    // The leg is checked before the perturbation is drawn, so that a degenerate one changes nothing.
    const bool learn = in.gnss_valid && in.on_leg;
    LineProjection<Scalar> lp;
    if (learn &&
        project_on_line(Vector2<Scalar>(in.position.template head<2>()), in.leg_start, in.leg_end, lp) != Status::ok) {
      return Status::degenerate_geometry;
    }
    Vector3<Scalar> delta;
    for (int i = 0; i < 3; ++i) delta(i) = pp.beta * rademacher<Scalar>(gen_);
    // 4. u_t = u^_{t-1} + Delta_t: the previous forecast with the trial perturbation.
    out.perturbation = delta;
    out.control = polar_wind(theta_ + delta(0), b_ + delta(1), h_ + delta(2));
    out.airspeed_scale = Scalar(1);
    out.heading_bias = Scalar(0);
    out.airspeed = Scalar(0);
    out.samples = 0;
    out.converged = false;
    if (!learn) return Status::not_observable;
    // 2. The errors.
    const Scalar eps_theta = angle_diff(in.wanted_course, course_of(in.gnss_velocity.template head<2>()));
    const Scalar eps_b = std::abs(lp.cross_track);
    const Scalar eps_h = std::abs(-in.position(2) - in.target_altitude);
    // 5. The estimates.
    theta_ = wrap_pi(theta_ - pp.alpha1 * delta(0) * eps_theta);
    b_ = b_ - pp.alpha2 * delta(1) * eps_b;
    h_ = h_ - pp.alpha3 * delta(2) * eps_h;
    // 6. Publish the forecast.
    forecast_ = polar_wind(theta_, b_, h_);
    return Status::ok;
  }

  struct Sample {
    Scalar vn, ve, vd;  // GNSS velocity
    Scalar cos_psi, sin_psi;
    Scalar v_h;         // horizontal airspeed TAS cos(pitch); 0 without a sensor
    Scalar cos_pitch;
  };

  // The optimizer works in coordinates of equal curvature, all in m/s of ground velocity:
  // z = (w_n, w_e, (k - 1) V0, delta V0) with an airspeed sensor, (w_n, w_e, V - V0, delta V0)
  // without (V0 the nominal airspeed): a unit change of any z moves the predicted ground
  // velocity by about 1 m/s, so the loss Hessian is near 2 I and one gain fits all.
  Vector<Scalar, 4> to_z(const Vector<Scalar, 4>& x) const noexcept {
    const Scalar v0 = params_.engineered.nominal_airspeed;
    return Vector<Scalar, 4>(x(0), x(1), mode_airspeed_ ? (x(2) - Scalar(1)) * v0 : x(2) - v0, x(3) * v0);
  }
  Vector<Scalar, 4> from_z(const Vector<Scalar, 4>& z) const noexcept {
    const Scalar v0 = params_.engineered.nominal_airspeed;
    return Vector<Scalar, 4>(z(0), z(1), mode_airspeed_ ? Scalar(1) + z(2) / v0 : z(2) + v0, z(3) / v0);
  }

  // Loss of the engineered form over the window at x (physical parameters).
  Scalar loss(const Vector<Scalar, 4>& x) const noexcept {
    const EngineeredParams& e = params_.engineered;
    const Scalar cd = fast_cos(x(3)), sd = fast_sin(x(3));
    Scalar sum = Scalar(0);
    for (int i = 0; i < count_; ++i) {
      const Sample& s = window_[i];
      const Scalar c = s.cos_psi * cd - s.sin_psi * sd;  // cos(psi + delta)
      const Scalar sn = s.sin_psi * cd + s.cos_psi * sd;  // sin(psi + delta)
      const Scalar v = mode_airspeed_ ? x(2) * s.v_h : x(2) * s.cos_pitch;
      const Scalar en = s.vn - (v * c + x(0));
      const Scalar ee = s.ve - (v * sn + x(1));
      sum += en * en + ee * ee;
    }
    Scalar prior = square((x(3) - memory_(1)) / e.bias_sigma);
    prior += square((x(2) - memory_(0)) / (mode_airspeed_ ? e.scale_sigma : e.airspeed_sigma));
    // The prior weighs as one more sample of unit variance per parameter.
    return sum / static_cast<Scalar>(count_) + prior;
  }

  // The optimizer's parameters but its box, set once per set_params (the box depends on the
  // airspeed mode and is set at each start).
  void configure_optimizer() noexcept {
    const EngineeredParams& e = params_.engineered;
    typename Optimizer::Params op;
    op.gains.a = e.gain;
    op.gains.c = e.perturbation;
    op.form = GradientForm::two_measurement;
    op.seed = params_.seed;
    optimizer_.configure(op);  // in place: a temporary Optimizer costs 0.8 KB of stack
  }

  void start_optimizer() noexcept {
    const EngineeredParams& e = params_.engineered;
    const Scalar w = e.max_wind, v0 = e.nominal_airspeed;
    // Bounds: wind components +-max_wind, airspeed scale 0.7-1.3 (or airspeed 5-40 m/s),
    // heading bias +-15 deg. Only the box changes: the optimizer runs as if configured with
    // it (Spsa::set_bounds), without the full parameter check in the 10 Hz step.
    // Constructed, not comma-initialized: under -Os each comma is an out-of-line Eigen call.
    const Vector<Scalar, 4> lower(-w, -w, mode_airspeed_ ? -Scalar(0.3) * v0 : Scalar(5) - v0, -Scalar(0.26) * v0);
    const Vector<Scalar, 4> upper(w, w, mode_airspeed_ ? Scalar(0.3) * v0 : Scalar(40) - v0, Scalar(0.26) * v0);
    (void)optimizer_.set_bounds(lower, upper);  // finite, lower < upper: max_wind, v0 > 0
    Vector<Scalar, 4> z = to_z(x_);
    z = z.cwiseMax(lower).cwiseMin(upper);
    x_ = from_z(z);
    (void)optimizer_.reset(z);  // finite and inside the box
    optimizer_started_ = true;
  }

  // The mode (with or without airspeed) is fixed while the window holds samples: a new mode
  // empties the window and restarts the optimizer from the mode's prior centre.
  void switch_mode(bool airspeed) noexcept {
    count_ = head_ = 0;
    mode_airspeed_ = airspeed;
    x_(2) = memory_(0) = airspeed ? Scalar(1) : params_.engineered.nominal_airspeed;
    optimizer_started_ = false;
  }

  Status step_engineered(const Readings& in, Scalar dt, Output& out) noexcept {
    const EngineeredParams& e = params_.engineered;
    const bool have_airspeed = !pitot_fault_ && in.airspeed_valid && in.airspeed > params_.min_airspeed;
    // The airspeed sensor appeared or failed: the window's samples are of the other kind.
    if (have_airspeed != mode_airspeed_) switch_mode(have_airspeed);
    since_sample_ += dt;
    const bool can_sample = in.gnss_valid && in.gnss_fresh && in.attitude_valid;
    if (can_sample && since_sample_ >= e.sample_period) {
      since_sample_ = Scalar(0);
      Sample s;
      s.vn = in.gnss_velocity(0);
      s.ve = in.gnss_velocity(1);
      s.vd = in.gnss_velocity(2);
      s.cos_psi = fast_cos(in.attitude.yaw);
      s.sin_psi = fast_sin(in.attitude.yaw);
      s.cos_pitch = fast_cos(in.attitude.pitch);
      s.v_h = have_airspeed ? in.airspeed * s.cos_pitch : Scalar(0);
      window_[head_] = s;
      head_ = (head_ + 1) % Window;
      if (count_ < Window) ++count_;
      // The vertical component: the vertical triangle, GNSS climb against the climb flown
      // through the air (the altitude loop's setpoint; pitch would carry the angle of attack),
      // low-passed: w_down = v_down,GNSS + climb_air.
      const Scalar w_d = s.vd + in.air_climb_rate;
      const Scalar kv = e.sample_period / (e.vertical_time_constant + e.sample_period);
      vertical_ += kv * (clamp(w_d, -Scalar(10), Scalar(10)) - vertical_);
    }
    out.perturbation.setZero();
    out.samples = count_;
    out.converged = count_ >= e.min_samples;
    Status result = can_sample ? Status::ok : Status::not_observable;
    if (count_ >= e.min_samples) {
      if (!optimizer_started_) start_optimizer();
      for (int it = 0; it < e.iterations_per_step; ++it) {
        for (int m = 0; m < 2; ++m) {
          const Status s = optimizer_.tell(loss(from_z(optimizer_.ask())));
          if (s != Status::ok) result = s;
        }
      }
      x_ = from_z(optimizer_.x());
      out.perturbation = e.perturbation * optimizer_.perturbation().template head<3>();
      memory_ += dt / (e.memory_time_constant + dt) * (Vector2<Scalar>(x_(2), x_(3)) - memory_);
      if (mode_airspeed_ && std::abs(x_(2) - Scalar(1)) > e.pitot_fault_scale) {
        // The Pitot cannot be this far off a healthy scale: stop using it.
        pitot_fault_ = true;
        switch_mode(false);
        result = Status::sensor_fault;
      }
    }
    // Published wind: the corrected triangle on a fresh fix, else the window estimate.
    Vector2<Scalar> target(x_(0), x_(1));
    if (can_sample && count_ >= e.min_samples) {
      const Scalar v = mode_airspeed_ ? x_(2) * in.airspeed * fast_cos(in.attitude.pitch)
                                      : x_(2) * fast_cos(in.attitude.pitch);
      const Scalar psi = in.attitude.yaw + x_(3);
      target = Vector2<Scalar>(in.gnss_velocity(0) - v * fast_cos(psi), in.gnss_velocity(1) - v * fast_sin(psi));
    }
    if (!published_started_) {
      published_ = target;
      published_started_ = true;
    } else {
      published_ += dt / (e.publish_time_constant + dt) * (target - published_);
    }
    // Constructed: smaller than a comma initializer under -Os.
    forecast_ = Vector3<Scalar>(published_(0), published_(1), vertical_);
    theta_ = fast_atan2(forecast_(1), forecast_(0));
    b_ = forecast_.template head<2>().norm();
    h_ = vertical_;
    out.control = forecast_;
    out.airspeed_scale = mode_airspeed_ ? x_(2) : Scalar(1);
    out.airspeed = mode_airspeed_ ? Scalar(0) : x_(2);
    out.heading_bias = x_(3);
    out.pitot_fault = pitot_fault_;
    return result;
  }

  Params params_{};
  Pcg32 gen_{1u};
  // Paper-form state (also the published polar form of the engineered estimate).
  Scalar theta_{0}, b_{0}, h_{0};
  Vector3<Scalar> forecast_{Vector3<Scalar>::Zero()};
  // Engineered-form state.
  Sample window_[static_cast<std::size_t>(Window)]{};
  int count_{0}, head_{0};
  Scalar since_sample_{0};
  bool mode_airspeed_{true};
  bool optimizer_started_{false};
  Optimizer optimizer_{};
  Vector<Scalar, 4> x_{Vector<Scalar, 4>::Zero()};
  Scalar vertical_{0};
  Vector2<Scalar> memory_{Scalar(1), Scalar(0)};  ///< centres of the priors on (k or V, delta)
  Vector2<Scalar> published_{Vector2<Scalar>::Zero()};
  bool published_started_{false};
  bool pitot_fault_{false};
};

}  // namespace leeway

// Ekf2Wind<Scalar>: an EKF2-like wind estimate, the wind a fixed-wing PX4 v1.14 hands NPFG
// (FixedwingPositionControl subscribes to the `wind` topic, which EKF2 publishes; the airspeed
// selector's WindEstimator, leeway's WindEkf, publishes `airspeed_wind`). A reduced filter, not
// EKF2: there are no EKF2 reference outputs in this project, so nothing here is checked against
// EKF2's own numbers; what is EKF2's is the fusion logic and the parameters below.
//
// States x = (v_n, v_e, w_n, w_e): horizontal ground velocity and wind [m/s]. EKF2 carries 24
// states (attitude, velocity, position, IMU biases, magnetic field, wind) and propagates the
// velocity with the accelerometer. leeway's autopilot has no accelerometer reading
// (AutopilotReadings: attitude, body rates, GNSS, airspeed, baro), so the velocity is propagated
// with the body rates instead: the air-relative velocity v - w turns at the yaw rate
// psi_dot = (q sin(roll) + r cos(roll)) / cos(pitch) of a coordinated turn, v' = w + Rot(psi_dot
// dt)(v - w), and every acceleration that model leaves out (airspeed changes, sideslip,
// turbulence, a turn-rate error) is white process noise on the velocity (velocity_nsd).
//
// Fusion as EKF2 v1.14 fuses with GNSS aiding:
//  - GNSS horizontal velocity, two scalar updates with the full gain, noise EKF2_GPS_V_NOISE
//    (leeway has no receiver speed accuracy, which EKF2 takes when it is larger), gate
//    EKF2_GPS_V_GATE.
//  - True airspeed |v - w| with the GNSS down velocity as the vertical component (EKF2 fuses TAS
//    without a scale state; EAS = TAS assumed, eas2tas = 1), noise EKF2_EAS_NOISE, gate
//    EKF2_TAS_GATE, only above EKF2_ARSP_THR.
//  - A synthetic zero sideslip b_y / b_x of the body-axis air velocity b = R^T (v - w), noise
//    EKF2_BETA_NOISE, gate EKF2_BETA_GATE, at most every 150 ms (EKF2's beta_avg_ft_us).
//  - Airspeed and sideslip update the wind states only (EKF2 zeroes every other gain while it is
//    not wind dead-reckoning, i.e. while GNSS aids it: airspeed_fusion.cpp, sideslip_fusion.cpp);
//    leeway applies that restricted gain in the Joseph form (valid for any gain), EKF2 in the
//    P - K H P form followed by a symmetrization.
//  - Gates as EKF2's: test ratio y^2 / (gate^2 S) passes at <= 1, i.e. NIS <= gate^2.
//  - Initialization from the first airspeed above the threshold: w = v_gnss - tas (cos yaw,
//    sin yaw) with the covariance of that triangle (GNSS velocity, heading, sideslip (15 deg)^2
//    and airspeed variances, as EKF2's resetWindUsingAirspeed), and the velocity from the fix.
//    Unlike EKF2, which resets the wind block alone, the wind-velocity cross-covariance of that
//    triangle (dw/dv = I) is kept. Without an airspeed, sideslip fusion starts the wind at zero
//    with EKF2's initial_wind_uncertainty (1 m/s).
//
// What the reduction loses against the full filter: (1) the wind's correlation with the states
// left out (attitude, heading in particular, accelerometer biases, position): EKF2's airspeed and
// sideslip fusions read the heading from its own yaw state and correct it through the
// correlations, here the heading is a reading with no state and a heading error goes straight
// into the wind (as in the WindEkf); (2) the IMU: the velocity between fixes comes from a
// constant-airspeed coordinated-turn model, not from a measured acceleration, so it is much less
// certain (velocity_nsd) and the velocity-wind correlation the turns create is weaker than with
// an accelerometer; airspeed and sideslip still move only the wind, as in EKF2. (3) EKF2's
// delayed fusion horizon (GNSS at EKF2_GPS_DELAY) is not modelled: a fix is fused on arrival.
// The wind variance this filter publishes is its own P, as the `wind` topic publishes EKF2's
// (variance_north, variance_east).
//
// Parameter sources (looked up, not guessed):
//  EKF2_WIND_NSD 1e-2 m/s^2/sqrt(Hz), EKF2_GPS_V_NOISE 0.3 m/s, EKF2_GPS_V_GATE 5 SD,
//  EKF2_EAS_NOISE 1.4 m/s, EKF2_TAS_GATE 3 SD, EKF2_BETA_NOISE 0.3, EKF2_BETA_GATE 5 SD,
//  EKF2_ARSP_THR 0 and EKF2_FUSE_BETA 0 by default: src/modules/ekf2/ekf2_params.c of a
//  PX4 v1.14.3 tree. Fixed wing: EKF2_ARSP_THR 8 m/s, EKF2_FUSE_BETA 1:
//  ROMFS/px4fmu_common/init.d/rc.fw_defaults (the same two lines in the v1.13 and the current
//  tree). beta_avg_ft_us 150 ms and initial_wind_uncertainty 1 m/s:
//  src/modules/ekf2/EKF/common.h; sideslip variance (15 deg)^2 at a wind reset and the
//  wind-only gains: src/modules/ekf2/EKF/airspeed_fusion.cpp, sideslip_fusion.cpp.
// Allocation-free, float or double.
#pragma once

#include <cmath>
#include <limits>

#include "leeway/core/angles.hpp"
#include "leeway/core/rotation.hpp"
#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"

namespace leeway {

/// The last innovation of one kind of measurement, as EKF2 publishes it (estimator_aid_source):
/// y = z - h(x), its variance S = H P H^T + R, the test ratio y^2 / (gate^2 S) (passes <= 1)
/// and whether it was fused.
template <class Scalar>
struct Ekf2Innovation {
  Scalar innovation{0};
  Scalar variance{0};
  Scalar test_ratio{0};
  bool fused{false};
};

namespace detail {
/// The models of Ekf2Wind on x = (v_n, v_e, w_n, w_e), as plain types (models.hpp interface) so
/// that their Jacobians can be checked against finite differences.
template <class Scalar>
struct Ekf2TurnProcess {
  Scalar yaw_rate{0};  ///< [rad/s]
  /// v' = w + Rot(yaw_rate dt) (v - w), w' = w.
  Vector<Scalar, 4> propagate(const Vector<Scalar, 4>& x, Scalar dt) const noexcept {
    const SinCos<Scalar> sc = fast_sin_cos(yaw_rate * dt);
    const Scalar c = sc.cos, s = sc.sin;
    const Scalar rn = x(0) - x(2), re = x(1) - x(3);
    return Vector<Scalar, 4>(x(2) + c * rn - s * re, x(3) + s * rn + c * re, x(2), x(3));
  }
  /// [[Rot, I - Rot], [0, I]].
  Eigen::Matrix<Scalar, 4, 4> jacobian(const Vector<Scalar, 4>&, Scalar dt) const noexcept {
    const SinCos<Scalar> sc = fast_sin_cos(yaw_rate * dt);
    const Scalar c = sc.cos, s = sc.sin;
    Eigen::Matrix<Scalar, 4, 4> f = Eigen::Matrix<Scalar, 4, 4>::Identity();
    f(0, 0) = c;
    f(0, 1) = -s;
    f(1, 0) = s;
    f(1, 1) = c;
    f(0, 2) = Scalar(1) - c;
    f(0, 3) = s;
    f(1, 2) = -s;
    f(1, 3) = Scalar(1) - c;
    return f;
  }
};

/// True airspeed |(v_n - w_n, v_e - w_e, v_d)|; H = (r_n, r_e, -r_n, -r_e) / |r|.
template <class Scalar>
struct Ekf2AirspeedModel {
  static constexpr int size = 1;
  Scalar down_velocity{0};  ///< GNSS v_d [m/s]
  Vector<Scalar, 1> measure(const Vector<Scalar, 4>& x, Eigen::Matrix<Scalar, 1, 4>& h) const noexcept {
    const Scalar rn = x(0) - x(2), re = x(1) - x(3);
    const Scalar n = std::sqrt(rn * rn + re * re + down_velocity * down_velocity);
    h << rn / n, re / n, -rn / n, -re / n;
    return Vector<Scalar, 1>(n);
  }
  Vector<Scalar, 1> measure(const Vector<Scalar, 4>& x) const noexcept {
    Eigen::Matrix<Scalar, 1, 4> h;
    return measure(x, h);
  }
  Eigen::Matrix<Scalar, 1, 4> jacobian(const Vector<Scalar, 4>& x) const noexcept {
    Eigen::Matrix<Scalar, 1, 4> h;
    (void)measure(x, h);
    return h;
  }
};

/// Sideslip b_y / b_x with b = R^T (v_n - w_n, v_e - w_e, v_d), R body to NED.
/// d(b_y / b_x)/dr_j = (R(j, 1) - beta R(j, 0)) / b_x for the NED component j of the air
/// velocity r; dr/dv = I, dr/dw = -I on the horizontal components.
template <class Scalar>
struct Ekf2SideslipModel {
  static constexpr int size = 1;
  Scalar down_velocity{0};                                     ///< GNSS v_d [m/s]
  Matrix3<Scalar> body_to_ned = Matrix3<Scalar>::Identity();  ///< R
  Vector<Scalar, 1> measure(const Vector<Scalar, 4>& x, Eigen::Matrix<Scalar, 1, 4>& h) const noexcept {
    const Vector3<Scalar> r(x(0) - x(2), x(1) - x(3), down_velocity);
    const Vector3<Scalar> b = body_to_ned.transpose() * r;
    const Scalar inv = Scalar(1) / b(0);
    const Scalar beta = b(1) * inv;
    const Scalar dn = (body_to_ned(0, 1) - beta * body_to_ned(0, 0)) * inv;
    const Scalar de = (body_to_ned(1, 1) - beta * body_to_ned(1, 0)) * inv;
    h << dn, de, -dn, -de;
    return Vector<Scalar, 1>(beta);
  }
  Vector<Scalar, 1> measure(const Vector<Scalar, 4>& x) const noexcept {
    Eigen::Matrix<Scalar, 1, 4> h;
    return measure(x, h);
  }
  Eigen::Matrix<Scalar, 1, 4> jacobian(const Vector<Scalar, 4>& x) const noexcept {
    Eigen::Matrix<Scalar, 1, 4> h;
    (void)measure(x, h);
    return h;
  }
};
}  // namespace detail

/// EKF2-like wind on (v_n, v_e, w_n, w_e): see the file comment for what is EKF2's and what is not.
template <class Scalar>
class Ekf2Wind {
 public:
  static constexpr int size = 4;
  using State = Vector<Scalar, 4>;
  using Covariance = Eigen::Matrix<Scalar, 4, 4>;
  using Innovation = Ekf2Innovation<Scalar>;

  /// Parameters: PX4 v1.14 EKF2 with the fixed-wing settings where EKF2 has the parameter
  /// (sources in the file comment), leeway's own choice where it has none (marked "chosen").
  struct Params {
    Scalar wind_nsd{Scalar(0.01f)};            ///< EKF2_WIND_NSD [m/s^2/sqrt(Hz)]
    /// Velocity random walk standing in for the accelerometer [m/s^2/sqrt(Hz)]; chosen: covers
    /// the constant-airspeed turn model's misses (airspeed-hold changes, light-to-moderate
    /// turbulence; EKF2's own EKF2_ACC_NOISE 0.35 m/s^2 is the noise of a measured acceleration).
    Scalar velocity_nsd{Scalar(0.5f)};
    Scalar gnss_velocity_noise{Scalar(0.3f)};  ///< EKF2_GPS_V_NOISE [m/s]
    Scalar gnss_velocity_gate{Scalar(5)};      ///< EKF2_GPS_V_GATE [SD]
    Scalar airspeed_noise{Scalar(1.4f)};       ///< EKF2_EAS_NOISE [m/s] (EAS = TAS)
    Scalar airspeed_gate{Scalar(3)};           ///< EKF2_TAS_GATE [SD]
    /// EKF2_ARSP_THR [m/s]: 8 on fixed wing (rc.fw_defaults; EKF2's own default 0 = no airspeed fusion).
    Scalar airspeed_threshold{Scalar(8)};
    Scalar airspeed_max{Scalar(100)};          ///< above this a reading is out of range [m/s]; chosen
    /// EKF2_FUSE_BETA: true on fixed wing (rc.fw_defaults; EKF2's own default false).
    bool fuse_sideslip{true};
    Scalar sideslip_noise{Scalar(0.3f)};       ///< EKF2_BETA_NOISE [rad]
    Scalar sideslip_gate{Scalar(5)};           ///< EKF2_BETA_GATE [SD]
    Scalar sideslip_interval{Scalar(0.15f)};   ///< EKF2 beta_avg_ft_us 150 ms [s]
    Scalar reset_sideslip_variance{Scalar(0.0685389f)};  ///< (15 deg)^2 at a wind reset (EKF2) [rad^2]
    Scalar initial_wind_uncertainty{Scalar(1)};  ///< EKF2 initial_wind_uncertainty [m/s] (no airspeed)
    /// Heading variance of the attitude reading at a wind reset [rad^2]; chosen (EKF2 takes its
    /// yaw state's): sd 0.1 rad, as the WindEkf's initial_heading_variance.
    Scalar heading_variance{Scalar(0.01f)};
    Scalar dt_max{Scalar(1)};                  ///< longest prediction step [s]

    bool valid() const noexcept {
      return all_finite(wind_nsd, velocity_nsd, gnss_velocity_noise, gnss_velocity_gate, airspeed_noise, airspeed_gate,
                        airspeed_threshold, airspeed_max, sideslip_noise, sideslip_gate, sideslip_interval,
                        reset_sideslip_variance, initial_wind_uncertainty, heading_variance, dt_max) &&
             wind_nsd >= Scalar(0) && velocity_nsd > Scalar(0) && gnss_velocity_noise > Scalar(0) &&
             gnss_velocity_gate >= Scalar(1) && airspeed_noise > Scalar(0) && airspeed_gate >= Scalar(1) &&
             airspeed_threshold > Scalar(0) && airspeed_threshold < airspeed_max && sideslip_noise > Scalar(0) &&
             sideslip_gate >= Scalar(1) && sideslip_interval >= Scalar(0) && reset_sideslip_variance >= Scalar(0) &&
             initial_wind_uncertainty > Scalar(0) && heading_variance >= Scalar(0) && dt_max > Scalar(0);
    }
  };

  Ekf2Wind() noexcept { (void)set_params(Params{}); }

  /// Sets the parameters (kept when invalid: invalid_params).
  [[nodiscard]] Status set_params(const Params& p) noexcept {
    if (!p.valid()) return Status::invalid_params;
    params_ = p;
    return Status::ok;
  }
  const Params& params() const noexcept { return params_; }

  /// Forgets the estimate (the next init starts again).
  void reset() noexcept { *this = Ekf2Wind(params_); }

  /// Starts from a GNSS velocity (NED) and the heading: with a true airspeed above the
  /// threshold, the wind of the triangle and its covariance (EKF2's reset from airspeed); with
  /// tas = 0 (no airspeed), zero wind with variance initial_wind_uncertainty^2 per axis (EKF2's
  /// start from sideslip alone). Rejected, state unchanged: rejected_non_finite;
  /// rejected_out_of_range (tas neither 0 nor in (airspeed_threshold, airspeed_max]).
  [[nodiscard]] Status init(const Vector3<Scalar>& ground_velocity, Scalar yaw, Scalar true_airspeed) noexcept {
    if (!all_finite(ground_velocity, yaw, true_airspeed)) return Status::rejected_non_finite;
    const bool from_airspeed = true_airspeed > params_.airspeed_threshold && true_airspeed <= params_.airspeed_max;
    if (!from_airspeed && true_airspeed != Scalar(0)) return Status::rejected_out_of_range;
    const Scalar rv = params_.gnss_velocity_noise * params_.gnss_velocity_noise;
    State x;
    Covariance p = Covariance::Zero();
    x(0) = ground_velocity(0);
    x(1) = ground_velocity(1);
    p(0, 0) = p(1, 1) = rv;
    if (from_airspeed) {
      // w = v - V (cos, sin)(yaw): dw/dv = I, dw/dyaw = V (sin, -cos), dw/dV = -(cos, sin).
      // The sideslip adds to the heading variance (the air velocity's direction is yaw + beta).
      const SinCos<Scalar> sc = fast_sin_cos(yaw);
      const Scalar c = sc.cos, s = sc.sin;
      const Scalar v2 = true_airspeed * true_airspeed;
      const Scalar across = (params_.heading_variance + params_.reset_sideslip_variance) * v2;
      const Scalar along = params_.airspeed_noise * params_.airspeed_noise;
      x(2) = ground_velocity(0) - true_airspeed * c;
      x(3) = ground_velocity(1) - true_airspeed * s;
      p(2, 2) = rv + across * s * s + along * c * c;
      p(3, 3) = rv + across * c * c + along * s * s;
      p(2, 3) = p(3, 2) = (along - across) * c * s;
      p(0, 2) = p(2, 0) = rv;
      p(1, 3) = p(3, 1) = rv;
    } else {
      x(2) = x(3) = Scalar(0);
      p(2, 2) = p(3, 3) = params_.initial_wind_uncertainty * params_.initial_wind_uncertainty;
    }
    x_ = x;
    p_ = p;
    initialized_ = true;
    since_sideslip_ = params_.sideslip_interval;  // due at the first chance
    airspeed_innovation_ = Innovation{};
    sideslip_innovation_ = Innovation{};
    return Status::ok;
  }

  /// Propagates over dt [s] with the yaw rate [rad/s] (coordinated turn of the air velocity).
  /// Rejected, state unchanged: not_initialized; rejected_non_finite; rejected_bad_dt (dt <= 0
  /// or > dt_max); rejected_out_of_range (|yaw_rate| > 10 rad/s).
  [[nodiscard]] Status predict(Scalar dt, Scalar yaw_rate) noexcept {
    if (!initialized_) return Status::not_initialized;
    if (!all_finite(dt, yaw_rate)) return Status::rejected_non_finite;
    if (!(dt > Scalar(0)) || dt > params_.dt_max) return Status::rejected_bad_dt;
    if (!(std::abs(yaw_rate) <= Scalar(10))) return Status::rejected_out_of_range;
    detail::Ekf2TurnProcess<Scalar> f{yaw_rate};
    const State x = f.propagate(x_, dt);
    const Covariance fj = f.jacobian(x_, dt);
    Covariance p = fj * p_ * fj.transpose();
    const Scalar qv = params_.velocity_nsd * params_.velocity_nsd * dt;
    const Scalar qw = params_.wind_nsd * params_.wind_nsd * dt;
    p(0, 0) += qv;
    p(1, 1) += qv;
    p(2, 2) += qw;
    p(3, 3) += qw;
    return commit(x, p, [this, dt] { since_sideslip_ += dt; });
  }

  /// Fuses a GNSS horizontal velocity (north, east) [m/s], north then east, each with its own
  /// gate (EKF2_GPS_V_GATE). Returns ok when both were fused, rejected_gated when either was
  /// gated (the other may have been fused). Rejected, state unchanged: not_initialized,
  /// rejected_non_finite, rejected_out_of_range (a component above 300 m/s).
  [[nodiscard]] Status fuse_gnss_velocity(const Vector2<Scalar>& v) noexcept {
    if (!initialized_) return Status::not_initialized;
    if (!all_finite(v)) return Status::rejected_non_finite;
    if (!(v.cwiseAbs().maxCoeff() <= Scalar(300))) return Status::rejected_out_of_range;
    const Scalar r = params_.gnss_velocity_noise * params_.gnss_velocity_noise;
    Status result = Status::ok;
    for (int axis = 0; axis < 2; ++axis) {
      Eigen::Matrix<Scalar, 1, 4> h = Eigen::Matrix<Scalar, 1, 4>::Zero();
      h(0, axis) = Scalar(1);
      Innovation rec;
      const Status st = fuse_scalar(v(axis) - x_(axis), h, r, params_.gnss_velocity_gate, false, rec);
      if (st != Status::ok) result = st;
    }
    return result;
  }

  /// Fuses a true airspeed [m/s] with the GNSS down velocity [m/s] (wind states only).
  /// not_observable below airspeed_threshold (EKF2 fuses nothing there). Rejected, state
  /// unchanged: not_initialized, rejected_non_finite, rejected_out_of_range (negative or above
  /// airspeed_max), rejected_gated (EKF2_TAS_GATE; the innovation record says why).
  [[nodiscard]] Status fuse_airspeed(Scalar true_airspeed, Scalar down_velocity) noexcept {
    if (!initialized_) return Status::not_initialized;
    if (!all_finite(true_airspeed, down_velocity)) return Status::rejected_non_finite;
    if (!(true_airspeed >= Scalar(0) && true_airspeed <= params_.airspeed_max)) return Status::rejected_out_of_range;
    if (!(true_airspeed > params_.airspeed_threshold)) return Status::not_observable;
    detail::Ekf2AirspeedModel<Scalar> m{down_velocity};
    Eigen::Matrix<Scalar, 1, 4> h;
    const Scalar z = m.measure(x_, h)(0);
    if (!(z > Scalar(1e-3f))) return Status::not_observable;
    return fuse_scalar(true_airspeed - z, h, params_.airspeed_noise * params_.airspeed_noise, params_.airspeed_gate,
                       true, airspeed_innovation_);
  }

  /// Fuses the synthetic zero sideslip with the attitude (body to NED) and the GNSS down
  /// velocity (wind states only), at most every sideslip_interval of predicted time.
  /// not_observable when not due, when switched off (fuse_sideslip false), or when the air
  /// velocity is not forward (body x below 1 m/s). Rejected, state unchanged: not_initialized,
  /// rejected_non_finite, degenerate_geometry (zero quaternion), rejected_gated (EKF2_BETA_GATE).
  [[nodiscard]] Status fuse_sideslip(const Quaternion<Scalar>& attitude, Scalar down_velocity) noexcept {
    if (!initialized_) return Status::not_initialized;
    if (!all_finite(attitude.coeffs(), down_velocity)) return Status::rejected_non_finite;
    const Scalar n2 = attitude.squaredNorm();
    if (!(n2 > Scalar(1e-12f))) return Status::degenerate_geometry;
    if (!params_.fuse_sideslip || since_sideslip_ < params_.sideslip_interval) return Status::not_observable;
    Quaternion<Scalar> q;
    q.coeffs() = attitude.coeffs() * (Scalar(1) / std::sqrt(n2));
    detail::Ekf2SideslipModel<Scalar> m;
    m.down_velocity = down_velocity;
    m.body_to_ned = q.toRotationMatrix();
    const Vector3<Scalar> r(x_(0) - x_(2), x_(1) - x_(3), down_velocity);
    if (!(m.body_to_ned.col(0).dot(r) > Scalar(1))) return Status::not_observable;
    Eigen::Matrix<Scalar, 1, 4> h;
    const Scalar beta = m.measure(x_, h)(0);
    const Status st = fuse_scalar(Scalar(0) - beta, h, params_.sideslip_noise * params_.sideslip_noise,
                                  params_.sideslip_gate, true, sideslip_innovation_);
    // EKF2 times the next synthetic sideslip from the last fused one.
    if (st == Status::ok) since_sideslip_ = Scalar(0);
    return st;
  }

  bool initialized() const noexcept { return initialized_; }
  /// Wind (north, east) [m/s], blowing toward.
  Vector2<Scalar> wind() const noexcept { return x_.template tail<2>(); }
  /// The wind's variance (north, east) [m^2/s^2]: the `wind` topic's variance_north/_east.
  Vector2<Scalar> wind_variance() const noexcept { return Vector2<Scalar>(p_(2, 2), p_(3, 3)); }
  /// Ground velocity (north, east) [m/s].
  Vector2<Scalar> velocity() const noexcept { return x_.template head<2>(); }
  const State& state() const noexcept { return x_; }
  const Covariance& covariance() const noexcept { return p_; }
  /// Last airspeed and sideslip innovations (EKF2's tas_innov / beta_innov and their variances).
  const Innovation& airspeed_innovation() const noexcept { return airspeed_innovation_; }
  const Innovation& sideslip_innovation() const noexcept { return sideslip_innovation_; }

 private:
  explicit Ekf2Wind(const Params& p) noexcept : params_(p) {}

  // Commits x, P (symmetrized) when finite; then runs on_ok.
  template <class OnOk>
  Status commit(const State& x, Covariance& p, OnOk&& on_ok) noexcept {
    p = Scalar(0.5f) * (p + p.transpose()).eval();
    if (!all_finite(x, p)) return Status::rejected_non_finite;
    x_ = x;
    p_ = p;
    on_ok();
    return Status::ok;
  }

  // A scalar update with innovation y, Jacobian h, noise r and a gate of `gate` SD; with
  // wind_only the gain on the velocity states is zeroed (EKF2's update_wind_only) and the
  // covariance follows the Joseph form for that gain. Records the innovation.
  Status fuse_scalar(Scalar y, const Eigen::Matrix<Scalar, 1, 4>& h, Scalar r, Scalar gate, bool wind_only,
                     Innovation& rec) noexcept {
    const Vector<Scalar, 4> b = p_ * h.transpose();
    const Scalar s = h.dot(b) + r;
    if (!all_finite(y, s) || !(s >= r) || !(s > Scalar(0))) return Status::numerically_singular;
    const Scalar ratio = y * y / (gate * gate * s);
    rec.innovation = y;
    rec.variance = s;
    rec.test_ratio = ratio;
    rec.fused = false;
    if (!(ratio <= Scalar(1))) return Status::rejected_gated;
    Vector<Scalar, 4> k = b / s;
    if (wind_only) k.template head<2>().setZero();
    const State x = x_ + k * y;
    const Covariance a = Covariance::Identity() - k * h;
    Covariance p = a * p_ * a.transpose() + (r * k) * k.transpose();
    const Status st = commit(x, p, [] {});
    rec.fused = st == Status::ok;
    return st == Status::ok ? Status::ok : Status::numerically_singular;
  }

  Params params_{};
  State x_ = State::Zero();
  Covariance p_ = Covariance::Identity();
  bool initialized_{false};
  Scalar since_sideslip_{0};
  Innovation airspeed_innovation_{};
  Innovation sideslip_innovation_{};
};

}  // namespace leeway

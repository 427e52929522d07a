// WindEkf<Scalar>: wind (north, east) and airspeed scale from true airspeed and a synthetic
// zero sideslip, the estimator stock PX4 flies (src/lib/wind_estimator, v1.14): state
// x = (w_n, w_e, k), airspeed model z = k |v_ground - w| (v_ground NED, wind down = 0),
// sideslip model beta = v_y / v_x of the relative air velocity in body axes. Built on
// leeway::Ekf (Joseph form, symmetrization, variance caps, sigma gates). Initialized from
// the first valid airspeed through the wind triangle, never from zero wind (PX4-ECL#399).
#pragma once

#include <cmath>
#include <cstdint>

#include "leeway/core/rotation.hpp"
#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"
#include "leeway/filter/ekf.hpp"
#include "leeway/filter/models.hpp"
#include "leeway/wind/wind_triangle.hpp"

namespace leeway {

/// Airspeed measurement of the wind state: z = k |v_ground - (w_n, w_e, 0)|.
/// dz/dw = -k (v_ground - w)_h^T / |v_ground - w|, dz/dk = |v_ground - w|.
template <class Scalar>
struct AirspeedModel {
  static constexpr int size = 1;
  Vector3<Scalar> ground_velocity = Vector3<Scalar>::Zero();  ///< NED [m/s]
  Scalar variance{Scalar(1.96f)};                             ///< R [m^2/s^2]

  Vector<Scalar, 1> measure(const Vector<Scalar, 3>& x, Eigen::Matrix<Scalar, 1, 3>& h) const noexcept {
    const Vector3<Scalar> rel(ground_velocity(0) - x(0), ground_velocity(1) - x(1), ground_velocity(2));
    const Scalar n = rel.norm();
    const Scalar kn = x(2) / n;
    h << -kn * rel(0), -kn * rel(1), n;
    return Vector<Scalar, 1>(x(2) * n);
  }
  Vector<Scalar, 1> measure(const Vector<Scalar, 3>& x) const noexcept {
    const Vector3<Scalar> rel(ground_velocity(0) - x(0), ground_velocity(1) - x(1), ground_velocity(2));
    return Vector<Scalar, 1>(x(2) * rel.norm());
  }
  Eigen::Matrix<Scalar, 1, 3> jacobian(const Vector<Scalar, 3>& x) const noexcept {
    Eigen::Matrix<Scalar, 1, 3> h;
    (void)measure(x, h);
    return h;
  }
  Eigen::Matrix<Scalar, 1, 1> noise() const noexcept { return Eigen::Matrix<Scalar, 1, 1>::Constant(variance); }
};

/// Sideslip of the wind state: beta = b_y / b_x with b = R^T (v_ground - (w_n, w_e, 0)), the
/// small-angle form PX4 fuses. db/dw_n = -R^T e_n = -(row 0 of R)^T, db/dw_e = -(row 1 of R)^T.
template <class Scalar>
struct SideslipModel {
  static constexpr int size = 1;
  Vector3<Scalar> ground_velocity = Vector3<Scalar>::Zero();  ///< NED [m/s]
  Matrix3<Scalar> body_to_ned = Matrix3<Scalar>::Identity();  ///< R
  Scalar variance{Scalar(0.0225f)};                           ///< R [rad^2]

  Vector<Scalar, 1> measure(const Vector<Scalar, 3>& x, Eigen::Matrix<Scalar, 1, 3>& h) const noexcept {
    const Vector3<Scalar> rel(ground_velocity(0) - x(0), ground_velocity(1) - x(1), ground_velocity(2));
    const Vector3<Scalar> b = body_to_ned.transpose() * rel;
    const Scalar inv = Scalar(1) / b(0);
    // d(b_y / b_x)/dw = (db_y b_x - b_y db_x) / b_x^2 with db/dw_j = -R(j, :)^T.
    h(0, 0) = (-body_to_ned(0, 1) + b(1) * inv * body_to_ned(0, 0)) * inv;
    h(0, 1) = (-body_to_ned(1, 1) + b(1) * inv * body_to_ned(1, 0)) * inv;
    h(0, 2) = Scalar(0);
    return Vector<Scalar, 1>(b(1) * inv);
  }
  Vector<Scalar, 1> measure(const Vector<Scalar, 3>& x) const noexcept {
    Eigen::Matrix<Scalar, 1, 3> h;
    return measure(x, h);
  }
  Eigen::Matrix<Scalar, 1, 3> jacobian(const Vector<Scalar, 3>& x) const noexcept {
    Eigen::Matrix<Scalar, 1, 3> h;
    (void)measure(x, h);
    return h;
  }
  Eigen::Matrix<Scalar, 1, 1> noise() const noexcept { return Eigen::Matrix<Scalar, 1, 1>::Constant(variance); }
};

/// Wind and airspeed-scale EKF from air data (3 states: w_n, w_e, k).
template <class Scalar>
class WindEkf {
 public:
  using State = Vector<Scalar, 3>;
  using Covariance = Eigen::Matrix<Scalar, 3, 3>;

  /// Parameters; defaults from PX4 v1.14 (airspeed_selector / wind_estimator parameters)
  /// where it has one.
  struct Params {
    Scalar wind_noise_density{Scalar(0.01f)};   ///< wind random walk [m^2/s^3] (ASPD_WIND_NSD 0.1^2)
    Scalar scale_noise_density{Scalar(1e-8f)};  ///< scale random walk [1/s] (ASPD_SCALE_NSD 1e-4^2)
    Scalar airspeed_variance{Scalar(1.96f)};    ///< [m^2/s^2] (ASPD_TAS_NOISE 1.4 m/s)
    Scalar sideslip_variance{Scalar(0.0225f)};  ///< [rad^2] (0.15 rad, as the issue quotes v1.14)
    Scalar airspeed_gate{Scalar(3)};            ///< [sigma] (ASPD_TAS_GATE)
    Scalar sideslip_gate{Scalar(1)};            ///< [sigma] (ASPD_BETA_GATE)
    Scalar wind_variance_max{Scalar(25)};       ///< cap [m^2/s^2] (PX4 wind estimator)
    Scalar scale_variance_max{Scalar(0.1f)};    ///< cap (PX4 wind estimator)
    Scalar scale_min{Scalar(0.5f)};             ///< plausible scale range, re-initialized outside
    Scalar scale_max{Scalar(2)};
    Scalar initial_scale_variance{Scalar(0.01f)};      ///< k sd 0.1 at initialization
    Scalar initial_velocity_variance{Scalar(0.25f)};   ///< GNSS velocity variance at init [m^2/s^2]
    Scalar initial_heading_variance{Scalar(0.01f)};    ///< heading (and sideslip) variance at init [rad^2]
    Scalar airspeed_min{Scalar(5)};             ///< below this no initialization or re-initialization [m/s]
    Scalar airspeed_max{Scalar(100)};           ///< above this a reading is out of range [m/s]
    Scalar dt_max{Scalar(1)};                   ///< longest prediction step [s]
    Scalar reinit_after{Scalar(5)};             ///< continuous airspeed rejection before re-init [s]
    Scalar frozen_after{Scalar(2)};             ///< bit-identical airspeed readings this long: fault [s]
    Scalar recover_after{Scalar(5)};            ///< consistent readings this long clear a fault [s]

    bool valid() const noexcept {
      const bool pos = wind_noise_density >= Scalar(0) && scale_noise_density >= Scalar(0) &&
                       airspeed_variance > Scalar(0) && sideslip_variance > Scalar(0) && airspeed_gate > Scalar(0) &&
                       sideslip_gate > Scalar(0) && wind_variance_max > Scalar(0) && scale_variance_max > Scalar(0) &&
                       initial_scale_variance > Scalar(0) && initial_velocity_variance >= Scalar(0) &&
                       initial_heading_variance >= Scalar(0) && dt_max > Scalar(0) && reinit_after > Scalar(0) &&
                       frozen_after > Scalar(0) && recover_after > Scalar(0);
      const bool order = Scalar(0) < scale_min && scale_min < Scalar(1) && Scalar(1) < scale_max &&
                         Scalar(0) <= airspeed_min && airspeed_min < airspeed_max;
      return pos && order &&
             all_finite(wind_noise_density, scale_noise_density, airspeed_variance, sideslip_variance, airspeed_gate,
                        sideslip_gate, wind_variance_max, scale_variance_max, initial_scale_variance,
                        initial_velocity_variance, initial_heading_variance, airspeed_max, dt_max, reinit_after,
                        frozen_after, recover_after);
    }
  };

  WindEkf() noexcept { (void)set_params(Params{}); }

  /// Sets the parameters (kept when invalid: invalid_params).
  [[nodiscard]] Status set_params(const Params& p) noexcept {
    if (!p.valid()) return Status::invalid_params;
    typename Ekf<Scalar, 3>::Params ep;
    ep.dt_max = p.dt_max;
    ep.bounds.variance_max = State(p.wind_variance_max, p.wind_variance_max, p.scale_variance_max);
    if (ekf_.set_params(ep) != Status::ok) return Status::invalid_params;
    params_ = p;
    process_.density = State(p.wind_noise_density, p.wind_noise_density, p.scale_noise_density);
    airspeed_.variance = p.airspeed_variance;
    sideslip_.variance = p.sideslip_variance;
    return Status::ok;
  }
  const Params& params() const noexcept { return params_; }

  /// Initializes from the wind triangle: w = v_ground - tas (cos yaw, sin yaw), k = 1, with
  /// the covariance of that triangle (GNSS velocity, heading + sideslip and airspeed errors
  /// mapped through its Jacobian). Rejected (state unchanged): rejected_non_finite,
  /// degenerate_geometry (zero quaternion), rejected_out_of_range (tas outside
  /// [airspeed_min, airspeed_max]).
  [[nodiscard]] Status init(const Vector3<Scalar>& ground_velocity, const Quaternion<Scalar>& attitude,
                            Scalar true_airspeed) noexcept {
    if (!all_finite(ground_velocity, true_airspeed)) return Status::rejected_non_finite;
    Quaternion<Scalar> q;
    const Status qs = normalized(attitude, q);
    if (qs != Status::ok) return qs;
    if (!(true_airspeed >= params_.airspeed_min && true_airspeed <= params_.airspeed_max)) {
      return Status::rejected_out_of_range;
    }
    return init_from_triangle(ground_velocity, euler_from_quat(q).yaw, true_airspeed, Scalar(1));
  }

  /// Propagates over dt [s]. not_initialized before the first airspeed; rejected_non_finite,
  /// rejected_bad_dt (dt <= 0 or > dt_max) leave the state unchanged.
  [[nodiscard]] Status predict(Scalar dt) noexcept {
    if (!ekf_.initialized()) return Status::not_initialized;
    const Status st = ekf_.predict(process_, dt);
    if (st == Status::ok) time_ += dt;
    return st;
  }

  /// Fuses a true airspeed reading [m/s] with the ground velocity (NED) and attitude of the
  /// same instant. Before initialization a valid reading initializes the filter (returns ok).
  /// Rejected, state unchanged: rejected_non_finite; rejected_out_of_range (negative or above
  /// airspeed_max); degenerate_geometry (zero quaternion); rejected_gated (3-sigma gate);
  /// sensor_fault while the airspeed sensor is declared faulty (readings bit-identical for
  /// frozen_after, or gated for reinit_after again after a re-initialization, or gated for
  /// reinit_after with a reading below airspeed_min). After reinit_after of continuous
  /// rejection with a plausible reading the filter re-initializes from the triangle, once
  /// per fault stretch (returns ok, reinit_count() counts them).
  [[nodiscard]] Status fuse_airspeed(const Vector3<Scalar>& ground_velocity, const Quaternion<Scalar>& attitude,
                                     Scalar true_airspeed) noexcept {
    if (!detail::all_finite_fast(ground_velocity, attitude.coeffs(), true_airspeed)) return Status::rejected_non_finite;
    if (!(true_airspeed >= Scalar(0) && true_airspeed <= params_.airspeed_max)) return Status::rejected_out_of_range;
    // The attitude is only needed (normalized) to initialize; here it must just be usable.
    if (!(attitude.squaredNorm() > Scalar(1e-12f))) return Status::degenerate_geometry;
    if (!ekf_.initialized()) {
      const Status st = init(ground_velocity, attitude, true_airspeed);
      if (st == Status::ok) {
        last_tas_ = true_airspeed;
        last_tas_change_ = time_;
      }
      return st;
    }
    // Frozen sensor: a reading bit-identical to the previous one for frozen_after.
    if (true_airspeed != last_tas_) {
      last_tas_ = true_airspeed;
      last_tas_change_ = time_;
    }
    const bool frozen = time_ - last_tas_change_ >= params_.frozen_after;
    airspeed_.ground_velocity = ground_velocity;
    const Gate<Scalar> gate = Gate<Scalar>::sigma(params_.airspeed_gate);
    if (frozen) {
      airspeed_fault_ = true;
      consistent_since_ = time_;
      return Status::sensor_fault;
    }
    if (airspeed_fault_) {
      // Faulty sensor: do not fuse; clear after recover_after of readings that pass the gate.
      Ekf<Scalar, 3> probe = ekf_;
      if (probe.update(airspeed_, true_airspeed, gate) != Status::ok) consistent_since_ = time_;
      if (time_ - consistent_since_ < params_.recover_after) return Status::sensor_fault;
      airspeed_fault_ = false;
      reinit_in_stretch_ = false;
      last_accept_ = time_;
    }
    const Status st = ekf_.update(airspeed_, true_airspeed, gate);
    if (st == Status::ok) {
      last_accept_ = time_;
      reinit_in_stretch_ = false;
      return clamp_scale();
    }
    if (st != Status::rejected_gated) return st;
    if (time_ - last_accept_ < params_.reinit_after) return st;
    if (!reinit_in_stretch_ && true_airspeed >= params_.airspeed_min) {
      Quaternion<Scalar> q;
      if (normalized(attitude, q) != Status::ok) return Status::degenerate_geometry;
      const Status ri = init_from_triangle(ground_velocity, euler_from_quat(q).yaw, true_airspeed, ekf_.state()(2));
      if (ri == Status::ok) {
        reinit_in_stretch_ = true;
        ++reinit_count_;
        last_accept_ = time_;
      }
      return ri;
    }
    airspeed_fault_ = true;
    consistent_since_ = time_;
    return Status::sensor_fault;
  }

  /// Fuses a sideslip (default the synthetic zero of a coordinated fixed-wing) with the
  /// ground velocity and attitude. Rejected, state unchanged: not_initialized,
  /// rejected_non_finite, rejected_out_of_range (|beta| > pi/2), degenerate_geometry,
  /// not_observable (relative air velocity not forward: below airspeed_min along body x),
  /// rejected_gated (1-sigma gate).
  [[nodiscard]] Status fuse_sideslip(const Vector3<Scalar>& ground_velocity, const Quaternion<Scalar>& attitude,
                                     Scalar beta = Scalar(0)) noexcept {
    if (!ekf_.initialized()) return Status::not_initialized;
    if (!detail::all_finite_fast(ground_velocity, attitude.coeffs(), beta)) return Status::rejected_non_finite;
    if (!(std::abs(beta) <= half_pi<Scalar>)) return Status::rejected_out_of_range;
    const Scalar n2 = attitude.squaredNorm();
    if (!(n2 > Scalar(1e-12f))) return Status::degenerate_geometry;
    Quaternion<Scalar> q;
    q.coeffs() = attitude.coeffs() * (Scalar(1) / std::sqrt(n2));
    sideslip_.ground_velocity = ground_velocity;
    sideslip_.body_to_ned = q.toRotationMatrix();
    const State& x = ekf_.state();
    const Vector3<Scalar> rel(ground_velocity(0) - x(0), ground_velocity(1) - x(1), ground_velocity(2));
    const Scalar forward = sideslip_.body_to_ned.col(0).dot(rel);
    if (!(forward > std::max(params_.airspeed_min, Scalar(1)))) return Status::not_observable;
    const Status st = ekf_.update(sideslip_, beta, Gate<Scalar>::sigma(params_.sideslip_gate));
    return st == Status::ok ? clamp_scale() : st;
  }

  /// True after the first valid airspeed.
  bool initialized() const noexcept { return ekf_.initialized(); }
  /// Wind (north, east) [m/s], blowing toward.
  Vector2<Scalar> wind() const noexcept { return ekf_.state().template head<2>(); }
  /// Airspeed scale k (measured / true airspeed).
  Scalar scale() const noexcept { return ekf_.state()(2); }
  /// Full state (w_n, w_e, k) and covariance.
  const State& state() const noexcept { return ekf_.state(); }
  const Covariance& covariance() const noexcept { return ekf_.covariance(); }
  /// Last innovation record (airspeed or sideslip, whichever was fused last).
  const Innovation<Scalar>& last_innovation() const noexcept { return ekf_.last_innovation(); }
  /// True while the airspeed sensor is declared faulty.
  bool airspeed_fault() const noexcept { return airspeed_fault_; }
  /// Number of re-initializations from the triangle.
  int reinit_count() const noexcept { return reinit_count_; }
  /// Time integrated by predict() [s].
  Scalar time() const noexcept { return time_; }

 private:
  Status init_from_triangle(const Vector3<Scalar>& vg, Scalar yaw, Scalar tas, Scalar k) noexcept {
    Vector2<Scalar> w;
    const Scalar true_tas = tas / k;
    const Status st = wind_from_airspeed(Vector2<Scalar>(vg.template head<2>()), yaw, true_tas, w);
    if (st != Status::ok) return st;
    // w = v - V d(psi), d = (cos, sin): dw/dv = I, dw/dpsi = V (sin, -cos), dw/dV = -d.
    const Vector2<Scalar> d(std::cos(yaw), std::sin(yaw));
    const Vector2<Scalar> t(d(1), -d(0));
    Covariance p = Covariance::Zero();
    p.template topLeftCorner<2, 2>() =
        params_.initial_velocity_variance * Eigen::Matrix<Scalar, 2, 2>::Identity() +
        (Scalar(2) * params_.initial_heading_variance * true_tas * true_tas) * (t * t.transpose()) +
        params_.airspeed_variance * (d * d.transpose());
    p(2, 2) = params_.initial_scale_variance;
    return ekf_.init(State(w(0), w(1), k), p);
  }

  /// Re-initializes the scale (keeping the wind) when it leaves [scale_min, scale_max].
  Status clamp_scale() noexcept {
    const Scalar k = ekf_.state()(2);
    if (k >= params_.scale_min && k <= params_.scale_max) return Status::ok;
    Covariance p = ekf_.covariance();
    p.row(2).setZero();
    p.col(2).setZero();
    p(2, 2) = params_.initial_scale_variance;
    // A near-singular wind block (a tiny airspeed variance) can round to a correlation a hair
    // above 1, which init() refuses: the update would stay applied under a rejection (found by
    // fuzz_wind_ekf). Held to the Cauchy-Schwarz bound, the re-initialization always succeeds.
    const Scalar bound = std::sqrt(p(0, 0) * p(1, 1));
    p(0, 1) = p(1, 0) = clamp(p(0, 1), -bound, bound);
    const State x(ekf_.state()(0), ekf_.state()(1), Scalar(1));
    return ekf_.init(x, p);
  }

  Ekf<Scalar, 3> ekf_{};
  Params params_{};
  RandomWalk<Scalar, 3> process_{};
  AirspeedModel<Scalar> airspeed_{};
  SideslipModel<Scalar> sideslip_{};
  Scalar time_{0};
  Scalar last_accept_{0};
  Scalar last_tas_{-1};
  Scalar last_tas_change_{0};
  Scalar consistent_since_{0};
  bool airspeed_fault_{false};
  bool reinit_in_stretch_{false};
  int reinit_count_{0};
};

}  // namespace leeway

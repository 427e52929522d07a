// Horizontal position filter of the autopilot step: a 4-state Kalman filter (north, east, and a
// velocity correction north, east) in which the ground velocity is the air velocity plus the
// published wind (the paper's module publishes its wind "to the position estimation") plus the
// correction, a random walk that GNSS velocity observes (it absorbs what the wind estimate and
// the air data get wrong). It dead-reckons on air data through GNSS outages, gates GNSS jumps
// (chi-square, 2 dof) and accepts a jump that persists as a new reference. NED, SI.
#pragma once

#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"
#include "leeway/filter/ekf.hpp"
#include "leeway/filter/gating.hpp"
#include "leeway/filter/models.hpp"

namespace leeway {

/// GNSS-aided dead reckoning on air velocity + wind.
template <class Scalar>
class PositionFilter {
 public:
  using State = Vector<Scalar, 4>;  ///< (p_n, p_e, c_n, c_e): position, velocity correction

  struct Params {
    Scalar position_noise{Scalar(0.5)};        ///< position process noise density [m^2/s] (gusts, lags)
    Scalar correction_noise{Scalar(0.05)};     ///< velocity-correction random walk density [m^2/s^3]
    Scalar gnss_position_sigma{Scalar(1.5)};   ///< GNSS position noise incl. slow bias [m]
    Scalar gnss_velocity_sigma{Scalar(0.3)};   ///< GNSS velocity noise [m/s]
    Confidence position_gate{Confidence::p999};  ///< chi-square gate of a position fix (2 dof)
    int jump_accept_fixes{25};   ///< consecutive gated fixes after which the filter re-centres (5 s at 5 Hz)
    Scalar max_dt{Scalar(1)};    ///< longest accepted prediction step [s]
    bool valid() const noexcept {
      return all_finite(position_noise, correction_noise, gnss_position_sigma, gnss_velocity_sigma, max_dt) &&
             position_noise > Scalar(0) && correction_noise > Scalar(0) && gnss_position_sigma > Scalar(0) &&
             gnss_velocity_sigma > Scalar(0) && jump_accept_fixes > 0 && max_dt > Scalar(0) &&
             static_cast<int>(position_gate) < static_cast<int>(Confidence::count_);
    }
  };

  [[nodiscard]] Status set_params(const Params& p) noexcept {
    if (!p.valid()) return Status::invalid_params;
    params_ = p;
    typename Ekf<Scalar, 4>::Params ep;
    ep.dt_max = p.max_dt;
    return ekf_.set_params(ep);
  }
  const Params& params() const noexcept { return params_; }
  bool initialized() const noexcept { return initialized_; }
  Vector2<Scalar> position() const noexcept { return ekf_.state().template head<2>(); }
  /// Ground velocity: the last model velocity plus the estimated correction.
  Vector2<Scalar> velocity() const noexcept { return model_velocity_ + ekf_.state().template tail<2>(); }
  /// The velocity correction (ground velocity - air velocity - wind) [m/s].
  Vector2<Scalar> correction() const noexcept { return ekf_.state().template tail<2>(); }
  /// Consecutive position fixes rejected by the gate.
  int rejected_fixes() const noexcept { return rejected_; }

  /// Starts at a GNSS fix (velocity correction zero).
  [[nodiscard]] Status init(const Vector2<Scalar>& position) noexcept {
    if (!all_finite(position)) return Status::rejected_non_finite;
    State x;
    x << position, Vector2<Scalar>::Zero();
    Eigen::Matrix<Scalar, 4, 4> p0 = Eigen::Matrix<Scalar, 4, 4>::Zero();
    p0.diagonal() << square(params_.gnss_position_sigma), square(params_.gnss_position_sigma),
        square(params_.gnss_velocity_sigma), square(params_.gnss_velocity_sigma);
    const Status s = ekf_.init(x, p0);
    if (s == Status::ok) {
      initialized_ = true;
      rejected_ = 0;
    }
    return s;
  }

  /// Sets the model velocity, air velocity + published wind (north, east), for the next
  /// predictions and GNSS velocity updates.
  [[nodiscard]] Status set_model_velocity(const Vector2<Scalar>& v) noexcept {
    if (!all_finite(v)) return Status::rejected_non_finite;
    model_velocity_ = v;
    return Status::ok;
  }

  /// Prediction over dt: position += (model velocity + correction) dt.
  [[nodiscard]] Status predict(Scalar dt) noexcept {
    if (!initialized_) return Status::not_initialized;
    if (!all_finite(dt)) return Status::rejected_non_finite;
    const Process proc{model_velocity_, params_.position_noise, params_.correction_noise};
    return ekf_.predict(proc, dt);
  }

  /// GNSS fix. Position gated; velocity fused when the position passed (a jumped receiver's
  /// velocity is trusted again only with its position). A jump that persists for
  /// jump_accept_fixes fixes re-centres the filter on GNSS and returns sensor_fault once.
  [[nodiscard]] Status update_gnss(const Vector2<Scalar>& position, const Vector2<Scalar>& velocity) noexcept {
    if (!all_finite(position, velocity)) return Status::rejected_non_finite;
    if (!initialized_) return init(position);
    const PositionMeasurement pm{square(params_.gnss_position_sigma)};
    const Status s = ekf_.update(pm, position, Gate<Scalar>::chi_square(params_.position_gate));
    if (s == Status::rejected_gated) {
      if (++rejected_ >= params_.jump_accept_fixes) {
        (void)init(position);
        return Status::sensor_fault;
      }
      return s;
    }
    if (s != Status::ok) return s;
    rejected_ = 0;
    const CorrectionMeasurement cm{square(params_.gnss_velocity_sigma)};
    return ekf_.update(cm, Vector2<Scalar>(velocity - model_velocity_));
  }

 private:
  // p' = v_model + c, c' = 0: linear, F = [I dt I; 0 I]; white noise on both.
  struct Process {
    Vector2<Scalar> v_model;
    Scalar q_position;
    Scalar q_correction;
    State propagate(const State& x, Scalar dt) const noexcept {
      State y = x;
      y.template head<2>() += dt * (v_model + x.template tail<2>());
      return y;
    }
    Eigen::Matrix<Scalar, 4, 4> jacobian(const State&, Scalar dt) const noexcept {
      Eigen::Matrix<Scalar, 4, 4> f = Eigen::Matrix<Scalar, 4, 4>::Identity();
      f(0, 2) = f(1, 3) = dt;
      return f;
    }
    Eigen::Matrix<Scalar, 4, 4> noise(const State&, Scalar dt) const noexcept {
      Eigen::Matrix<Scalar, 4, 4> qm = Eigen::Matrix<Scalar, 4, 4>::Zero();
      const Scalar d3 = dt * dt * dt / Scalar(3), d2 = dt * dt / Scalar(2);
      qm(0, 0) = qm(1, 1) = q_position * dt + q_correction * d3;
      qm(0, 2) = qm(2, 0) = qm(1, 3) = qm(3, 1) = q_correction * d2;
      qm(2, 2) = qm(3, 3) = q_correction * dt;
      return qm;
    }
  };
  struct PositionMeasurement {
    static constexpr int size = 2;
    Scalar var;
    Vector2<Scalar> measure(const State& x) const noexcept { return x.template head<2>(); }
    Eigen::Matrix<Scalar, 2, 4> jacobian(const State&) const noexcept {
      Eigen::Matrix<Scalar, 2, 4> h = Eigen::Matrix<Scalar, 2, 4>::Zero();
      h(0, 0) = h(1, 1) = Scalar(1);
      return h;
    }
    Eigen::Matrix<Scalar, 2, 2> noise() const noexcept { return var * Eigen::Matrix<Scalar, 2, 2>::Identity(); }
  };
  // GNSS velocity - model velocity observes the correction.
  struct CorrectionMeasurement {
    static constexpr int size = 2;
    Scalar var;
    Vector2<Scalar> measure(const State& x) const noexcept { return x.template tail<2>(); }
    Eigen::Matrix<Scalar, 2, 4> jacobian(const State&) const noexcept {
      Eigen::Matrix<Scalar, 2, 4> h = Eigen::Matrix<Scalar, 2, 4>::Zero();
      h(0, 2) = h(1, 3) = Scalar(1);
      return h;
    }
    Eigen::Matrix<Scalar, 2, 2> noise() const noexcept { return var * Eigen::Matrix<Scalar, 2, 2>::Identity(); }
  };

  Params params_{};
  Ekf<Scalar, 4> ekf_{};
  Vector2<Scalar> model_velocity_{Vector2<Scalar>::Zero()};
  bool initialized_{false};
  int rejected_{0};
};

}  // namespace leeway

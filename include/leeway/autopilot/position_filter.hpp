// Horizontal position filter of the autopilot step: a 4-state Kalman filter (position and
// velocity correction, north and east; ground velocity = air velocity + published wind, the
// paper's module publishing its wind "to the position estimation", + the correction, a random
// walk GNSS velocity observes), written per axis in closed form with the Joseph update (Bucy and
// Joseph 1968). GNSS outages dead-reckon; jumps are chi-square gated (2 dof). NED, SI.
#pragma once

#include <cmath>
#include <limits>

#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"
#include "leeway/filter/gating.hpp"

namespace leeway {

/// GNSS-aided dead reckoning on air velocity + wind.
///
/// The state is x = (p_n, p_e, c_n, c_e). The north and east axes are decoupled and
/// identical: F = [I dt I; 0 I], Q = [q_p dt + q_c dt^3/3, q_c dt^2/2; q_c dt^2/2, q_c dt] (x) I,
/// P0 = diag(sigma_p^2, sigma_v^2) (x) I, R = r I, H = [I 0] (position fix) or [0 I] (velocity
/// correction), and both axes are always fused together. By induction over predict and update,
/// P is then, over (p_axis, c_axis), the same symmetric 2x2 block [[a, b], [b, c]] on both axes
/// (the north-east blocks stay 0): the filter keeps only a, b, c. A position fix has innovation
/// covariance S = (a + r) I, NIS |nu|^2 / (a + r), and per-axis gain (a, b) / (a + r); a velocity
/// correction (b, c) / (c + r_v). tests/autopilot/position_filter_test.cpp checks the statuses,
/// the state and the covariance against a generic 4-state Ekf with the same models. One
/// deliberate difference: S is never squared, so an innovation variance whose square over- or
/// underflows (a + r above 1.8e19 or below 4e-23 m^2 in float) is fused, where the Ekf's 2x2
/// inverse answered numerically_singular to every fix from then on.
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

  /// Sets the parameters (kept when invalid: invalid_params). The new noises apply from the next
  /// call; the covariance is not reset.
  [[nodiscard]] Status set_params(const Params& p) noexcept {
    if (!p.valid()) return Status::invalid_params;
    params_ = p;
    return Status::ok;
  }
  /// Parameters in force.
  const Params& params() const noexcept { return params_; }
  /// True after the first accepted init() (or first GNSS fix).
  bool initialized() const noexcept { return initialized_; }
  /// Position estimate (north, east) [m].
  Vector2<Scalar> position() const noexcept { return x_.template head<2>(); }
  /// Ground velocity: the last model velocity plus the estimated correction.
  Vector2<Scalar> velocity() const noexcept { return model_velocity_ + x_.template tail<2>(); }
  /// The velocity correction (ground velocity - air velocity - wind) [m/s].
  Vector2<Scalar> correction() const noexcept { return x_.template tail<2>(); }
  /// Consecutive position fixes rejected by the gate.
  int rejected_fixes() const noexcept { return rejected_; }
  /// The covariance of one axis over (position, correction), [[a, b], [b, c]], the same for
  /// north and east: the 4x4 covariance of x is P(i, j) = axis_covariance()(i / 2, j / 2) when
  /// i and j are on the same axis (i % 2 == j % 2), else 0. Identity before init().
  Eigen::Matrix<Scalar, 2, 2> axis_covariance() const noexcept {
    Eigen::Matrix<Scalar, 2, 2> p;
    p(0, 0) = pp_;
    p(0, 1) = p(1, 0) = pc_;
    p(1, 1) = cc_;
    return p;
  }

  /// Starts at a GNSS fix (velocity correction zero, P0 = diag(sigma_p^2, sigma_v^2) per axis).
  /// rejected_non_finite for a non-finite position or a variance that overflows.
  [[nodiscard]] Status init(const Vector2<Scalar>& position) noexcept {
    if (!all_finite(position)) return Status::rejected_non_finite;
    const Scalar a = square(params_.gnss_position_sigma), c = square(params_.gnss_velocity_sigma);
    if (!finite_all(a, c)) return Status::rejected_non_finite;
    x_(0) = position(0);
    x_(1) = position(1);
    x_(2) = x_(3) = Scalar(0);
    pp_ = a;
    pc_ = Scalar(0);
    cc_ = c;
    initialized_ = true;
    rejected_ = 0;
    return Status::ok;
  }

  /// Sets the model velocity, air velocity + published wind (north, east), for the next
  /// predictions and GNSS velocity updates.
  [[nodiscard]] Status set_model_velocity(const Vector2<Scalar>& v) noexcept {
    if (!all_finite(v)) return Status::rejected_non_finite;
    model_velocity_ = v;
    return Status::ok;
  }

  /// Prediction over dt: position += (model velocity + correction) dt, P = F P F^T + Q.
  /// Rejected, state unchanged: not_initialized; rejected_non_finite for a non-finite dt or
  /// result; rejected_bad_dt for dt <= 0 or dt > max_dt.
  [[nodiscard]] Status predict(Scalar dt) noexcept {
    if (!initialized_) return Status::not_initialized;
    if (!std::isfinite(dt)) return Status::rejected_non_finite;
    if (!(dt > Scalar(0)) || dt > params_.max_dt) return Status::rejected_bad_dt;
    const Scalar pn = x_(0) + dt * (model_velocity_(0) + x_(2));
    const Scalar pe = x_(1) + dt * (model_velocity_(1) + x_(3));
    // F P F^T with F = [[1, dt], [0, 1]] per axis, plus the white-noise Q.
    const Scalar qc = params_.correction_noise;
    const Scalar d2 = dt * dt / Scalar(2), d3 = dt * dt * dt / Scalar(3);
    const Scalar pc = pc_ + dt * cc_;
    const Scalar a = ((pp_ + dt * pc_) + pc * dt) + (params_.position_noise * dt + qc * d3);
    const Scalar b = pc + qc * d2;
    const Scalar c = cc_ + qc * dt;
    if (!finite_all(pn, pe, a, b, c)) return Status::rejected_non_finite;
    x_(0) = pn;
    x_(1) = pe;
    pp_ = a;
    pc_ = b;
    cc_ = c;
    return Status::ok;
  }

  /// GNSS fix. Position gated; velocity fused when the position passed (a jumped receiver's
  /// velocity is trusted again only with its position). A jump that persists for
  /// jump_accept_fixes fixes re-centres the filter on GNSS and returns sensor_fault once.
  /// Rejected, state unchanged: rejected_non_finite (input, a noise variance or GNSS velocity -
  /// model velocity that overflows),
  /// rejected_gated (NIS above the gate, or a residual that overflows), numerically_singular
  /// (an innovation variance or a result that is not finite). A velocity update rejected after
  /// the position passed returns its own status and keeps the position update.
  [[nodiscard]] Status update_gnss(const Vector2<Scalar>& position, const Vector2<Scalar>& velocity) noexcept {
    if (!all_finite(position, velocity)) return Status::rejected_non_finite;
    if (!initialized_) return init(position);
    const Status s = fuse(0, position, square(params_.gnss_position_sigma),
                             chi_square_quantile<Scalar>(2, params_.position_gate));
    if (s == Status::rejected_gated) {
      if (++rejected_ >= params_.jump_accept_fixes) {
        (void)init(position);
        return Status::sensor_fault;
      }
      return s;
    }
    if (s != Status::ok) return s;
    rejected_ = 0;
    return fuse(2, Vector2<Scalar>(velocity - model_velocity_), square(params_.gnss_velocity_sigma),
                   std::numeric_limits<Scalar>::infinity());
  }

 private:
  /// True when every argument is finite: v * 0 is 0 for a finite v and NaN otherwise.
  template <class... T>
  static bool finite_all(T... v) noexcept {
    return (... + (v * Scalar(0))) == Scalar(0);
  }

  /// Joseph-form update of both axes by z = x(obs), x(obs + 1) + noise of variance r per axis
  /// (obs = 0: position fix, obs = 2: velocity correction), gated at NIS <= threshold. With o the
  /// observed and u the other component of an axis, P = [[P_oo, P_ou], [P_ou, P_uu]]:
  /// s = P_oo + r, k = (P_oo, P_ou) / s, T = I - k e_o^T = [[r / s, 0], [-k_u, 1]],
  /// P+ = T P T^T + r k k^T (positive semi-definite for any k).
  /// One function for both (not a template on obs): the MCU step links one copy.
  Status fuse(const int obs, const Vector2<Scalar>& z, Scalar r, Scalar threshold) noexcept {
    const int other = 2 - obs;
    // z: a finite fix, or GNSS velocity - model velocity, which can overflow.
    if (!finite_all(z(0), z(1), r)) return Status::rejected_non_finite;
    const Scalar p_oo = obs == 0 ? pp_ : cc_, p_uu = obs == 0 ? cc_ : pp_, p_ou = pc_;
    const Scalar s = p_oo + r;
    if (!(s > Scalar(0) && s < std::numeric_limits<Scalar>::infinity())) return Status::numerically_singular;
    const Scalar y0 = z(0) - x_(obs), y1 = z(1) - x_(obs + 1);
    const Scalar inv = Scalar(1) / s;
    const Scalar nis = y0 * (inv * y0) + y1 * (inv * y1);
    // A residual that overflows fails any gate (the ungated velocity update too, as in the Ekf,
    // whose NIS is then NaN).
    if (!finite_all(y0, y1) || !(nis <= threshold)) return Status::rejected_gated;
    const Scalar k_o = p_oo * inv, k_u = p_ou * inv, t = r * inv;
    const Scalar e = p_ou - k_u * p_oo;  // (T P)(u, o)
    const Scalar n_oo = t * (t * p_oo) + k_o * (k_o * r);
    const Scalar n_ou = t * e + k_o * (k_u * r);
    const Scalar n_uu = (p_uu - k_u * p_ou) - k_u * e + k_u * (k_u * r);
    const Scalar o0 = x_(obs) + k_o * y0, o1 = x_(obs + 1) + k_o * y1;
    const Scalar u0 = x_(other) + k_u * y0, u1 = x_(other + 1) + k_u * y1;
    if (!finite_all(o0, o1, u0, u1, n_oo, n_ou, n_uu)) return Status::numerically_singular;
    x_(obs) = o0;
    x_(obs + 1) = o1;
    x_(other) = u0;
    x_(other + 1) = u1;
    (obs == 0 ? pp_ : cc_) = n_oo;
    (obs == 0 ? cc_ : pp_) = n_uu;
    pc_ = n_ou;
    return Status::ok;
  }

  Params params_{};
  State x_{State::Zero()};
  Scalar pp_{1}, pc_{0}, cc_{1};  // the axis covariance [[pp_, pc_], [pc_, cc_]]
  Vector2<Scalar> model_velocity_{Vector2<Scalar>::Zero()};
  bool initialized_{false};
  int rejected_{0};
};

}  // namespace leeway

// Unscented Kalman filter Ukf<Scalar, Nx> with the scaled sigma-point set (Julier 2002, "The
// scaled unscented transformation"; Wan and van der Merwe 2000): 2 Nx + 1 points
// x, x +- sqrt(Nx + lambda) L_i with L L^T = P, lambda = alpha^2 (Nx + kappa) - Nx, weights
// Wm0 = lambda / (Nx + lambda), Wc0 = Wm0 + 1 - alpha^2 + beta, Wi = 1 / (2 (Nx + lambda)).
// Our Cholesky (small_matrix.hpp) reports a non-positive-definite P through Status. Update:
// K = Pxz S^-1, P+ = P - K S K^T, symmetrized and bounded (Joseph form needs an H it has not).
#pragma once

#include <cmath>

#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"
#include "leeway/filter/filter_core.hpp"
#include "leeway/filter/gating.hpp"
#include "leeway/filter/models.hpp"
#include "leeway/filter/small_matrix.hpp"

namespace leeway {

/// Unscented Kalman filter on a state of Nx components.
template <class Scalar, int Nx>
class Ukf : public detail::FilterCore<Scalar, Nx> {
  using Base = detail::FilterCore<Scalar, Nx>;

 public:
  using typename Base::StateMatrix;
  using typename Base::StateVector;
  /// Number of sigma points.
  static constexpr int num_sigma = 2 * Nx + 1;
  using SigmaPoints = Eigen::Matrix<Scalar, Nx, num_sigma>;

  /// Filter parameters.
  struct Params {
    /// Longest accepted prediction step [s].
    Scalar dt_max{Scalar(1)};
    /// Spread of the points. Default 1 (points at sqrt(Nx) sigma, all weights positive with
    /// kappa = 0); the often-quoted 1e-3 gives weights of order 1e6 that cancel in float.
    Scalar alpha{Scalar(1)};
    /// Prior knowledge of the distribution; 2 is optimal for a Gaussian.
    Scalar beta{Scalar(2)};
    /// Secondary scaling; 0 by default.
    Scalar kappa{Scalar(0)};
    /// Optional variance floors and caps.
    CovarianceBounds<Scalar, Nx> bounds{};
    /// dt_max > 0 finite, alpha > 0, beta >= 0, Nx + kappa > 0, bounds valid.
    bool valid() const noexcept {
      return dt_max > Scalar(0) && std::isfinite(dt_max) && alpha > Scalar(0) && std::isfinite(alpha) &&
             beta >= Scalar(0) && std::isfinite(beta) && std::isfinite(kappa) && Scalar(Nx) + kappa > Scalar(0) &&
             bounds.valid();
    }
  };

  Ukf() noexcept { set_weights(); }

  /// Sets the parameters (kept when invalid: invalid_params).
  [[nodiscard]] Status set_params(const Params& p) noexcept {
    if (!p.valid()) return Status::invalid_params;
    params_ = p;
    this->bounds_ = p.bounds;
    set_weights();
    return Status::ok;
  }
  const Params& params() const noexcept { return params_; }

  /// Weight of sigma point i in the mean.
  Scalar mean_weight(int i) const noexcept { return i == 0 ? wm0_ : wi_; }
  /// Weight of sigma point i in the covariance.
  Scalar covariance_weight(int i) const noexcept { return i == 0 ? wc0_ : wi_; }

  /// The sigma points of the current state and covariance (numerically_singular when P is
  /// not positive definite). `out` is written only on ok.
  [[nodiscard]] Status sigma_points(SigmaPoints& out) const noexcept {
    StateMatrix l;
    if (cholesky<Scalar, Nx>(this->p_, l) != Status::ok) return Status::numerically_singular;
    l *= spread_;
    out.col(0) = this->x_;
    for (int i = 0; i < Nx; ++i) {
      out.col(1 + i) = this->x_ + l.col(i);
      out.col(1 + Nx + i) = this->x_ - l.col(i);
    }
    return Status::ok;
  }

  /// Unscented prediction over dt (process model: propagate and noise). Rejected, state
  /// unchanged: not_initialized, rejected_non_finite, rejected_bad_dt (dt <= 0 or > dt_max),
  /// numerically_singular (P not positive definite).
  template <class Process>
  [[nodiscard]] Status predict(const Process& model, Scalar dt) noexcept {
    if (!this->initialized_) return Status::not_initialized;
    if (!std::isfinite(dt)) return Status::rejected_non_finite;
    if (!(dt > Scalar(0)) || dt > params_.dt_max) return Status::rejected_bad_dt;
    SigmaPoints chi;
    if (sigma_points(chi) != Status::ok) return Status::numerically_singular;
    for (int i = 0; i < num_sigma; ++i) chi.col(i) = StateVector(model.propagate(StateVector(chi.col(i)), dt));
    StateVector x = wm0_ * chi.col(0);
    for (int i = 1; i < num_sigma; ++i) x += wi_ * chi.col(i);
    StateMatrix p = StateMatrix(model.noise(this->x_, dt));
    for (int i = 0; i < num_sigma; ++i) {
      const StateVector d = chi.col(i) - x;
      p += covariance_weight(i) * (d * d.transpose());
    }
    return this->commit_prediction(x, p);
  }

  /// Unscented measurement update (measurement model: measure, noise, optional residual).
  /// Rejected, state unchanged: as Ekf::update, plus numerically_singular for a P that is
  /// not positive definite.
  template <class M>
  [[nodiscard]] Status update(const M& model, const Vector<Scalar, M::size>& z,
                              const Gate<Scalar>& gate = Gate<Scalar>::none()) noexcept {
    constexpr int Nz = M::size;
    using Z = Vector<Scalar, Nz>;
    if (!this->initialized_) return Status::not_initialized;
    if (!is_finite(z)) return Status::rejected_non_finite;
    if (!gate.valid()) return Status::invalid_params;
    SigmaPoints chi;
    if (sigma_points(chi) != Status::ok) return Status::numerically_singular;
    Eigen::Matrix<Scalar, Nz, num_sigma> zeta;
    for (int i = 0; i < num_sigma; ++i) zeta.col(i) = Z(model.measure(StateVector(chi.col(i))));
    const Eigen::Matrix<Scalar, Nz, Nz> r = model.noise();
    if (!all_finite(zeta, r)) return Status::rejected_non_finite;
    Z z_pred = wm0_ * zeta.col(0);
    for (int i = 1; i < num_sigma; ++i) z_pred += wi_ * zeta.col(i);
    Eigen::Matrix<Scalar, Nz, Nz> s = r;
    Eigen::Matrix<Scalar, Nx, Nz> pxz = Eigen::Matrix<Scalar, Nx, Nz>::Zero();
    for (int i = 0; i < num_sigma; ++i) {
      const Z dz = detail::residual(model, Z(zeta.col(i)), z_pred);
      const StateVector dx = chi.col(i) - this->x_;
      const Scalar w = covariance_weight(i);
      s += w * (dz * dz.transpose());
      pxz += w * (dx * dz.transpose());
    }
    if constexpr (Nz > 1) symmetrize(s);
    const Z y = detail::residual(model, z, z_pred);
    const Scalar threshold = gate.threshold(Nz);
    Eigen::Matrix<Scalar, Nz, Nz> s_inv = Eigen::Matrix<Scalar, Nz, Nz>::Zero();
    if (Base::template invert_innovation<Nz>(s, s_inv) != Status::ok) {
      this->template record<Nz>(y, s, std::numeric_limits<Scalar>::quiet_NaN(), threshold,
                                Status::numerically_singular);
      return Status::numerically_singular;
    }
    const Scalar nis = y.dot(s_inv * y);
    if (!(nis <= threshold)) {
      this->template record<Nz>(y, s, nis, threshold, Status::rejected_gated);
      return Status::rejected_gated;
    }
    const Eigen::Matrix<Scalar, Nx, Nz> k = pxz * s_inv;
    const StateVector x = this->x_ + k * y;
    StateMatrix p = this->p_ - k * s * k.transpose();
    symmetrize(p);
    this->bounds_.apply(p);
    if (!Base::finite_result(x, p)) {
      this->template record<Nz>(y, s, nis, threshold, Status::numerically_singular);
      return Status::numerically_singular;
    }
    this->x_ = x;
    this->p_ = p;
    this->template record<Nz>(y, s, nis, threshold, Status::ok);
    return Status::ok;
  }

  /// Scalar convenience form of update() for a model of size 1.
  template <class M, std::enable_if_t<M::size == 1, int> = 0>
  [[nodiscard]] Status update(const M& model, Scalar z, const Gate<Scalar>& gate = Gate<Scalar>::none()) noexcept {
    return update(model, Vector<Scalar, 1>::Constant(z), gate);
  }

 private:
  void set_weights() noexcept {
    const Scalar n = Scalar(Nx);
    const Scalar lambda = params_.alpha * params_.alpha * (n + params_.kappa) - n;
    wm0_ = lambda / (n + lambda);
    wc0_ = wm0_ + Scalar(1) - params_.alpha * params_.alpha + params_.beta;
    wi_ = Scalar(1) / (Scalar(2) * (n + lambda));
    spread_ = std::sqrt(n + lambda);
  }

  Params params_{};
  Scalar wm0_{0};
  Scalar wc0_{0};
  Scalar wi_{0};
  Scalar spread_{1};
};

}  // namespace leeway

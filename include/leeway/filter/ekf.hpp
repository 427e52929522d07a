// Extended Kalman filter Ekf<Scalar, Nx> (Gelb 1974, "Applied Optimal Estimation", 6.1):
// predict x = f(x, dt), P = F P F^T + Q; update with the model linearized at the prior,
// Joseph form and symmetrization (filter_core.hpp), NIS gating (gating.hpp). Models are plain
// types (models.hpp); a measurement model carries its own size, so one filter fuses
// measurements of different sizes. Scalar measurements need no matrix inverse.
#pragma once

#include <cmath>

#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"
#include "leeway/filter/filter_core.hpp"
#include "leeway/filter/gating.hpp"
#include "leeway/filter/models.hpp"

namespace leeway {

/// Extended Kalman filter on a state of Nx components.
template <class Scalar, int Nx>
class Ekf : public detail::FilterCore<Scalar, Nx> {
  using Base = detail::FilterCore<Scalar, Nx>;

 public:
  using typename Base::StateMatrix;
  using typename Base::StateVector;

  /// Filter parameters.
  struct Params {
    /// Longest accepted prediction step [s] (default 1 s: ten missed 10 Hz cycles).
    Scalar dt_max{Scalar(1)};
    /// Optional variance floors and caps (default none).
    CovarianceBounds<Scalar, Nx> bounds{};
    /// dt_max > 0 and finite, bounds valid.
    bool valid() const noexcept { return dt_max > Scalar(0) && std::isfinite(dt_max) && bounds.valid(); }
  };

  Ekf() = default;

  /// Sets the parameters (kept when invalid: returns invalid_params). The new bounds apply
  /// from the next predict or update.
  [[nodiscard]] Status set_params(const Params& p) noexcept {
    if (!p.valid()) return Status::invalid_params;
    params_ = p;
    this->bounds_ = p.bounds;
    return Status::ok;
  }
  /// Parameters in force.
  const Params& params() const noexcept { return params_; }

  /// Prediction over dt with a process model (models.hpp). Rejected, state unchanged:
  /// not_initialized; rejected_non_finite for a non-finite dt or a non-finite result;
  /// rejected_bad_dt for dt <= 0 or dt > dt_max.
  template <class Process>
  [[nodiscard]] Status predict(const Process& model, Scalar dt) noexcept {
    if (!this->initialized_) return Status::not_initialized;
    if (!std::isfinite(dt)) return Status::rejected_non_finite;
    if (!(dt > Scalar(0)) || dt > params_.dt_max) return Status::rejected_bad_dt;
    if constexpr (detail::has_identity_propagation<Process>::value &&
                  detail::has_noise_diagonal<Process, StateVector, Scalar>::value) {
      // x unchanged, P + diag(q): only the diagonal changes.
      return this->commit_diagonal_prediction(this->p_.diagonal() + StateVector(model.noise_diagonal(this->x_, dt)));
    }
    const StateVector x = model.propagate(this->x_, dt);
    if constexpr (detail::has_identity_jacobian<Process>::value &&
                  detail::has_noise_diagonal<Process, StateVector, Scalar>::value) {
      // P + diag(q): only the diagonal changes, P stays exactly symmetric.
      return this->commit_diagonal_prediction(x, this->p_.diagonal() + StateVector(model.noise_diagonal(this->x_, dt)));
    } else if constexpr (detail::has_identity_jacobian<Process>::value) {
      StateMatrix p = this->p_ + StateMatrix(model.noise(this->x_, dt));
      return this->commit_prediction(x, p);
    } else {
      const StateMatrix f = model.jacobian(this->x_, dt);
      StateMatrix p = f * this->p_ * f.transpose() + StateMatrix(model.noise(this->x_, dt));
      return this->commit_prediction(x, p);
    }
  }

  /// Measurement update with model M (size M::size, 1 to 4) and measurement z, gated by
  /// `gate`. Rejected, state unchanged: not_initialized; rejected_non_finite for a non-finite
  /// z or a non-finite h(x), H or R; numerically_singular for an innovation covariance that is
  /// not positive definite or a non-finite result; rejected_gated when NIS fails the gate;
  /// invalid_params for a gate that fails Gate::valid().
  template <class M>
  [[nodiscard]] Status update(const M& model, const Vector<Scalar, M::size>& z,
                              const Gate<Scalar>& gate = Gate<Scalar>::none()) noexcept {
    constexpr int Nz = M::size;
    Vector<Scalar, Nz> y;
    Eigen::Matrix<Scalar, Nz, Nx> h;
    Eigen::Matrix<Scalar, Nz, Nz> r;
    const Status ls = linearize(model, z, y, h, r);
    if (ls != Status::ok) return ls;
    return this->template fuse<Nz>(y, h, r, gate);
  }

  /// Scalar convenience form of update() for a model of size 1.
  template <class M, std::enable_if_t<M::size == 1, int> = 0>
  [[nodiscard]] Status update(const M& model, Scalar z, const Gate<Scalar>& gate = Gate<Scalar>::none()) noexcept {
    return update(model, Vector<Scalar, 1>::Constant(z), gate);
  }

  /// What update() would answer a scalar measurement up to its gate, without changing the
  /// filter or its innovation record: ok when z passes the gate; not_initialized,
  /// rejected_non_finite, invalid_params, numerically_singular, rejected_gated as update().
  /// (A fault monitor tests readings it does not fuse with this, instead of a copy of the filter.)
  template <class M, std::enable_if_t<M::size == 1, int> = 0>
  [[nodiscard]] Status test_gate(const M& model, Scalar z, const Gate<Scalar>& gate) const noexcept {
    Vector<Scalar, 1> y;
    Eigen::Matrix<Scalar, 1, Nx> h;
    Eigen::Matrix<Scalar, 1, 1> r;
    const Status ls = linearize(model, Vector<Scalar, 1>::Constant(z), y, h, r);
    if (ls != Status::ok) return ls;
    return this->test_scalar(y(0), h, r(0, 0), gate);
  }

 private:
  /// Residual y = z - h(x), Jacobian H and noise R of a measurement at the current state:
  /// not_initialized, rejected_non_finite (z, h(x), H or R), or ok. Always inlined when
  /// optimizing for speed; under -Os the compiler's choice, which keeps one copy for a model
  /// that both update() and test_gate() see (the WindEkf's airspeed: 108 B less Cortex-M4F text
  /// than two inlined copies) and inlines a model used once.
  template <class M>
#if !defined(__OPTIMIZE_SIZE__)
  EIGEN_ALWAYS_INLINE
#endif
  Status linearize(const M& model, const Vector<Scalar, M::size>& z, Vector<Scalar, M::size>& y,
                   Eigen::Matrix<Scalar, M::size, Nx>& h, Eigen::Matrix<Scalar, M::size, M::size>& r) const noexcept {
    if (!this->initialized_) return Status::not_initialized;
    if (!detail::finite_fast(z)) return Status::rejected_non_finite;
    const Vector<Scalar, M::size> z_pred = detail::measure_and_jacobian(model, this->x_, h);
    r = model.noise();
    if (!detail::all_finite_fast(z_pred, h, r)) return Status::rejected_non_finite;
    y = detail::residual(model, z, z_pred);
    return Status::ok;
  }

  Params params_{};
};

}  // namespace leeway

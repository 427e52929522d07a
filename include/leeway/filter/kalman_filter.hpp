// Linear Kalman filter KalmanFilter<Scalar, Nx, Nz, Nu> (Kalman 1960): x' = F x + B u + w,
// z = H x + v, with w ~ N(0, Q), v ~ N(0, R) and fixed F, B, Q, H, R set once. Same Joseph-form
// update, symmetrization, bounds and gating as Ekf (one shared copy in filter_core.hpp); other
// linear measurements of any size 1-4 fuse through update(LinearMeasurement, z).
#pragma once

#include <cmath>

#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"
#include "leeway/filter/filter_core.hpp"
#include "leeway/filter/gating.hpp"
#include "leeway/filter/models.hpp"

namespace leeway {

/// Linear Kalman filter with Nx states, a default measurement of Nz components and Nu
/// control inputs (Nu = 0: no control).
template <class Scalar, int Nx, int Nz, int Nu = 0>
class KalmanFilter : public detail::FilterCore<Scalar, Nx> {
  using Base = detail::FilterCore<Scalar, Nx>;

 public:
  using typename Base::StateMatrix;
  using typename Base::StateVector;
  using MeasurementVector = Vector<Scalar, Nz>;
  using ControlVector = Vector<Scalar, Nu>;

  /// The model matrices.
  struct Model {
    Eigen::Matrix<Scalar, Nx, Nx> f = Eigen::Matrix<Scalar, Nx, Nx>::Identity();  ///< F
    Eigen::Matrix<Scalar, Nx, Nu> b = Eigen::Matrix<Scalar, Nx, Nu>::Zero();      ///< B
    Eigen::Matrix<Scalar, Nx, Nx> q = Eigen::Matrix<Scalar, Nx, Nx>::Zero();      ///< Q
    Eigen::Matrix<Scalar, Nz, Nx> h = Eigen::Matrix<Scalar, Nz, Nx>::Zero();      ///< H
    Eigen::Matrix<Scalar, Nz, Nz> r = Eigen::Matrix<Scalar, Nz, Nz>::Identity();  ///< R
    /// Finite, Q and R symmetric with a non-negative diagonal.
    bool valid() const noexcept {
      if (!all_finite(f, b, q, h, r)) return false;
      if (!(q - q.transpose()).isZero(Scalar(0)) || !(r - r.transpose()).isZero(Scalar(0))) return false;
      return (q.diagonal().array() >= Scalar(0)).all() && (r.diagonal().array() >= Scalar(0)).all();
    }
  };

  /// Filter parameters.
  struct Params {
    CovarianceBounds<Scalar, Nx> bounds{};  ///< optional variance floors and caps (default none)
    bool valid() const noexcept { return bounds.valid(); }
  };

  KalmanFilter() = default;

  /// Sets the model matrices; invalid_params (model kept) unless Model::valid().
  [[nodiscard]] Status set_model(const Model& m) noexcept {
    if (!m.valid()) return Status::invalid_params;
    process_.f = m.f;
    process_.b = m.b;
    process_.q = m.q;
    measurement_.h = m.h;
    measurement_.r = m.r;
    return Status::ok;
  }

  /// Sets the parameters; invalid_params (kept) unless valid().
  [[nodiscard]] Status set_params(const Params& p) noexcept {
    if (!p.valid()) return Status::invalid_params;
    this->bounds_ = p.bounds;
    return Status::ok;
  }

  /// x = F x + B u, P = F P F^T + Q. Rejected (state unchanged): not_initialized,
  /// rejected_non_finite for a non-finite u or result.
  [[nodiscard]] Status predict(const ControlVector& u) noexcept {
    if (!this->initialized_) return Status::not_initialized;
    if (!is_finite(u)) return Status::rejected_non_finite;
    StateVector x = process_.f * this->x_;
    if constexpr (Nu > 0) x += process_.b * u;
    StateMatrix p = process_.f * this->p_ * process_.f.transpose() + process_.q;
    return this->commit_prediction(x, p);
  }

  /// predict() without control input (Nu = 0).
  template <int U = Nu, std::enable_if_t<U == 0, int> = 0>
  [[nodiscard]] Status predict() noexcept {
    return predict(ControlVector());
  }

  /// Update with the filter's own H and R. Rejected, state unchanged: not_initialized,
  /// rejected_non_finite, numerically_singular, rejected_gated (as Ekf::update).
  [[nodiscard]] Status update(const MeasurementVector& z, const Gate<Scalar>& gate = Gate<Scalar>::none()) noexcept {
    return update(measurement_, z, gate);
  }

  /// Update with another linear measurement of size M (1 to 4).
  template <int M>
  [[nodiscard]] Status update(const LinearMeasurement<Scalar, M, Nx>& meas, const Vector<Scalar, M>& z,
                              const Gate<Scalar>& gate = Gate<Scalar>::none()) noexcept {
    if (!this->initialized_) return Status::not_initialized;
    if (!all_finite(z, meas.h, meas.r)) return Status::rejected_non_finite;
    const Vector<Scalar, M> y = z - meas.h * this->x_;
    return this->template fuse<M>(y, meas.h, meas.r, gate);
  }

 private:
  LinearProcess<Scalar, Nx, Nu> process_{};
  LinearMeasurement<Scalar, Nz, Nx> measurement_{};
};

}  // namespace leeway

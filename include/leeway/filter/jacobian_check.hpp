// Checks analytic Jacobians against central finite differences,
// J_ij ~ (f_i(x + h_j e_j) - f_i(x - h_j e_j)) / (2 h_j), h_j = eps^(1/3) max(1, |x_j|)
// (truncation and rounding errors balance at the cube root of machine epsilon; Nocedal and
// Wright 2006, "Numerical Optimization", 8.1). For users' process and measurement models.
#pragma once

#include <cmath>
#include <limits>

#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"

namespace leeway {

/// Outcome of a Jacobian check.
template <class Scalar>
struct JacobianCheck {
  Scalar max_error{0};  ///< max over entries of |J_analytic - J_numeric| / max(1, |J_numeric|)
  int worst_row{0};     ///< entry of the largest error
  int worst_col{0};
  bool passed{false};   ///< max_error <= tolerance
};

/// Central-difference Jacobian of f: Vector<N> -> Vector<M> at x.
template <int M, class F, class Scalar, int N>
inline Eigen::Matrix<Scalar, M, N> numerical_jacobian(const F& f, const Vector<Scalar, N>& x) noexcept {
  const Scalar base = std::cbrt(std::numeric_limits<Scalar>::epsilon());
  Eigen::Matrix<Scalar, M, N> j;
  for (int c = 0; c < N; ++c) {
    const Scalar h = base * std::max(Scalar(1), std::abs(x(c)));
    Vector<Scalar, N> xp = x, xm = x;
    xp(c) += h;
    xm(c) -= h;
    const Scalar step = xp(c) - xm(c);  // the step actually taken, after rounding
    j.col(c) = (Vector<Scalar, M>(f(xp)) - Vector<Scalar, M>(f(xm))) / step;
  }
  return j;
}

/// Compares an analytic Jacobian with the central-difference one of f at x. Returns
/// rejected_non_finite for a non-finite x, analytic entry or function value; `out` is written
/// on ok (out.passed tells the verdict against `tolerance`).
template <int M, class F, class Scalar, int N>
[[nodiscard]] inline Status check_jacobian(const F& f, const Vector<Scalar, N>& x,
                                           const Eigen::Matrix<Scalar, M, N>& analytic, Scalar tolerance,
                                           JacobianCheck<Scalar>& out) noexcept {
  if (!all_finite(x, analytic, tolerance)) return Status::rejected_non_finite;
  const Eigen::Matrix<Scalar, M, N> numeric = numerical_jacobian<M>(f, x);
  if (!is_finite(numeric)) return Status::rejected_non_finite;
  JacobianCheck<Scalar> r;
  for (int c = 0; c < N; ++c) {
    for (int i = 0; i < M; ++i) {
      const Scalar e = std::abs(analytic(i, c) - numeric(i, c)) / std::max(Scalar(1), std::abs(numeric(i, c)));
      if (e > r.max_error) {
        r.max_error = e;
        r.worst_row = i;
        r.worst_col = c;
      }
    }
  }
  r.passed = r.max_error <= tolerance;
  out = r;
  return Status::ok;
}

/// Checks a measurement model's jacobian(x) against its measure(x) (models.hpp).
template <class Model, class Scalar, int N>
[[nodiscard]] inline Status check_measurement_jacobian(const Model& model, const Vector<Scalar, N>& x,
                                                       Scalar tolerance, JacobianCheck<Scalar>& out) noexcept {
  constexpr int M = Model::size;
  const Eigen::Matrix<Scalar, M, N> analytic = model.jacobian(x);
  return check_jacobian<M>([&model](const Vector<Scalar, N>& v) { return Vector<Scalar, M>(model.measure(v)); }, x,
                           analytic, tolerance, out);
}

/// Checks a process model's jacobian(x, dt) against its propagate(x, dt) (models.hpp).
template <class Model, class Scalar, int N>
[[nodiscard]] inline Status check_process_jacobian(const Model& model, const Vector<Scalar, N>& x, Scalar dt,
                                                   Scalar tolerance, JacobianCheck<Scalar>& out) noexcept {
  const Eigen::Matrix<Scalar, N, N> analytic = model.jacobian(x, dt);
  return check_jacobian<N>(
      [&model, dt](const Vector<Scalar, N>& v) { return Vector<Scalar, N>(model.propagate(v, dt)); }, x, analytic,
      tolerance, out);
}

}  // namespace leeway

// Small fixed-size matrix kernels of the filters: closed-form inverses up to 4x4 (adjugate /
// cofactor expansion, Cramer's rule), a Cholesky factorization that reports failure through
// Status, and in-place symmetrization. No Eigen decomposition is used, so nothing here can
// pull malloc into a Cortex-M build (docs/design.md: no LLT/LDLT/LU with a matrix right-hand side).
#pragma once

#include <cmath>
#include <limits>

#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"

namespace leeway {

namespace detail {

/// |det| below this fraction of the product of the row norms (Hadamard's bound, which
/// |det| never exceeds) counts as singular: 16 machine epsilons.
template <class Scalar>
inline bool det_is_singular(Scalar det, Scalar hadamard) noexcept {
  const Scalar tol = Scalar(16) * std::numeric_limits<Scalar>::epsilon();
  return !(std::abs(det) > tol * hadamard) || !std::isfinite(det);
}

template <class Scalar, int N>
inline Scalar hadamard_bound(const Eigen::Matrix<Scalar, N, N>& a) noexcept {
  Scalar h = Scalar(1);
  for (int i = 0; i < N; ++i) h *= a.row(i).norm();
  return h;
}

}  // namespace detail

/// Closed-form inverse of a 1x1 to 4x4 matrix by the adjugate: inv(A) = adj(A) / det(A).
/// Returns rejected_non_finite for a non-finite coefficient and numerically_singular when
/// |det(A)| <= 16 eps prod_i |row_i(A)| (relative to Hadamard's bound). `out` is written only
/// on ok. No pivoting: meant for the small, well-scaled innovation covariances of a filter.
template <class Scalar, int N>
[[nodiscard]] inline Status invert(const Eigen::Matrix<Scalar, N, N>& a, Eigen::Matrix<Scalar, N, N>& out) noexcept {
  static_assert(N >= 1 && N <= 4, "closed-form inverse is written for 1x1 to 4x4");
  if (!is_finite(a)) return Status::rejected_non_finite;
  const Scalar hadamard = detail::hadamard_bound<Scalar, N>(a);
  if constexpr (N == 1) {
    if (detail::det_is_singular(a(0, 0), hadamard)) return Status::numerically_singular;
    out(0, 0) = Scalar(1) / a(0, 0);
  } else if constexpr (N == 2) {
    const Scalar det = a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0);
    if (detail::det_is_singular(det, hadamard)) return Status::numerically_singular;
    const Scalar inv = Scalar(1) / det;
    out(0, 0) = a(1, 1) * inv;
    out(0, 1) = -a(0, 1) * inv;
    out(1, 0) = -a(1, 0) * inv;
    out(1, 1) = a(0, 0) * inv;
  } else if constexpr (N == 3) {
    // Cofactors of the first row give the determinant; the adjugate is the cofactor transpose.
    const Scalar c00 = a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1);
    const Scalar c01 = a(1, 2) * a(2, 0) - a(1, 0) * a(2, 2);
    const Scalar c02 = a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0);
    const Scalar det = a(0, 0) * c00 + a(0, 1) * c01 + a(0, 2) * c02;
    if (detail::det_is_singular(det, hadamard)) return Status::numerically_singular;
    const Scalar inv = Scalar(1) / det;
    out(0, 0) = c00 * inv;
    out(1, 0) = c01 * inv;
    out(2, 0) = c02 * inv;
    out(0, 1) = (a(0, 2) * a(2, 1) - a(0, 1) * a(2, 2)) * inv;
    out(1, 1) = (a(0, 0) * a(2, 2) - a(0, 2) * a(2, 0)) * inv;
    out(2, 1) = (a(0, 1) * a(2, 0) - a(0, 0) * a(2, 1)) * inv;
    out(0, 2) = (a(0, 1) * a(1, 2) - a(0, 2) * a(1, 1)) * inv;
    out(1, 2) = (a(0, 2) * a(1, 0) - a(0, 0) * a(1, 2)) * inv;
    out(2, 2) = (a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0)) * inv;
  } else {
    // Laplace expansion along the first two rows: s = 2x2 minors of rows 0-1, c = 2x2 minors
    // of rows 2-3 (complementary columns), det = sum of +- s_k c_(5-k).
    const Scalar s0 = a(0, 0) * a(1, 1) - a(1, 0) * a(0, 1);
    const Scalar s1 = a(0, 0) * a(1, 2) - a(1, 0) * a(0, 2);
    const Scalar s2 = a(0, 0) * a(1, 3) - a(1, 0) * a(0, 3);
    const Scalar s3 = a(0, 1) * a(1, 2) - a(1, 1) * a(0, 2);
    const Scalar s4 = a(0, 1) * a(1, 3) - a(1, 1) * a(0, 3);
    const Scalar s5 = a(0, 2) * a(1, 3) - a(1, 2) * a(0, 3);
    const Scalar c5 = a(2, 2) * a(3, 3) - a(3, 2) * a(2, 3);
    const Scalar c4 = a(2, 1) * a(3, 3) - a(3, 1) * a(2, 3);
    const Scalar c3 = a(2, 1) * a(3, 2) - a(3, 1) * a(2, 2);
    const Scalar c2 = a(2, 0) * a(3, 3) - a(3, 0) * a(2, 3);
    const Scalar c1 = a(2, 0) * a(3, 2) - a(3, 0) * a(2, 2);
    const Scalar c0 = a(2, 0) * a(3, 1) - a(3, 0) * a(2, 1);
    const Scalar det = s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0;
    if (detail::det_is_singular(det, hadamard)) return Status::numerically_singular;
    const Scalar inv = Scalar(1) / det;
    out(0, 0) = (a(1, 1) * c5 - a(1, 2) * c4 + a(1, 3) * c3) * inv;
    out(0, 1) = (-a(0, 1) * c5 + a(0, 2) * c4 - a(0, 3) * c3) * inv;
    out(0, 2) = (a(3, 1) * s5 - a(3, 2) * s4 + a(3, 3) * s3) * inv;
    out(0, 3) = (-a(2, 1) * s5 + a(2, 2) * s4 - a(2, 3) * s3) * inv;
    out(1, 0) = (-a(1, 0) * c5 + a(1, 2) * c2 - a(1, 3) * c1) * inv;
    out(1, 1) = (a(0, 0) * c5 - a(0, 2) * c2 + a(0, 3) * c1) * inv;
    out(1, 2) = (-a(3, 0) * s5 + a(3, 2) * s2 - a(3, 3) * s1) * inv;
    out(1, 3) = (a(2, 0) * s5 - a(2, 2) * s2 + a(2, 3) * s1) * inv;
    out(2, 0) = (a(1, 0) * c4 - a(1, 1) * c2 + a(1, 3) * c0) * inv;
    out(2, 1) = (-a(0, 0) * c4 + a(0, 1) * c2 - a(0, 3) * c0) * inv;
    out(2, 2) = (a(3, 0) * s4 - a(3, 1) * s2 + a(3, 3) * s0) * inv;
    out(2, 3) = (-a(2, 0) * s4 + a(2, 1) * s2 - a(2, 3) * s0) * inv;
    out(3, 0) = (-a(1, 0) * c3 + a(1, 1) * c1 - a(1, 2) * c0) * inv;
    out(3, 1) = (a(0, 0) * c3 - a(0, 1) * c1 + a(0, 2) * c0) * inv;
    out(3, 2) = (-a(3, 0) * s3 + a(3, 1) * s1 - a(3, 2) * s0) * inv;
    out(3, 3) = (a(2, 0) * s3 - a(2, 1) * s1 + a(2, 2) * s0) * inv;
  }
  return Status::ok;
}

/// Cholesky factor of a symmetric positive-definite matrix: lower-triangular L with
/// L L^T = A (only the lower triangle of A is read). Returns rejected_non_finite for a
/// non-finite coefficient and numerically_singular when a pivot is not positive (A is not
/// positive definite to working precision). `out` is written only on ok; its strict upper
/// triangle is zero.
template <class Scalar, int N>
[[nodiscard]] inline Status cholesky(const Eigen::Matrix<Scalar, N, N>& a, Eigen::Matrix<Scalar, N, N>& out) noexcept {
  if (!is_finite(a)) return Status::rejected_non_finite;
  Eigen::Matrix<Scalar, N, N> l;
  for (int j = 0; j < N; ++j) {
    for (int i = 0; i < j; ++i) l(i, j) = Scalar(0);
    Scalar d = a(j, j);
    for (int k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
    if (!(d > Scalar(0))) return Status::numerically_singular;
    const Scalar ljj = std::sqrt(d);
    l(j, j) = ljj;
    const Scalar inv = Scalar(1) / ljj;
    for (int i = j + 1; i < N; ++i) {
      Scalar s = a(i, j);
      for (int k = 0; k < j; ++k) s -= l(i, k) * l(j, k);
      l(i, j) = s * inv;
    }
  }
  out = l;
  return Status::ok;
}

/// A := (A + A^T) / 2, so that A is exactly symmetric afterwards.
template <class Scalar, int N>
inline void symmetrize(Eigen::Matrix<Scalar, N, N>& a) noexcept {
  for (int j = 0; j < N; ++j) {
    for (int i = j + 1; i < N; ++i) {
      const Scalar m = Scalar(0.5) * (a(i, j) + a(j, i));
      a(i, j) = m;
      a(j, i) = m;
    }
  }
}

}  // namespace leeway

// The part every Gaussian filter shares: state and covariance, initialization, the last
// innovation record, optional variance bounds, and the Joseph-form measurement update
// P+ = (I - K H) P (I - K H)^T + K R K^T (Bucy and Joseph 1968; Bar-Shalom et al. 2001, 5.2)
// with symmetrization afterwards. Used by KalmanFilter, Ekf and Ukf (one copy of the update).
// Everything computes into locals and commits only when the result is finite.
#pragma once

#include <cmath>
#include <limits>

#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"
#include "leeway/filter/gating.hpp"
#include "leeway/filter/small_matrix.hpp"

namespace leeway {

/// Optional lower and upper bounds on the covariance diagonal, applied after every predict
/// and update (PX4's wind estimator caps the wind variances at 25 m^2/s^2 and the scale
/// variance at 0.1). A variance above its cap scales its row and column by sqrt(cap / P_ii),
/// which keeps P positive semi-definite and the correlations unchanged; a variance below
/// its floor is raised to it (adding a positive diagonal term). Defaults: no bounds.
template <class Scalar, int Nx>
struct CovarianceBounds {
  /// Floor per state (0: none).
  Vector<Scalar, Nx> variance_min = Vector<Scalar, Nx>::Zero();
  /// Cap per state (+inf: none).
  Vector<Scalar, Nx> variance_max = Vector<Scalar, Nx>::Constant(std::numeric_limits<Scalar>::infinity());

  /// Floors finite and >= 0, caps >= floors and positive (+inf allowed), no NaN.
  bool valid() const noexcept {
    for (int i = 0; i < Nx; ++i) {
      if (!(variance_min(i) >= Scalar(0)) || !std::isfinite(variance_min(i))) return false;
      if (!(variance_max(i) >= variance_min(i)) || !(variance_max(i) > Scalar(0))) return false;
    }
    return true;
  }

  /// True when every variance of `diag` is inside its bounds (NaN counts as inside: the
  /// finiteness checks catch it).
  EIGEN_ALWAYS_INLINE bool inside(const Vector<Scalar, Nx>& diag) const noexcept {
    return !((diag.array() > variance_max.array()).any() || (diag.array() < variance_min.array()).any());
  }

  /// Applies the bounds to P in place (P symmetric).
  EIGEN_ALWAYS_INLINE void apply(Eigen::Matrix<Scalar, Nx, Nx>& p) const noexcept {
    // Fast exit (unrolled fixed-size comparisons) when every variance is inside its bounds.
    if (inside(p.diagonal())) return;
    enforce(p);
  }

 private:
  // The bounding itself. Inlined into every caller when optimizing for speed (a floor that binds
  // at every prediction makes it a hot path: out of line it cost the WindEkf cycle 15
  // instructions on x86-64); one shared copy when optimizing for size (-Os defines
  // __OPTIMIZE_SIZE__), where each inlined copy cost about 100 B of Cortex-M4F text.
#if defined(__OPTIMIZE_SIZE__)
  EIGEN_DONT_INLINE
#else
  EIGEN_ALWAYS_INLINE
#endif
  void enforce(Eigen::Matrix<Scalar, Nx, Nx>& p) const noexcept {
    for (int i = 0; i < Nx; ++i) {
      const Scalar d = p(i, i);
      if (d > variance_max(i)) {
        const Scalar s = std::sqrt(variance_max(i) / d);
        p.row(i) *= s;
        p.col(i) *= s;
        p(i, i) = variance_max(i);
      } else if (d < variance_min(i)) {
        p(i, i) = variance_min(i);
      }
    }
  }
};

/// The last innovation a filter computed: residual y = z - h(x), its covariance S, and
/// NIS = y^T S^-1 y. Written by every update that got as far as forming y and S (also when
/// the update was then gated out), so the caller can see why a measurement was rejected.
template <class Scalar>
struct Innovation {
  static constexpr int max_size = 4;
  int size{0};                                                                ///< Nz of the last update
  Vector<Scalar, max_size> residual = Vector<Scalar, max_size>::Zero();      ///< y (first `size`)
  Eigen::Matrix<Scalar, max_size, max_size> covariance =
      Eigen::Matrix<Scalar, max_size, max_size>::Zero();                     ///< S (top-left block)
  Scalar nis{0};                                                              ///< y^T S^-1 y
  Scalar gate_threshold{std::numeric_limits<Scalar>::infinity()};            ///< NIS threshold used
  Status status{Status::not_initialized};                                     ///< what the update returned
};

namespace detail {

/// True when every coefficient is finite: v * 0 is 0 for a finite v and NaN for NaN or
/// +-Inf, so the sum is exactly 0 only then (branch-free; the filters' hot-path check).
template <class Derived>
inline bool finite_fast(const Eigen::DenseBase<Derived>& m) noexcept {
  using S = typename Derived::Scalar;
  return (m.derived().array() * S(0)).sum() == S(0);
}
template <class S, std::enable_if_t<std::is_floating_point_v<S>, int> = 0>
inline bool finite_fast(S v) noexcept {
  return v * S(0) == S(0);
}
/// finite_fast over several arguments.
template <class First, class... Rest>
inline bool all_finite_fast(const First& first, const Rest&... rest) noexcept {
  if constexpr (sizeof...(Rest) == 0) {
    return finite_fast(first);
  } else {
    return finite_fast(first) && all_finite_fast(rest...);
  }
}

/// State, covariance and the shared update of KalmanFilter, Ekf and Ukf.
template <class Scalar, int Nx>
class FilterCore {
 public:
  static_assert(std::is_floating_point_v<Scalar>, "filters need a floating-point Scalar");
  static_assert(Nx >= 1, "a filter needs at least one state");
  using StateVector = Vector<Scalar, Nx>;
  using StateMatrix = Eigen::Matrix<Scalar, Nx, Nx>;

  /// Sets the state and covariance. P0 must be finite and symmetric (to 1e-6 relative),
  /// with a non-negative diagonal and |P_ij| <= sqrt(P_ii P_jj); it is symmetrized and
  /// bounded on the way in. Returns rejected_non_finite / rejected_out_of_range otherwise
  /// (also for finite entries so large that the symmetrization overflows).
  [[nodiscard]] Status init(const StateVector& x0, const StateMatrix& p0) noexcept {
    if (!all_finite(x0, p0)) return Status::rejected_non_finite;
    for (int i = 0; i < Nx; ++i) {
      if (!(p0(i, i) >= Scalar(0))) return Status::rejected_out_of_range;
      for (int j = 0; j < i; ++j) {
        const Scalar scale = std::sqrt(p0(i, i) * p0(j, j));
        if (!(std::abs(p0(i, j) - p0(j, i)) <= Scalar(1e-6f) * scale)) return Status::rejected_out_of_range;
        if (!(std::abs(p0(i, j)) <= scale * (Scalar(1) + Scalar(1e-6f)))) return Status::rejected_out_of_range;
      }
    }
    StateMatrix p = p0;
    symmetrize(p);
    bounds_.apply(p);
    // Finite entries near the float limit overflow in (P + P^T) / 2 (and in the sqrt(P_ii P_jj)
    // test above, which then passes): rejected, nothing changed.
    if (!finite_result(x0, p)) return Status::rejected_out_of_range;
    x_ = x0;
    p_ = p;
    initialized_ = true;
    innovation_ = Innovation<Scalar>{};
    return Status::ok;
  }

  /// True after a successful init().
  bool initialized() const noexcept { return initialized_; }
  /// State estimate.
  const StateVector& state() const noexcept { return x_; }
  /// State covariance (exactly symmetric).
  const StateMatrix& covariance() const noexcept { return p_; }
  /// The last innovation record (see Innovation).
  const Innovation<Scalar>& last_innovation() const noexcept { return innovation_; }
  /// NIS of the last update that formed an innovation.
  Scalar nis() const noexcept { return innovation_.nis; }
  /// Covariance bounds in force.
  const CovarianceBounds<Scalar, Nx>& bounds() const noexcept { return bounds_; }

 protected:
  /// Records y and S into the innovation record.
  template <int Nz>
  void record(const Vector<Scalar, Nz>& y, const Eigen::Matrix<Scalar, Nz, Nz>& s, Scalar nis, Scalar threshold,
              Status st) noexcept {
    innovation_.size = Nz;
    innovation_.residual.template head<Nz>() = y;
    innovation_.covariance.template topLeftCorner<Nz, Nz>() = s;
    innovation_.nis = nis;
    innovation_.gate_threshold = threshold;
    innovation_.status = st;
  }

  /// Inverse of the innovation covariance (Nz = 1: a division; 2-4: Cholesky as the
  /// positive-definiteness test, then the closed-form adjugate inverse).
  template <int Nz>
  static Status invert_innovation(const Eigen::Matrix<Scalar, Nz, Nz>& s, Eigen::Matrix<Scalar, Nz, Nz>& s_inv) noexcept {
    if constexpr (Nz == 1) {
      if (!(s(0, 0) > Scalar(0)) || !std::isfinite(s(0, 0))) return Status::numerically_singular;
      s_inv(0, 0) = Scalar(1) / s(0, 0);
      return Status::ok;
    } else {
      Eigen::Matrix<Scalar, Nz, Nz> l;
      if (cholesky<Scalar, Nz>(s, l) != Status::ok) return Status::numerically_singular;
      return invert<Scalar, Nz>(s, s_inv) == Status::ok ? Status::ok : Status::numerically_singular;
    }
  }

  /// Gate, then the Joseph-form update with a linear(ized) measurement: residual y, Jacobian
  /// H, noise R. PHt = P H^T, S = H P H^T + R, K = PHt S^-1; x+ = x + K y;
  /// P+ = M - (M H^T) K^T + K R K^T with M = P - K PHt^T = (I - K H) P (P symmetric).
  template <int Nz>
  Status fuse(const Vector<Scalar, Nz>& y, const Eigen::Matrix<Scalar, Nz, Nx>& h,
              const Eigen::Matrix<Scalar, Nz, Nz>& r, const Gate<Scalar>& gate) noexcept {
    static_assert(Nz >= 1 && Nz <= Innovation<Scalar>::max_size, "measurement size must be 1 to 4");
    if constexpr (Nz == 1) {
      return fuse_scalar(y(0), h, r(0, 0), gate);
    }
    // A gate that fails Gate::valid() (sigma <= 0, NaN or infinite, an unknown level) would
    // silently gate with a threshold nobody chose: rejected before anything is recorded.
    if (!gate.valid()) return Status::invalid_params;
    const Eigen::Matrix<Scalar, Nx, Nz> pht = p_ * h.transpose();
    Eigen::Matrix<Scalar, Nz, Nz> s = h * pht + r;
    if constexpr (Nz > 1) symmetrize(s);
    Eigen::Matrix<Scalar, Nz, Nz> s_inv = Eigen::Matrix<Scalar, Nz, Nz>::Zero();
    const Scalar threshold = gate.threshold(Nz);
    if (invert_innovation<Nz>(s, s_inv) != Status::ok) {
      record<Nz>(y, s, std::numeric_limits<Scalar>::quiet_NaN(), threshold, Status::numerically_singular);
      return Status::numerically_singular;
    }
    const Scalar nis = y.dot(s_inv * y);
    if (!(nis <= threshold)) {
      record<Nz>(y, s, nis, threshold, Status::rejected_gated);
      return Status::rejected_gated;
    }
    const Eigen::Matrix<Scalar, Nx, Nz> k = pht * s_inv;
    const StateVector x = x_ + k * y;
    const StateMatrix m = p_ - k * pht.transpose();
    // M A^T + K R K^T with A = I - K H, as one product: M - (M H^T - K R) K^T.
    const Eigen::Matrix<Scalar, Nx, Nz> c = m * h.transpose() - k * r;
    StateMatrix p = m - c * k.transpose();
    symmetrize(p);
    bounds_.apply(p);
    if (!finite_result(x, p)) {
      record<Nz>(y, s, nis, threshold, Status::numerically_singular);
      return Status::numerically_singular;
    }
    x_ = x;
    p_ = p;
    record<Nz>(y, s, nis, threshold, Status::ok);
    return Status::ok;
  }

  /// fuse() for a scalar measurement: no matrix inverse, the Joseph form expanded for a row h
  /// (b = P h^T, s = h b + r, k = b / s):
  /// (I - k h) P (I - k h)^T + k r k^T = P - k b^T - b k^T + s k k^T,
  /// evaluated on the lower triangle and mirrored, so P+ is exactly symmetric by construction.
  Status fuse_scalar(Scalar y, const Eigen::Matrix<Scalar, 1, Nx>& h, Scalar r, const Gate<Scalar>& gate) noexcept {
    StateVector b;
    Scalar s{0}, s_inv{0}, nis{0}, threshold{0};
    Status st = scalar_innovation(y, h, r, gate, b, s, s_inv, nis, threshold);
    // An invalid gate is rejected before anything is recorded.
    if (st == Status::invalid_params) return st;
    if (st == Status::ok) {
      const StateVector k = b * s_inv;
      const StateVector x = x_ + k * y;
      const StateVector sk = s * k;
      StateMatrix p;
      joseph_scalar_lower<0, 0>(p, k, b, sk);
      bounds_.apply(p);
      if (finite_result(x, p)) {
        x_ = x;
        p_ = p;
      } else {
        st = Status::numerically_singular;
      }
    }
    record_scalar(y, s, nis, threshold, st);  // one record for every verdict (smaller under -Os)
    return st;
  }

  /// The verdict of fuse_scalar up to its gate, with nothing changed and nothing recorded:
  /// invalid_params, numerically_singular, rejected_gated or ok (the measurement passes).
  Status test_scalar(Scalar y, const Eigen::Matrix<Scalar, 1, Nx>& h, Scalar r, const Gate<Scalar>& gate) const noexcept {
    StateVector b;
    Scalar s{0}, s_inv{0}, nis{0}, threshold{0};
    return scalar_innovation(y, h, r, gate, b, s, s_inv, nis, threshold);
  }

  /// fuse_scalar up to its gate: b = P h^T, s = h b + r, 1 / s, NIS = y^2 / s and the gate's
  /// threshold. invalid_params for a gate that fails Gate::valid() (it would silently gate with
  /// a threshold nobody chose); numerically_singular for s not positive and finite (NIS NaN);
  /// rejected_gated; ok. Inlined when optimizing for speed; one shared copy for fuse_scalar and
  /// test_scalar (a fault monitor's gate test) when optimizing for size (-Os).
#if defined(__OPTIMIZE_SIZE__)
  EIGEN_DONT_INLINE
#else
  EIGEN_ALWAYS_INLINE
#endif
  Status scalar_innovation(Scalar y, const Eigen::Matrix<Scalar, 1, Nx>& h, Scalar r, const Gate<Scalar>& gate,
                           StateVector& b, Scalar& s, Scalar& s_inv, Scalar& nis, Scalar& threshold) const noexcept {
    threshold = gate.checked_threshold(1);
    if (threshold != threshold) return Status::invalid_params;
    times_row<0>(b, h);
    s = r + h.dot(b);
    if (!(s > Scalar(0) && s < std::numeric_limits<Scalar>::infinity())) {
      nis = std::numeric_limits<Scalar>::quiet_NaN();
      return Status::numerically_singular;
    }
    s_inv = Scalar(1) / s;
    nis = y * y * s_inv;
    return nis <= threshold ? Status::ok : Status::rejected_gated;
  }

  /// b = P h^T, row by row, unrolled at compile time (inline: an outlined Eigen product here
  /// costs a call and the register spills around it).
  template <int I>
  EIGEN_ALWAYS_INLINE void times_row(StateVector& b, const Eigen::Matrix<Scalar, 1, Nx>& h) const noexcept {
    if constexpr (I < Nx) {
      b(I) = p_.row(I).dot(h);
      times_row<I + 1>(b, h);
    }
  }

  /// P+(i, j) = P(i, j) - k_i b_j - b_i k_j + k_i (s k_j) for i >= j, mirrored; unrolled at
  /// compile time (a runtime triangular loop is not unrolled by GCC at -O2).
  template <int I, int J>
  EIGEN_ALWAYS_INLINE void joseph_scalar_lower(StateMatrix& p, const StateVector& k, const StateVector& b,
                                               const StateVector& sk) const noexcept {
    if constexpr (J < Nx) {
      if constexpr (I < Nx) {
        const Scalar v = p_(I, J) - k(I) * b(J) - b(I) * k(J) + k(I) * sk(J);
        p(I, J) = v;
        p(J, I) = v;
        joseph_scalar_lower<I + 1, J>(p, k, b, sk);
      } else {
        joseph_scalar_lower<J + 1, J + 1>(p, k, b, sk);
      }
    }
  }

  void record_scalar(Scalar y, Scalar s, Scalar nis, Scalar threshold, Status st) noexcept {
    innovation_.size = 1;
    innovation_.residual(0) = y;
    innovation_.covariance(0, 0) = s;
    innovation_.nis = nis;
    innovation_.gate_threshold = threshold;
    innovation_.status = st;
  }

  /// Symmetrizes, bounds and commits a predicted state and covariance when finite.
  Status commit_prediction(const StateVector& x, StateMatrix& p, bool needs_symmetrize = true) noexcept {
    if (needs_symmetrize) symmetrize(p);
    bounds_.apply(p);
    if (!finite_result(x, p)) return Status::rejected_non_finite;
    x_ = x;
    p_ = p;
    return Status::ok;
  }

  /// Commits a predicted state whose covariance differs from P only on the diagonal (d): in
  /// place when d is finite and inside the bounds, else through commit_prediction.
  Status commit_diagonal_prediction(const StateVector& x, const StateVector& d) noexcept {
    if (!finite_fast(x)) return Status::rejected_non_finite;
    const Status st = commit_diagonal_prediction(d);
    if (st == Status::ok) x_ = x;
    return st;
  }
  /// commit_diagonal_prediction for an unchanged state (x' = x, already finite).
  Status commit_diagonal_prediction(const StateVector& d) noexcept {
    if (!finite_fast(d)) return Status::rejected_non_finite;
    if (!bounds_.inside(d)) {
      StateMatrix p = p_;
      p.diagonal() = d;
      return commit_prediction(x_, p, false);
    }
    p_.diagonal() = d;
    return Status::ok;
  }

  /// True when every coefficient of x and of a symmetric p is finite (p's lower triangle is
  /// tested: every caller passes an exactly symmetric p). v * 0 is 0 for a finite v and NaN
  /// for NaN or +-Inf, so the sum is exactly 0 only then (branch-free).
  static bool finite_result(const StateVector& x, const StateMatrix& p) noexcept {
    return (x.array() * Scalar(0)).sum() + lower_times_zero<0, 0>(p) == Scalar(0);
  }

  /// Sum of p(i, j) * 0 over i >= j, unrolled at compile time.
  template <int I, int J>
  static EIGEN_ALWAYS_INLINE Scalar lower_times_zero(const StateMatrix& p) noexcept {
    if constexpr (J >= Nx) {
      return Scalar(0);
    } else if constexpr (I >= Nx) {
      return lower_times_zero<J + 1, J + 1>(p);
    } else {
      return p(I, J) * Scalar(0) + lower_times_zero<I + 1, J>(p);
    }
  }

  StateVector x_ = StateVector::Zero();
  StateMatrix p_ = StateMatrix::Identity();
  CovarianceBounds<Scalar, Nx> bounds_{};
  Innovation<Scalar> innovation_{};
  bool initialized_{false};
};

}  // namespace detail

}  // namespace leeway

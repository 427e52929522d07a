// Innovation gating on the normalized innovation squared, NIS = y^T S^-1 y, which is
// chi-square distributed with Nz degrees of freedom for a consistent filter (Bar-Shalom, Li,
// Kirubarajan 2001, "Estimation with Applications to Tracking and Navigation", 5.4). Quantiles
// for 1-4 degrees of freedom at common confidence levels (standard chi-square tables), or a
// sigma gate |y| <= k sqrt(S) for scalars (PX4's wind estimator: 3 sigma airspeed, 1 sigma
// sideslip). Every comparison is written `!(nis <= threshold)` so that NaN is rejected.
#pragma once

#include <cstdint>
#include <limits>

#include "leeway/core/scalar.hpp"

namespace leeway {

/// Confidence level of a chi-square gate: the probability that a consistent measurement
/// passes it.
enum class Confidence : std::uint8_t {
  p90 = 0,   ///< 0.90
  p95,       ///< 0.95
  p975,      ///< 0.975
  p99,       ///< 0.99
  p999,      ///< 0.999
  count_     ///< number of levels; not a level
};

namespace detail {
/// Chi-square quantiles. Rows: dof 1..4; columns: 0.90, 0.95, 0.975, 0.99, 0.999 (4-5
/// significant digits). Stored in Scalar, converted at compile time (no double arithmetic on a
/// float target), a static member so that no call copies it onto the stack.
template <class Scalar>
struct ChiSquareTable {
  static constexpr Scalar values[4][5] = {
      {Scalar(2.7055L), Scalar(3.8415L), Scalar(5.0239L), Scalar(6.6349L), Scalar(10.828L)},
      {Scalar(4.6052L), Scalar(5.9915L), Scalar(7.3778L), Scalar(9.2103L), Scalar(13.816L)},
      {Scalar(6.2514L), Scalar(7.8147L), Scalar(9.3484L), Scalar(11.345L), Scalar(16.266L)},
      {Scalar(7.7794L), Scalar(9.4877L), Scalar(11.143L), Scalar(13.277L), Scalar(18.467L)},
  };
};
}  // namespace detail

/// Chi-square quantile for `dof` degrees of freedom (1 to 4) at `level`; NaN outside the
/// table (so that a gate built from it rejects everything rather than nothing).
template <class Scalar>
constexpr Scalar chi_square_quantile(int dof, Confidence level) noexcept {
  const int c = static_cast<int>(level);
  if (dof < 1 || dof > 4 || c < 0 || c >= static_cast<int>(Confidence::count_)) {
    return std::numeric_limits<Scalar>::quiet_NaN();
  }
  return detail::ChiSquareTable<Scalar>::values[dof - 1][c];
}

/// An innovation gate. Default: no gate (every finite NIS passes).
template <class Scalar>
struct Gate {
  enum class Kind : std::uint8_t { none, chi_square, sigma };
  Kind kind{Kind::none};
  Confidence confidence{Confidence::p99};  ///< for chi_square
  Scalar sigmas{Scalar(3)};                ///< for sigma: passes when NIS <= sigmas^2

  /// Passes every finite NIS.
  static constexpr Gate none() noexcept { return Gate{}; }
  /// Passes when NIS <= chi-square quantile of the measurement's size at `c`.
  static constexpr Gate chi_square(Confidence c) noexcept { return Gate{Kind::chi_square, c, Scalar(3)}; }
  /// Passes when NIS <= k^2: for a scalar |y| <= k sqrt(S); for a vector a Mahalanobis
  /// distance of at most k.
  static constexpr Gate sigma(Scalar k) noexcept { return Gate{Kind::sigma, Confidence::p99, k}; }

  /// NIS threshold for a measurement with `dof` components (+inf for none).
  constexpr Scalar threshold(int dof) const noexcept {
    switch (kind) {
      case Kind::chi_square: return chi_square_quantile<Scalar>(dof, confidence);
      case Kind::sigma: return sigmas * sigmas;
      case Kind::none: break;
    }
    return std::numeric_limits<Scalar>::infinity();
  }

  /// threshold(dof) when the gate is valid(), NaN when it is not: both in one switch, for the
  /// filters' hot path (a valid gate never has a NaN threshold for dof 1 to 4).
  constexpr Scalar checked_threshold(int dof) const noexcept {
    switch (kind) {
      case Kind::none: return std::numeric_limits<Scalar>::infinity();
      case Kind::chi_square: return chi_square_quantile<Scalar>(dof, confidence);
      case Kind::sigma:
        return sigmas > Scalar(0) && sigmas < std::numeric_limits<Scalar>::infinity()
                   ? sigmas * sigmas
                   : std::numeric_limits<Scalar>::quiet_NaN();
    }
    return std::numeric_limits<Scalar>::quiet_NaN();
  }

  /// True when `nis` passes; NaN never passes, nor does anything against a NaN threshold.
  constexpr bool passes(Scalar nis, int dof) const noexcept { return nis <= threshold(dof); }

  /// True when the gate itself is usable: a known kind, a level in the table, k > 0 finite.
  constexpr bool valid() const noexcept {
    switch (kind) {
      case Kind::none: return true;
      case Kind::chi_square: return static_cast<int>(confidence) < static_cast<int>(Confidence::count_);
      case Kind::sigma: return sigmas > Scalar(0) && sigmas < std::numeric_limits<Scalar>::infinity();
    }
    return false;
  }
};

}  // namespace leeway

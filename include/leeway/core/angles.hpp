// Angle helpers: wrapping to (-pi, pi] and [0, 2pi), signed shortest difference, deg/rad.
// Headings and courses are from north, clockwise (DESIGN.md). Wrapping uses std::remainder,
// which is exact, so multiples of 2 pi wrap to exactly 0; NaN and +-Inf give NaN.
#pragma once

#include <cmath>

#include "leeway/core/scalar.hpp"

namespace leeway {

/// Angle wrapped to (-pi, pi]. Exact for inputs already in range; NaN/Inf give NaN.
template <class Scalar>
inline Scalar wrap_pi(Scalar a) noexcept {
  if (-pi<Scalar> < a && a <= pi<Scalar>) return a;
  Scalar r = std::remainder(a, two_pi<Scalar>);  // exact, in [-pi, pi]
  if (r <= -pi<Scalar>) r += two_pi<Scalar>;
  return r;
}

/// Angle wrapped to [0, 2pi). NaN/Inf give NaN.
template <class Scalar>
inline Scalar wrap_two_pi(Scalar a) noexcept {
  if (Scalar(0) <= a && a < two_pi<Scalar>) return a;
  Scalar r = std::remainder(a, two_pi<Scalar>);
  if (r < Scalar(0)) {
    r += two_pi<Scalar>;
    if (r >= two_pi<Scalar>) r = Scalar(0);  // a tiny negative remainder rounds up to 2 pi
  }
  return r;
}

/// Signed shortest rotation from b to a, in (-pi, pi]: wrap_pi(a - b).
template <class Scalar>
inline Scalar angle_diff(Scalar a, Scalar b) noexcept {
  return wrap_pi(a - b);
}

/// Degrees to radians.
template <class Scalar>
constexpr Scalar deg_to_rad(Scalar deg) noexcept {
  return deg * (pi<Scalar> / Scalar(180));
}

/// Radians to degrees.
template <class Scalar>
constexpr Scalar rad_to_deg(Scalar rad) noexcept {
  return rad * (Scalar(180) / pi<Scalar>);
}

}  // namespace leeway

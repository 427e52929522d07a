// Angle helpers: wrapping to (-pi, pi] and [0, 2pi), signed shortest difference, deg/rad.
// Headings and courses are from north, clockwise (DESIGN.md). Wrapping uses std::remainder,
// which is exact, so multiples of 2 pi wrap to exactly 0; NaN and +-Inf give NaN.
#pragma once

#include <cmath>
#include <type_traits>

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

/// Arc tangent in [-pi/2, pi/2] for the hot paths (roll from lateral acceleration). float: the
/// odd 15th-degree polynomial of Abramowitz and Stegun 4.4.49 on [0, 1], atan(x) = pi/2 -
/// atan(1/x) beyond (the polynomial's error is below 4e-8 rad, measured here in double; the
/// float evaluation stays within 2.5e-7 rad of atan, tests/core/angles_test.cpp), about 25
/// instructions where glibc's atanf takes about 60. double: std::atan. NaN gives NaN, +-inf
/// gives +-pi/2, the sign of zero is kept.
template <class Scalar>
inline Scalar fast_atan(Scalar x) noexcept {
  if constexpr (std::is_same_v<Scalar, float>) {
    const float a = std::abs(x);
    const bool beyond_one = a > 1.0f;
    const float t = beyond_one ? 1.0f / a : a;
    const float s = t * t;
    float p = -0.0040540580f;
    p = p * s + 0.0218612288f;
    p = p * s - 0.0559098861f;
    p = p * s + 0.0964200441f;
    p = p * s - 0.1390853351f;
    p = p * s + 0.1994653599f;
    p = p * s - 0.3332985605f;
    p = p * s + 0.9999993329f;
    float r = t * p;
    if (beyond_one) r = half_pi<float> - r;
    return std::copysign(r, x);
  } else {
    return std::atan(x);
  }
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

// Angle helpers: wrapping to (-pi, pi] and [0, 2pi), signed shortest difference, deg/rad, and
// the trigonometry of the hot paths. Headings and courses are from north, clockwise (docs/design.md).
// Wrapping is the exact IEEE remainder by 2 pi, so multiples of 2 pi wrap to exactly 0; NaN and
// +-Inf give NaN. float has its own exact remainder, sine, cosine and arc tangents (no libm:
// on a Cortex-M4F newlib's sinf/cosf/atan2f/remainderf cost about 5 KB of text); double uses std.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "leeway/core/scalar.hpp"

namespace leeway {
namespace detail {

/// Nearest integer of a float of magnitude below 2^23, ties away from zero, as a float.
inline float nearest_integer(float q) noexcept {
  return static_cast<float>(static_cast<std::int32_t>(q + std::copysign(0.5f, q)));
}

/// a - k 2pi for an integer k with the result in [-pi, pi], exactly (the IEEE remainder up to
/// the choice at a tie), for every finite float a. Each stage, j from the largest down to 0,
/// subtracts k m with m = 2pi 2^(22 j) (exact: a power-of-two multiple of 2pi) and |k| <= 2^22,
/// by a fused multiply-add whose exact result is representable, so no stage rounds.
inline float remainder_two_pi(float a) noexcept {
  constexpr float p = two_pi<float>;
  constexpr float step = 4194304.0f;  // 2^22
  float m = p;
  while (std::abs(a) > m * step) m *= step;  // the first stage's quotient is below 2^22
  float r = a;
  for (;;) {
    r = std::fma(-nearest_integer(r / m), m, r);  // |r| <= m / 2: the next quotient is below 2^22
    if (m == p) break;
    m *= 1.0f / step;
  }
  if (r > pi<float>) r -= p;  // a quotient rounded across a half: one more step, exact (Sterbenz)
  if (r < -pi<float>) r += p;
  return r == 0.0f ? std::copysign(0.0f, a) : r;  // a zero keeps the sign of a, as std::remainder's
}

}  // namespace detail

/// Angle wrapped to (-pi, pi]. Exact for inputs already in range; NaN/Inf give NaN.
template <class Scalar>
inline Scalar wrap_pi(Scalar a) noexcept {
  if (-pi<Scalar> < a && a <= pi<Scalar>) return a;
  if (!std::isfinite(a)) return std::numeric_limits<Scalar>::quiet_NaN();
  Scalar r;
  if constexpr (std::is_same_v<Scalar, float>) {
    r = detail::remainder_two_pi(a);
  } else {
    r = std::remainder(a, two_pi<Scalar>);  // exact, in [-pi, pi]
  }
  if (r <= -pi<Scalar>) r += two_pi<Scalar>;
  return r;
}

/// Angle wrapped to [0, 2pi). NaN/Inf give NaN.
template <class Scalar>
inline Scalar wrap_two_pi(Scalar a) noexcept {
  if (Scalar(0) <= a && a < two_pi<Scalar>) return a;
  if (!std::isfinite(a)) return std::numeric_limits<Scalar>::quiet_NaN();
  Scalar r;
  if constexpr (std::is_same_v<Scalar, float>) {
    r = detail::remainder_two_pi(a);
  } else {
    r = std::remainder(a, two_pi<Scalar>);
  }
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

/// Arc tangent of y / x in [-pi, pi], with std::atan2's quadrants and special values (signed
/// zeros, infinities; NaN gives NaN). float: fast_atan of the ratio of the smaller to the larger
/// magnitude (never above 1, so no overflow), within 4e-7 rad of atan2 (tests/core/angles_test.cpp).
/// double: std::atan2.
template <class Scalar>
inline Scalar fast_atan2(Scalar y, Scalar x) noexcept {
  if constexpr (std::is_same_v<Scalar, float>) {
    if (std::isnan(x) || std::isnan(y)) return x + y;
    const float ax = std::abs(x), ay = std::abs(y);
    float t;
    if (std::isinf(ax) || std::isinf(ay)) {
      t = std::isinf(ax) ? (std::isinf(ay) ? 0.25f * pi<float> : 0.0f) : half_pi<float>;
    } else if (ay > ax) {
      t = half_pi<float> - fast_atan(ax / ay);
    } else {
      t = ax > 0.0f ? fast_atan(ay / ax) : 0.0f;
    }
    if (std::signbit(x)) t = pi<float> - t;
    return std::copysign(t, y);
  } else {
    return std::atan2(y, x);
  }
}

/// Largest |x| [rad] for which fast_sin_cos keeps its 1e-7 accuracy in float.
template <class Scalar>
inline constexpr Scalar max_fast_trig_argument = Scalar(65536);

/// Sine and cosine of one angle.
template <class Scalar>
struct SinCos {
  Scalar sin;
  Scalar cos;
};

/// Sine and cosine of x [rad], sharing one argument reduction. float: x - k pi/2 by Cody and
/// Waite's three-part pi/2 (parts of 8, 8 and 24 bits, so k times the first two is exact for
/// |k| < 2^16), then degree-7 sine and degree-8 cosine polynomials on [-pi/4, pi/4] (our own
/// Chebyshev fits, series error below 2e-8); within 1e-7 of the true values for
/// |x| <= max_fast_trig_argument (tests/core/angles_test.cpp). Beyond it x is first wrapped by
/// the exact remainder by the float 2 pi (wrap_pi), so every finite x gives a finite result in
/// [-1, 1] whose phase is off by the float 2 pi's error, |x| 2.8e-8 rad (an angle beyond 65536
/// rad is a defect upstream, not a heading, but it must not make a filter's loss non-finite);
/// NaN and +-inf give NaN. The sign of zero is kept by the sine. double: std::sin and std::cos.
template <class Scalar>
inline SinCos<Scalar> fast_sin_cos(Scalar x) noexcept {
  if constexpr (std::is_same_v<Scalar, float>) {
    if (!(std::abs(x) <= max_fast_trig_argument<float>)) {
      if (!std::isfinite(x)) {
        const float nan = std::numeric_limits<float>::quiet_NaN();
        return {nan, nan};
      }
      x = detail::remainder_two_pi(x);
    }
    if (x == 0.0f) return {x, 1.0f};  // keeps the sign of zero
    const float k = detail::nearest_integer(x * 0.636619772f);  // x / (pi / 2)
    float r = x - k * 1.5703125f;
    r -= k * 4.825592041015625e-4f;
    r -= k * 1.26759079505673132e-6f;
    const float r2 = r * r;
    const float s = r + r * r2 * ((-1.95878908804e-4f * r2 + 8.33274827063e-3f) * r2 - 0.166666646623f);
    const float c = 1.0f - 0.5f * r2 + r2 * r2 * ((2.45479420851e-5f * r2 - 1.38883030359e-3f) * r2 + 0.0416666646595f);
    // Quadrant q = k mod 4: (s, c), (c, -s), (-s, -c), (-c, s).
    const std::int32_t q = static_cast<std::int32_t>(k);
    SinCos<float> out{(q & 1) ? c : s, (q & 1) ? -s : c};
    if (q & 2) out = {-out.sin, -out.cos};
    return out;
  } else {
    return {std::sin(x), std::cos(x)};
  }
}

/// Sine of x [rad]: fast_sin_cos(x).sin.
template <class Scalar>
inline Scalar fast_sin(Scalar x) noexcept {
  if constexpr (std::is_same_v<Scalar, float>) {
    return fast_sin_cos(x).sin;
  } else {
    return std::sin(x);
  }
}

/// Cosine of x [rad]: fast_sin_cos(x).cos.
template <class Scalar>
inline Scalar fast_cos(Scalar x) noexcept {
  if constexpr (std::is_same_v<Scalar, float>) {
    return fast_sin_cos(x).cos;
  } else {
    return std::cos(x);
  }
}

/// The unit vector (cos a, sin a) of a heading or course a [rad]: its north and east components,
/// from one argument reduction.
template <class Scalar>
inline Vector2<Scalar> unit_vector(Scalar a) noexcept {
  const SinCos<Scalar> sc = fast_sin_cos(a);
  return Vector2<Scalar>(sc.cos, sc.sin);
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

// Angle wrapping at its boundaries and beyond, for float and double.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include <catch2/catch.hpp>

#include "leeway/core/angles.hpp"
#include "leeway/core/random.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

TEMPLATE_TEST_CASE("wrap_pi maps into (-pi, pi]", "[angles]", float, double) {
  using S = TestType;
  const S p = pi<S>, tp = two_pi<S>;
  CHECK(wrap_pi(S(0)) == S(0));
  CHECK(wrap_pi(p) == p);        // pi stays pi
  CHECK(wrap_pi(-p) == p);       // -pi is outside the half-open range and becomes +pi
  CHECK(wrap_pi(tp) == S(0));    // multiples of 2 pi wrap to exactly zero
  CHECK(wrap_pi(-tp) == S(0));
  CHECK(wrap_pi(S(2) * tp) == S(0));
  // 3 pi rounded to the scalar type can land a hair either side of the exact odd multiple, so
  // the wrapped value is +pi or a hair above -pi: the same direction, inside (-pi, pi].
  CHECK(std::abs(std::abs(wrap_pi(S(3) * p)) - p) < S(1e-6f));
  CHECK(std::abs(std::abs(wrap_pi(-S(3) * p)) - p) < S(1e-6f));
  CHECK(wrap_pi(S(1.5) * p) == Approx(-S(0.5) * p).epsilon(1e-6));
  CHECK(wrap_pi(S(-1.5) * p) == Approx(S(0.5) * p).epsilon(1e-6));
  // A value just above pi wraps to just above -pi.
  const S above = std::nextafter(p, S(10));
  CHECK(wrap_pi(above) > -p);
  CHECK(wrap_pi(above) < -p + S(1e-5));
  // Large values: 1000 turns plus 0.25 rad.
  CHECK(wrap_pi(S(1000) * tp + S(0.25)) == Approx(S(0.25)).margin(std::is_same_v<S, float> ? 2e-3 : 1e-9));
  CHECK(std::isnan(wrap_pi(std::numeric_limits<S>::quiet_NaN())));
  CHECK(std::isnan(wrap_pi(std::numeric_limits<S>::infinity())));
}

TEMPLATE_TEST_CASE("wrap_pi over a sweep stays in range and keeps the angle", "[angles]", float, double) {
  using S = TestType;
  for (int i = -2000; i <= 2000; ++i) {
    const S a = S(i) * S(0.0137);
    const S w = wrap_pi(a);
    REQUIRE(w > -pi<S>);
    REQUIRE(w <= pi<S>);
    // Same direction: sin and cos agree.
    REQUIRE(std::sin(w) == Approx(std::sin(a)).margin(1e-4));
    REQUIRE(std::cos(w) == Approx(std::cos(a)).margin(1e-4));
  }
}

TEMPLATE_TEST_CASE("wrap_two_pi maps into [0, 2pi)", "[angles]", float, double) {
  using S = TestType;
  const S p = pi<S>, tp = two_pi<S>;
  CHECK(wrap_two_pi(S(0)) == S(0));
  CHECK(wrap_two_pi(tp) == S(0));
  CHECK(wrap_two_pi(-tp) == S(0));
  CHECK(wrap_two_pi(p) == p);
  CHECK(wrap_two_pi(-p) == Approx(p).epsilon(1e-6));
  CHECK(wrap_two_pi(S(-0.5)) == Approx(tp - S(0.5)).epsilon(1e-6));
  const S tiny_negative = -std::numeric_limits<S>::denorm_min();
  const S w = wrap_two_pi(tiny_negative);
  CHECK(w >= S(0));
  CHECK(w < tp);
  CHECK(std::isnan(wrap_two_pi(std::numeric_limits<S>::quiet_NaN())));
}

TEMPLATE_TEST_CASE("angle_diff is the signed shortest rotation", "[angles]", float, double) {
  using S = TestType;
  CHECK(angle_diff(deg_to_rad(S(10)), deg_to_rad(S(350))) == Approx(deg_to_rad(S(20))).epsilon(1e-5));
  CHECK(angle_diff(deg_to_rad(S(350)), deg_to_rad(S(10))) == Approx(deg_to_rad(S(-20))).epsilon(1e-5));
  CHECK(angle_diff(deg_to_rad(S(179)), deg_to_rad(S(-179))) == Approx(deg_to_rad(S(-2))).epsilon(1e-4));
  // Antisymmetric except at exactly pi, which maps to +pi both ways.
  CHECK(angle_diff(S(1), S(-2)) == Approx(-angle_diff(S(-2), S(1))));
  CHECK(angle_diff(pi<S>, S(0)) == pi<S>);
  CHECK(angle_diff(S(0), pi<S>) == pi<S>);
}

TEMPLATE_TEST_CASE("degree and radian conversion", "[angles]", float, double) {
  using S = TestType;
  CHECK(deg_to_rad(S(180)) == pi<S>);
  CHECK(rad_to_deg(pi<S>) == Approx(S(180)));
  CHECK(deg_to_rad(S(-90)) == -half_pi<S>);
  CHECK(rad_to_deg(deg_to_rad(S(37.5))) == Approx(S(37.5)));
}

TEST_CASE("fast_atan follows atan within 2.5e-7 rad in float and exactly in double", "[core][angles]") {
  // float: the Abramowitz and Stegun 4.4.49 polynomial (error below 4e-8 rad in exact
  // arithmetic) plus float rounding of about 8 operations near pi/4 (ulp 6e-8): 2.5e-7 bounds
  // both with margin; measured on this machine: see the CAPTURE.
  double worst = 0;
  REQUIRE_NO_ALLOCATION({
    for (int i = -200000; i <= 200000; ++i) {
      const double x = std::sinh(i * 1e-4);  // dense near 0, reaching +-1e8
      const float f = leeway::fast_atan(static_cast<float>(x));
      worst = std::max(worst, std::abs(static_cast<double>(f) - std::atan(static_cast<double>(static_cast<float>(x)))));
    }
  });
  CAPTURE(worst);
  CHECK(worst < 2.5e-7);
  CHECK(leeway::fast_atan(1.0f) == Approx(0.7853981633974483).margin(2.5e-7));
  CHECK(leeway::fast_atan(std::numeric_limits<float>::infinity()) == Approx(1.5707963267948966).margin(1e-7));
  CHECK(leeway::fast_atan(-std::numeric_limits<float>::infinity()) == Approx(-1.5707963267948966).margin(1e-7));
  CHECK(std::isnan(leeway::fast_atan(std::numeric_limits<float>::quiet_NaN())));
  CHECK(std::signbit(leeway::fast_atan(-0.0f)));
  CHECK(leeway::fast_atan(0.0f) == 0.0f);
  // Odd: f(-x) = -f(x) bit for bit.
  for (float x : {0.1f, 0.9f, 1.0f, 1.5f, 30.0f}) CHECK(leeway::fast_atan(-x) == -leeway::fast_atan(x));
  // double is std::atan.
  for (double x : {-3.0, -0.2, 0.0, 0.7, 12.0}) CHECK(leeway::fast_atan(x) == std::atan(x));
}

TEST_CASE("float wrap_pi and wrap_two_pi equal the std::remainder forms bit for bit", "[core][angles]") {
  // The float path is an exact remainder of its own (no libm); the reference is the double
  // path's formula evaluated with std::remainder in float. Every finite float is a valid input:
  // 2e6 random bit patterns (all exponents), and the neighbours of multiples of pi, where a
  // rounded quotient could pick the wrong multiple.
  const auto reference_pi = [](float a) {
    if (-pi<float> < a && a <= pi<float>) return a;
    float r = std::remainder(a, two_pi<float>);
    if (r <= -pi<float>) r += two_pi<float>;
    return r;
  };
  const auto reference_two_pi = [](float a) {
    if (0.0f <= a && a < two_pi<float>) return a;
    float r = std::remainder(a, two_pi<float>);
    if (r < 0.0f) {
      r += two_pi<float>;
      if (r >= two_pi<float>) r = 0.0f;
    }
    return r;
  };
  const auto same_bits = [](float x, float y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  Pcg32 rng(20261213u);
  int mismatches = 0, tested = 0;
  for (int i = 0; i < 2000000; ++i) {
    const std::uint32_t b = rng();
    float a;
    std::memcpy(&a, &b, sizeof a);
    if (!std::isfinite(a)) continue;
    ++tested;
    if (!same_bits(wrap_pi(a), reference_pi(a)) || !same_bits(wrap_two_pi(a), reference_two_pi(a))) ++mismatches;
  }
  for (int k = -200000; k <= 200000; ++k) {
    float a = static_cast<float>(k) * pi<float>;
    for (int step = 0; step < 3; ++step) {
      for (float b : {a, -a}) {
        ++tested;
        if (!same_bits(wrap_pi(b), reference_pi(b)) || !same_bits(wrap_two_pi(b), reference_two_pi(b))) ++mismatches;
      }
      a = std::nextafter(a, std::numeric_limits<float>::infinity());
    }
  }
  CAPTURE(tested);
  CHECK(mismatches == 0);
  CHECK(tested > 3000000);
  const float big = std::numeric_limits<float>::max();
  CHECK(std::abs(wrap_pi(big)) <= pi<float>);
  CHECK(same_bits(wrap_pi(-big), reference_pi(-big)));
  CHECK(std::isnan(wrap_two_pi(-std::numeric_limits<float>::infinity())));
}

TEST_CASE("fast_sin_cos follows sin and cos within 1e-7 in float up to 65536 rad and stays finite beyond", "[core][angles]") {
  // Bound: the polynomials' series error (below 2e-8 on [-pi/4, pi/4], from the fit) plus the
  // rounding of the result (half an ulp of 1, 6e-8) and of about 6 operations on the reduced
  // argument, which the Cody-Waite split keeps exact up to |k| < 2^16; measured 9.2e-8 (CAPTURE).
  double worst = 0;
  const auto check = [&](float x) {
    const SinCos<float> sc = fast_sin_cos(x);
    const double d = static_cast<double>(x);
    worst = std::max({worst, std::abs(static_cast<double>(sc.sin) - std::sin(d)),
                      std::abs(static_cast<double>(sc.cos) - std::cos(d))});
    return sc.sin == fast_sin(x) && sc.cos == fast_cos(x);
  };
  bool consistent = true;
  REQUIRE_NO_ALLOCATION({
    for (int i = -400000; i <= 400000; ++i) consistent = check(static_cast<float>(i) * 5e-5f) && consistent;
    for (int i = -400000; i <= 400000; ++i) consistent = check(static_cast<float>(i) * 0.16384f) && consistent;
    // The neighbours of multiples of pi/2 up to the bound, where the quadrant changes.
    for (int k = -41720; k <= 41720; k += 7) {
      float x = static_cast<float>(k * half_pi<double>);
      for (int u = 0; u < 4; ++u, x = std::nextafter(x, 1e9f)) consistent = check(x) && consistent;
    }
  });
  CAPTURE(worst);
  CHECK(worst < 1e-7);
  CHECK(consistent);
  // Known answers: quadrants and symmetry.
  CHECK(fast_sin(0.0f) == 0.0f);
  CHECK(std::signbit(fast_sin(-0.0f)));
  CHECK(fast_cos(0.0f) == 1.0f);
  CHECK(fast_sin(half_pi<float>) == Approx(1.0).margin(1e-7));
  CHECK(fast_cos(pi<float>) == Approx(-1.0).margin(1e-7));
  CHECK(fast_sin(-half_pi<float>) == Approx(-1.0).margin(1e-7));
  for (float x : {0.3f, 1.2f, 2.9f, 100.5f, 60000.0f}) {
    CHECK(fast_sin(-x) == -fast_sin(x));
    CHECK(fast_cos(-x) == fast_cos(x));
  }
  // Beyond the bound: the value at the exact float remainder by 2 pi, finite and in [-1, 1], with
  // the phase error of the float 2 pi (|x| 2.8e-8 rad, so at most 1e-3 at 3e4 turns); NaN or
  // infinity: NaN for both.
  for (float x : {65536.5f, -1e7f, 3.0e5f, std::numeric_limits<float>::max()}) {
    const SinCos<float> sc = fast_sin_cos(x);
    CHECK(sc.sin == fast_sin_cos(wrap_pi(x)).sin);
    CHECK(sc.cos == fast_sin_cos(wrap_pi(x)).cos);
    CHECK(std::abs(sc.sin) <= 1.0f);
    CHECK(std::abs(sc.cos) <= 1.0f);
  }
  CHECK(std::abs(static_cast<double>(fast_sin(2.0e5f)) - std::sin(2.0e5)) < 2.0e5 * 3e-8);  // 5.6e-3 measured
  for (float x : {std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                  std::numeric_limits<float>::quiet_NaN()}) {
    CHECK(std::isnan(fast_sin(x)));
    CHECK(std::isnan(fast_cos(x)));
  }
  // double is std.
  for (double x : {-3.0, 0.2, 1e6}) {
    CHECK(fast_sin(x) == std::sin(x));
    CHECK(fast_cos(x) == std::cos(x));
    CHECK(fast_sin_cos(x).sin == std::sin(x));
  }
}

TEST_CASE("fast_atan2 follows atan2 within 4e-7 rad and keeps its special values", "[core][angles]") {
  // Bound: fast_atan's 2.5e-7 (its test above) plus the rounding of pi - t and pi/2 - t (ulp of
  // pi: 2.4e-7, half of it per step); measured 3.0e-7 over 1e6 random pairs over 12 decades.
  Pcg32 rng(7u);
  double worst = 0;
  REQUIRE_NO_ALLOCATION({
    for (int i = 0; i < 1000000; ++i) {
      const float y = static_cast<float>(uniform(rng, -1.0, 1.0) * std::pow(10.0, uniform(rng, -6.0, 6.0)));
      const float x = static_cast<float>(uniform(rng, -1.0, 1.0) * std::pow(10.0, uniform(rng, -6.0, 6.0)));
      worst = std::max(worst, std::abs(static_cast<double>(fast_atan2(y, x)) -
                                       std::atan2(static_cast<double>(y), static_cast<double>(x))));
    }
  });
  CAPTURE(worst);
  CHECK(worst < 4e-7);
  // Every pair of signed zeros, ones and infinities: std::atan2's value and sign.
  const float inf = std::numeric_limits<float>::infinity();
  for (float y : {0.0f, -0.0f, 1.0f, -1.0f, inf, -inf}) {
    for (float x : {0.0f, -0.0f, 1.0f, -1.0f, inf, -inf}) {
      CAPTURE(y, x);
      CHECK(static_cast<double>(fast_atan2(y, x)) == Approx(std::atan2(static_cast<double>(y), static_cast<double>(x))).margin(4e-7));
      CHECK(std::signbit(fast_atan2(y, x)) == std::signbit(std::atan2(y, x)));
    }
  }
  CHECK(std::isnan(fast_atan2(std::numeric_limits<float>::quiet_NaN(), 1.0f)));
  CHECK(std::isnan(fast_atan2(1.0f, std::numeric_limits<float>::quiet_NaN())));
  for (double y : {-2.0, 0.0, 3.5}) CHECK(fast_atan2(y, -1.5) == std::atan2(y, -1.5));
}

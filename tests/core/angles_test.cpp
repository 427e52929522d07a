// Angle wrapping at its boundaries and beyond, for float and double.
#include <algorithm>
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "leeway/core/angles.hpp"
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

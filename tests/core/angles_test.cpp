// Angle wrapping at its boundaries and beyond, for float and double.
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "leeway/core/angles.hpp"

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

// Regression tests for the findings of fuzz_wind_triangle (the tracker's are in
// regression_fuzz_tracker_test.cpp): finite inputs so large that a result overflowed were
// accepted with a non-finite output. Each is now rejected (rejected_out_of_range) with the
// output untouched, and an ordinary input right after still gives its known answer.
#include <limits>

#include <catch2/catch.hpp>

#include "leeway/wind/air_density.hpp"
#include "leeway/wind/wind_triangle.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

TEMPLATE_TEST_CASE("fuzz_wind_triangle: a 3-D wind that overflows is rejected", "[wind][triangle][fuzz]", float,
                   double) {
  using S = TestType;
  const S big = S(0.75) * std::numeric_limits<S>::max();
  // Level, heading north: wind = v_e - V e_north = -0.75 max - 0.75 max = -1.5 max (overflows).
  Kinematics<S> k;
  k.ground_velocity = Vector3<S>(-big, S(0), S(0));
  const AirData<S> a{big, S(0), S(0)};
  const Vector3<S> sentinel(S(1), S(2), S(3));
  Vector3<S> w = sentinel;
  Status st = Status::ok;
  REQUIRE_NO_ALLOCATION({ st = wind_from_air_data(k, a, w); });
  CHECK(st == Status::rejected_out_of_range);
  CHECK(w == sentinel);
  // 15 m/s over the ground at 20 m/s airspeed, both north: 5 m/s of wind blowing south.
  k.ground_velocity = Vector3<S>(S(15), S(0), S(0));
  REQUIRE(wind_from_air_data(k, AirData<S>{S(20), S(0), S(0)}, w) == Status::ok);
  CHECK(w(0) == Approx(-5.0));
}

TEMPLATE_TEST_CASE("fuzz_wind_triangle: an airspeed that overflows is rejected by the inverse",
                   "[wind][triangle][fuzz]", float, double) {
  using S = TestType;
  // v_e - w = (0.75 max, 0.75 max, 0): every component finite, its norm 1.06 max is not (the
  // inverse used to return ok with an infinite true airspeed).
  const S big = S(0.75) * std::numeric_limits<S>::max();
  Kinematics<S> k;
  k.ground_velocity = Vector3<S>(big, big, S(0));
  AirData<S> out{S(-1), S(-2), S(-3)};
  Status st = Status::ok;
  REQUIRE_NO_ALLOCATION({ st = air_data_from_wind(k, Vector3<S>(Vector3<S>::Zero()), out); });
  CHECK(st == Status::rejected_out_of_range);
  CHECK(out.true_airspeed == S(-1));
  CHECK(out.alpha == S(-2));
  CHECK(out.beta == S(-3));
  // Components that overflow in v_e - w: the same.
  k.ground_velocity = Vector3<S>(big, S(0), S(0));
  CHECK(air_data_from_wind(k, Vector3<S>(-big, S(0), S(0)), out) == Status::rejected_out_of_range);
  CHECK(out.true_airspeed == S(-1));
  // 15 m/s north over the ground in 5 m/s of wind blowing south: 20 m/s straight ahead.
  k.ground_velocity = Vector3<S>(S(15), S(0), S(0));
  REQUIRE(air_data_from_wind(k, Vector3<S>(S(-5), S(0), S(0)), out) == Status::ok);
  CHECK(out.true_airspeed == Approx(20.0));
  CHECK(out.alpha == Approx(0.0).margin(1e-6));
  CHECK(out.beta == Approx(0.0).margin(1e-6));
}

TEMPLATE_TEST_CASE("fuzz_wind_triangle: a Pitot-only wind that overflows is rejected", "[wind][triangle][fuzz]", float,
                   double) {
  using S = TestType;
  const S big = S(0.75) * std::numeric_limits<S>::max();
  const Vector2<S> sentinel(S(1), S(2));
  Vector2<S> w = sentinel;
  Status st = Status::ok;
  REQUIRE_NO_ALLOCATION({ st = wind_from_airspeed(Vector2<S>(-big, S(0)), S(0), big, w); });
  CHECK(st == Status::rejected_out_of_range);
  CHECK(w == sentinel);
  REQUIRE(wind_from_airspeed(Vector2<S>(S(15), S(0)), S(0), S(20), w) == Status::ok);
  CHECK(w(0) == Approx(-5.0));
}

TEMPLATE_TEST_CASE("fuzz_wind_triangle: EAS <-> TAS that overflows is rejected", "[wind][density][fuzz]", float,
                   double) {
  using S = TestType;
  const S max = std::numeric_limits<S>::max();
  S tas = S(-1), eas = S(-1);
  Status st1 = Status::ok, st2 = Status::ok;
  REQUIRE_NO_ALLOCATION({
    // TAS = EAS sqrt(rho0 / rho) = 0.5 max sqrt(1.225 / 0.02) = 3.9 max.
    st1 = true_from_equivalent_airspeed(S(0.5) * max, S(0.02), tas);
    // EAS = TAS sqrt(rho / rho0) = 0.9 max sqrt(2 / 1.225) = 1.15 max.
    st2 = equivalent_from_true_airspeed(S(0.9) * max, S(2), eas);
  });
  CHECK(st1 == Status::rejected_out_of_range);
  CHECK(st2 == Status::rejected_out_of_range);
  CHECK(tas == S(-1));
  CHECK(eas == S(-1));
  // A quarter of the sea-level density: TAS = 2 EAS.
  REQUIRE(true_from_equivalent_airspeed(S(20), Isa<S>::rho0 / S(4), tas) == Status::ok);
  CHECK(tas == Approx(40.0));
  REQUIRE(equivalent_from_true_airspeed(S(40), Isa<S>::rho0 / S(4), eas) == Status::ok);
  CHECK(eas == Approx(20.0));
}

// Regression tests for the findings of fuzz_wind_triangle and fuzz_wind_ekf (the tracker's are
// in regression_fuzz_tracker_test.cpp). Triangle: finite inputs so large that a result
// overflowed were accepted with a non-finite output; each is now rejected
// (rejected_out_of_range) with the output untouched, and an ordinary input right after still
// gives its known answer. WindEkf: a scale re-initialization that could fail after the update.
#include <limits>
#include <type_traits>

#include <catch2/catch.hpp>

#include "leeway/wind/air_density.hpp"
#include "leeway/wind/wind_ekf.hpp"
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

TEMPLATE_TEST_CASE("fuzz_wind_ekf: the scale re-initialization after a near-singular update succeeds",
                   "[wind][ekf][fuzz]", float, double) {
  using S = TestType;
  // Found by fuzz_wind_ekf (float): with an airspeed variance of 2^-133 (subnormal) the Joseph
  // update left a wind block of correlation 1.00009; the airspeed update that then pushed the
  // scale below scale_min re-initialized it through init(), which refused that block, so
  // fuse_airspeed returned rejected_out_of_range with the update applied. The calls of the
  // finding, exactly (hexadecimal literals).
  typename WindEkf<S>::Params p;
  p.airspeed_variance = S(0x1p-133f);
  p.airspeed_gate = S(0x1.0100cp+27f);
  WindEkf<S> ekf;
  REQUIRE(ekf.set_params(p) == Status::ok);
  const Vector3<S> vg1(S(-0x1.7e8p+3f), S(-0x1.8d788p+4f), S(0x1.68p+3f));
  const Quaternion<S> q2(S(0x1.829p-2f), S(0x1.98p-1f), S(-0x1.98p-2f), S(0x1.601p-2f));
  const Vector3<S> vg3(S(0x1.ep-3f), S(0x1.7e8p+4f), S(-0x1.7e8p+3f));
  const Quaternion<S> q3(S(-0x1.6p-2f), S(-0x1p-7f), S(0), S(-0x1.98p-2f));
  const auto fuse = [&](const Vector3<S>& vg, const Quaternion<S>& q, S tas) {
    const Vector3<S> x = ekf.state();
    const Eigen::Matrix<S, 3, 3> cov = ekf.covariance();
    Status st = Status::ok;
    REQUIRE_NO_ALLOCATION({ st = ekf.fuse_airspeed(vg, q, tas); });
    // The contract: ok, or nothing changed.
    if (st != Status::ok) {
      CHECK(ekf.state() == x);
      CHECK(ekf.covariance() == cov);
    }
    CHECK(ekf.scale() >= p.scale_min);
    CHECK(ekf.scale() <= p.scale_max);
    return st;
  };
  CHECK(fuse(vg1, Quaternion<S>::Identity(), S(15)) == Status::ok);  // initializes
  CHECK(fuse(vg1, q2, S(15)) == Status::ok);
  REQUIRE(ekf.predict(S(0.1f)) == Status::ok);
  (void)fuse(vg3, q3, S(0));
  (void)ekf.fuse_sideslip(vg3, q3, S(0x1.cccccep-4f));
  const Status last = fuse(vg3, q3, S(0));
  // In float this update drives the scale below 0.5: the re-initialization to k = 1 succeeds.
  if (std::is_same<S, float>::value) {
    CHECK(last == Status::ok);
    CHECK(ekf.scale() == S(1));
  }
}

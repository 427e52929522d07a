// The 3-D wind triangle: the known answers that pin the conventions (docs/design.md), round trips
// with its inverse at random attitudes, the Pitot-only case on the core 2-D triangle, the
// rejections, and the ISA density and airspeed conversions.
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "leeway/core/random.hpp"
#include "leeway/wind/air_density.hpp"
#include "leeway/wind/wind_triangle.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

TEMPLATE_TEST_CASE("triangle: level flight north, 20 m/s airspeed, 15 m/s ground speed", "[wind][triangle]", float,
                   double) {
  using S = TestType;
  Kinematics<S> k;
  k.ground_velocity = Vector3<S>(S(15), S(0), S(0));
  const AirData<S> a{S(20), S(0), S(0)};
  Vector3<S> w;
  REQUIRE_NO_ALLOCATION({ REQUIRE(wind_from_air_data(k, a, w) == Status::ok); });
  // 5 m/s of wind blowing south.
  CHECK(w(0) == Approx(-5.0));
  CHECK(w(1) == Approx(0.0).margin(1e-6));
  CHECK(w(2) == Approx(0.0).margin(1e-6));
  // The Pitot-only 2-D form (core triangle) agrees.
  Vector2<S> w2;
  REQUIRE(wind_from_airspeed(Vector2<S>(S(15), S(0)), S(0), S(20), w2) == Status::ok);
  CHECK(w2(0) == Approx(-5.0));
  CHECK(w2(1) == Approx(0.0).margin(1e-6));
}

TEMPLATE_TEST_CASE("triangle: the lever-arm term cancels a yaw rate at a probe 1 m ahead", "[wind][triangle]", float,
                   double) {
  using S = TestType;
  // Ground velocity (20, 0, 0), still air, yaw rate +0.5 rad/s, probe 1 m ahead of the GNSS
  // antenna: the probe moves (20, 0.5, 0) through the air, so it reads sqrt(400.25) =
  // 20.00625 m/s and sideslip asin(0.5 / 20.00625) = +0.02499 rad.
  Kinematics<S> k;
  k.ground_velocity = Vector3<S>(S(20), S(0), S(0));
  k.body_rates = Vector3<S>(S(0), S(0), S(0.5));
  k.lever_arm = Vector3<S>(S(1), S(0), S(0));
  AirData<S> a;
  REQUIRE_NO_ALLOCATION({ REQUIRE(air_data_from_wind(k, Vector3<S>(Vector3<S>::Zero()), a) == Status::ok); });
  CHECK(a.true_airspeed == Approx(20.00625).epsilon(1e-6));
  CHECK(a.beta == Approx(std::asin(0.5 / 20.00625)).epsilon(1e-5));
  CHECK(a.beta == Approx(0.025).margin(5e-5));
  CHECK(a.alpha == Approx(0.0).margin(1e-7));
  Vector3<S> w;
  REQUIRE(wind_from_air_data(k, a, w) == Status::ok);
  CHECK(w.norm() < S(1e-5f));
  // Without the lever arm the same reading gives 0.5 m/s of false wind (toward the west).
  Kinematics<S> no_arm = k;
  no_arm.lever_arm.setZero();
  REQUIRE(wind_from_air_data(no_arm, a, w) == Status::ok);
  CHECK(w.norm() == Approx(0.5).epsilon(1e-4));
  CHECK(w(1) == Approx(-0.5).epsilon(1e-4));
}

TEMPLATE_TEST_CASE("triangle: angle of attack 0.05 rad at 20 m/s, level: 1 m/s downdraft", "[wind][triangle]", float,
                   double) {
  using S = TestType;
  // Pitch 0, alpha +0.05: the air comes from below the nose, the aircraft moves down through
  // the air at 20 sin(0.05) = 0.9996 m/s while its ground velocity has no vertical part,
  // so the air moves up: wind down component -1.0 m/s (NED).
  Vector3<S> w;
  const AirData<S> a{S(20), S(0.05), S(0)};
  const Vector3<S> zero = Vector3<S>::Zero();
  REQUIRE(wind_from_air_data(Vector3<S>(S(20) * std::cos(S(0.05)), S(0), S(0)), Euler<S>{}, zero, zero, a, w) ==
          Status::ok);
  CHECK(w(2) == Approx(-20.0 * std::sin(0.05)).epsilon(1e-5));
  CHECK(w(2) == Approx(-1.0).margin(1e-3));
  CHECK(w(0) == Approx(0.0).margin(1e-5));
}

TEMPLATE_TEST_CASE("triangle and inverse round-trip at random attitudes, rates and lever arms", "[wind][triangle]",
                   float, double) {
  using S = TestType;
  Pcg32 g(31u);
  const double tol = std::is_same_v<S, float> ? 2e-4 : 1e-10;
  for (int i = 0; i < 2000; ++i) {
    const Euler<S> e{uniform(g, S(-1), S(1)), uniform(g, S(-0.6f), S(0.6f)), uniform(g, -pi<S>, pi<S>)};
    Kinematics<S> k;
    k.attitude = quat_from_euler(e);
    k.body_rates = Vector3<S>(uniform(g, S(-1), S(1)), uniform(g, S(-1), S(1)), uniform(g, S(-1), S(1)));
    k.lever_arm = Vector3<S>(uniform(g, S(-1), S(1)), uniform(g, S(-0.5f), S(0.5f)), uniform(g, S(-0.3f), S(0.3f)));
    const AirData<S> a{uniform(g, S(10), S(30)), uniform(g, S(-0.2f), S(0.3f)), uniform(g, S(-0.2f), S(0.2f))};
    const Vector3<S> wind(uniform(g, S(-10), S(10)), uniform(g, S(-10), S(10)), uniform(g, S(-2), S(2)));
    // Ground velocity that makes this wind: v_e = w - T (u_l + Omega x O).
    k.ground_velocity = wind - k.attitude * Vector3<S>(-body_air_velocity(a) + k.body_rates.cross(k.lever_arm));
    Vector3<S> w;
    REQUIRE(wind_from_air_data(k, a, w) == Status::ok);
    REQUIRE(static_cast<double>((w - wind).norm()) < tol * 30);
    AirData<S> back;
    REQUIRE(air_data_from_wind(k, wind, back) == Status::ok);
    REQUIRE(std::abs(static_cast<double>(back.true_airspeed - a.true_airspeed)) < tol * 30);
    REQUIRE(std::abs(static_cast<double>(back.alpha - a.alpha)) < tol * 3);
    REQUIRE(std::abs(static_cast<double>(back.beta - a.beta)) < tol * 3);
    // Euler form equals the quaternion form.
    Vector3<S> we;
    REQUIRE(wind_from_air_data(k.ground_velocity, e, k.body_rates, k.lever_arm, a, we) == Status::ok);
    REQUIRE(static_cast<double>((we - w).norm()) < tol * 30);
  }
}

TEMPLATE_TEST_CASE("triangle rejections leave the output unchanged", "[wind][triangle]", float, double) {
  using S = TestType;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  Kinematics<S> k;
  k.ground_velocity = Vector3<S>(S(15), S(0), S(0));
  const Vector3<S> keep(S(1), S(2), S(3));
  Vector3<S> w = keep;
  CHECK(wind_from_air_data(k, AirData<S>{nan, S(0), S(0)}, w) == Status::rejected_non_finite);
  CHECK(wind_from_air_data(k, AirData<S>{S(-1), S(0), S(0)}, w) == Status::rejected_out_of_range);
  CHECK(wind_from_air_data(k, AirData<S>{S(20), S(1.6f), S(0)}, w) == Status::rejected_out_of_range);
  Kinematics<S> bad = k;
  bad.attitude.coeffs().setZero();
  CHECK(wind_from_air_data(bad, AirData<S>{S(20), S(0), S(0)}, w) == Status::degenerate_geometry);
  bad = k;
  bad.body_rates(1) = nan;
  CHECK(wind_from_air_data(bad, AirData<S>{S(20), S(0), S(0)}, w) == Status::rejected_non_finite);
  CHECK(w == keep);
  AirData<S> a{S(7), S(7), S(7)};
  CHECK(air_data_from_wind(k, Vector3<S>(S(15), S(0), S(0)), a) == Status::not_observable);  // no air flow
  CHECK(air_data_from_wind(k, Vector3<S>(nan, S(0), S(0)), a) == Status::rejected_non_finite);
  CHECK(a.true_airspeed == S(7));
  Vector2<S> w2(S(4), S(4));
  CHECK(wind_from_airspeed(Vector2<S>(S(1), S(1)), S(0), S(-3), w2) == Status::rejected_out_of_range);
  CHECK(wind_from_airspeed(Vector2<S>(S(1), nan), S(0), S(3), w2) == Status::rejected_non_finite);
  CHECK(w2 == Vector2<S>(S(4), S(4)));
}

TEMPLATE_TEST_CASE("ISA density and airspeed conversions", "[wind][air_density]", float, double) {
  using S = TestType;
  S rho = S(0);
  REQUIRE_NO_ALLOCATION({ REQUIRE(isa_density(S(0), rho) == Status::ok); });
  CHECK(rho == Approx(1.225).epsilon(1e-4));  // ISA sea level
  REQUIRE(isa_density(S(1000), rho) == Status::ok);
  CHECK(rho == Approx(1.1117).epsilon(2e-4));  // ISA table, 1000 m
  REQUIRE(isa_density(S(5000), rho) == Status::ok);
  CHECK(rho == Approx(0.73612).epsilon(2e-4));  // ISA table, 5000 m
  REQUIRE(isa_density(S(11000), rho) == Status::ok);
  CHECK(rho == Approx(0.36392).epsilon(2e-4));  // tropopause
  S keep = S(9);
  CHECK(isa_density(S(12000), keep) == Status::rejected_out_of_range);
  CHECK(isa_density(std::numeric_limits<S>::quiet_NaN(), keep) == Status::rejected_non_finite);
  CHECK(keep == S(9));
  // Measured static pressure and temperature: sea-level ISA values give 1.225.
  REQUIRE(air_density(S(101325), S(288.15), rho) == Status::ok);
  CHECK(rho == Approx(1.225).epsilon(1e-4));
  CHECK(air_density(S(101325), S(20), keep) == Status::rejected_out_of_range);  // 20 K: Celsius by mistake
  // At 1000 m (rho = 1.1117), 20 m/s EAS is 20 sqrt(1.225 / 1.1117) = 20.994 m/s TAS.
  REQUIRE(isa_density(S(1000), rho) == Status::ok);
  S tas = S(0), eas = S(0);
  REQUIRE(true_from_equivalent_airspeed(S(20), rho, tas) == Status::ok);
  CHECK(tas == Approx(20.0 * std::sqrt(1.225 / 1.1117)).epsilon(2e-4));
  REQUIRE(equivalent_from_true_airspeed(tas, rho, eas) == Status::ok);
  CHECK(eas == Approx(20.0).epsilon(1e-6));
  CHECK(true_from_equivalent_airspeed(S(-1), rho, keep) == Status::rejected_out_of_range);
  CHECK(true_from_equivalent_airspeed(S(20), S(0), keep) == Status::rejected_out_of_range);
  CHECK(keep == S(9));
}

// The composite wind field: steady wind, random-walk drift (the paper's model), ramps, shear,
// turbulence routed along the air course, determinism and rejections.
#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

#include "leeway/sim/wind_field.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;
using sim::WindField;

TEMPLATE_TEST_CASE("steady wind points where the air goes", "[sim][wind]", float, double) {
  using S = TestType;
  WindField<S> wf;
  typename WindField<S>::Params p;
  p.direction = deg_to_rad(S(90));  // blowing toward the east
  p.speed = S(5);
  p.down = S(-0.5f);                // rising air
  REQUIRE(wf.configure(p) == Status::ok);
  typename WindField<S>::Sample s;
  bool ok = true;
  REQUIRE_NO_ALLOCATION({
    for (int i = 0; i < 100; ++i) ok &= wf.step(S(i) * S(0.02f), Vector3<S>(S(0), S(0), S(-100)), S(16), S(0), S(0.02f), s) == Status::ok;
  });
  REQUIRE(ok);
  CHECK(s.total(0) == Approx(0.0).margin(1e-6));
  CHECK(s.total(1) == Approx(5.0).epsilon(1e-6));
  CHECK(s.total(2) == Approx(-0.5).epsilon(1e-6));
  CHECK(s.gust == Vector3<S>::Zero());
  CHECK((p.steady() - s.mean).norm() < S(1e-5f));
}

TEMPLATE_TEST_CASE("ramps change direction and speed linearly over their duration", "[sim][wind]", float, double) {
  using S = TestType;
  typename WindField<S>::Params p;
  p.direction = S(0);
  p.speed = S(4);
  p.ramp_count = 2;
  p.ramps[0] = {S(10), S(20), deg_to_rad(S(90)), S(0), S(0)};  // veer 90 deg over 10..30 s
  p.ramps[1] = {S(40), S(5), S(0), S(2), S(0.4f)};             // +2 m/s, +0.4 down over 40..45 s
  WindField<S> wf;
  REQUIRE(wf.configure(p) == Status::ok);
  const Vector3<S> at(S(0), S(0), S(-50));
  const auto m = [&](double t) { return wf.mean_at(S(t), at); };
  CHECK(m(5)(0) == Approx(4.0).epsilon(1e-6));
  CHECK(m(20)(0) == Approx(4 * std::cos(deg_to_rad(45.0))).epsilon(1e-5));  // half way
  CHECK(m(20)(1) == Approx(4 * std::sin(deg_to_rad(45.0))).epsilon(1e-5));
  CHECK(m(30)(1) == Approx(4.0).epsilon(1e-5));
  CHECK(m(35)(1) == Approx(4.0).epsilon(1e-5));
  CHECK(m(42.5)(1) == Approx(5.0).epsilon(1e-5));
  CHECK(m(42.5)(2) == Approx(0.2).epsilon(1e-5));
  CHECK(m(100)(1) == Approx(6.0).epsilon(1e-5));
  CHECK(m(100)(0) == Approx(0.0).margin(1e-5));
}

TEMPLATE_TEST_CASE("power-law shear with altitude above ground", "[sim][wind]", float, double) {
  using S = TestType;
  typename WindField<S>::Params p;
  p.speed = S(5);
  p.shear_exponent = S(1) / S(7);
  p.shear_reference_height = S(10);
  p.ground_down = S(20);  // ground 20 m below the NED origin
  WindField<S> wf;
  REQUIRE(wf.configure(p) == Status::ok);
  // 10 m above ground: the reference speed; 80 m above ground: 5 * 8^(1/7).
  CHECK(wf.mean_at(S(0), Vector3<S>(S(0), S(0), S(10))).norm() == Approx(5.0).epsilon(1e-5));
  CHECK(wf.mean_at(S(0), Vector3<S>(S(0), S(0), S(-60))).norm() == Approx(5 * std::pow(8.0, 1.0 / 7)).epsilon(1e-5));
  // Below 1 m above ground the profile is held at its 1 m value.
  CHECK(wf.mean_at(S(0), Vector3<S>(S(0), S(0), S(25))).norm() == Approx(5 * std::pow(0.1, 1.0 / 7)).epsilon(1e-5));
}

TEMPLATE_TEST_CASE("the drift is a random walk with the configured intensity", "[sim][wind]", float, double) {
  using S = TestType;
  // theta_{t+1} = theta_t + eps with eps ~ N(0, sigma^2 dt): over 50000 steps the sample
  // standard deviation of the increments has a relative scatter of 1/sqrt(2 x 50000) = 0.3%;
  // 3% is 10 scatters. Mean within 5 standard errors. Seed 11.
  typename WindField<S>::Params p;
  p.speed = S(20);
  p.direction_walk = S(0.02f);  // rad / sqrt(s)
  p.speed_walk = S(0.1f);
  p.down_walk = S(0.05f);
  p.speed_max = S(40);
  p.down_max = S(5);
  WindField<S> wf;
  REQUIRE(wf.configure(p) == Status::ok);
  wf.reset(11u);
  const S dt = S(0.1f);
  const int n = 50000;
  double s[3][2] = {};
  typename WindField<S>::Sample smp;
  double prev[3] = {double(wf.drift_direction()), double(wf.drift_speed()), double(wf.drift_down())};
  bool ok = true, in_range = true;
  for (int i = 0; i < n; ++i) {
    ok &= wf.step(S(i) * dt, Vector3<S>::Zero(), S(16), S(0), dt, smp) == Status::ok;
    const double cur[3] = {double(wf.drift_direction()), double(wf.drift_speed()), double(wf.drift_down())};
    for (int k = 0; k < 3; ++k) {
      const double d = k == 0 ? std::remainder(cur[k] - prev[k], 2 * 3.141592653589793) : cur[k] - prev[k];
      s[k][0] += d;
      s[k][1] += d * d;
      prev[k] = cur[k];
    }
    in_range &= wf.drift_speed() >= S(0) && wf.drift_speed() <= S(40) && std::abs(wf.drift_down()) <= S(5);
  }
  REQUIRE(ok);
  CHECK(in_range);
  const double sig[3] = {0.02, 0.1, 0.05};
  for (int k = 0; k < 3; ++k) {
    const double want = sig[k] * std::sqrt(0.1);
    const double mean = s[k][0] / n;
    const double sd = std::sqrt(s[k][1] / n - mean * mean);
    INFO("component " << k);
    // The reflections at the bounds are rare here (speed 20 +- 0.1 sqrt(5000) = +-7 m/s).
    CHECK(sd == Approx(want).epsilon(0.03));
    CHECK(std::abs(mean) < 5 * want / std::sqrt(double(n)));
  }
}

TEMPLATE_TEST_CASE("wind field: speed walk reflects at zero, same seed same wind", "[sim][wind]", float, double) {
  using S = TestType;
  typename WindField<S>::Params p;
  p.speed = S(0.2f);
  p.speed_walk = S(1);
  p.direction_walk = S(0.1f);
  p.turbulence = sim::DrydenTurbulence<S>::Params::of(sim::Turbulence::moderate);
  WindField<S> a, b, c;
  REQUIRE(a.configure(p) == Status::ok);
  REQUIRE(b.configure(p) == Status::ok);
  REQUIRE(c.configure(p) == Status::ok);
  a.reset(5u);
  b.reset(5u);
  c.reset(6u);
  typename WindField<S>::Sample sa, sb, sc;
  bool same = true, differ = false, non_negative = true, ok = true;
  REQUIRE_NO_ALLOCATION({
    for (int i = 0; i < 5000; ++i) {
      const Vector3<S> pos(S(i), S(0), S(-60));
      ok &= a.step(S(i) * S(0.02f), pos, S(16), S(0.5f), S(0.02f), sa) == Status::ok;
      ok &= b.step(S(i) * S(0.02f), pos, S(16), S(0.5f), S(0.02f), sb) == Status::ok;
      ok &= c.step(S(i) * S(0.02f), pos, S(16), S(0.5f), S(0.02f), sc) == Status::ok;
      same &= sa.total == sb.total;
      differ |= !(sa.total == sc.total);
      non_negative &= a.drift_speed() >= S(0);
    }
  });
  CHECK(ok);
  CHECK(same);
  CHECK(differ);
  CHECK(non_negative);
  CHECK((sa.total - sa.mean - sa.gust).norm() < S(1e-5f));
}

TEMPLATE_TEST_CASE("turbulence axes follow the air course", "[sim][wind]", float, double) {
  using S = TestType;
  // u (longitudinal) lies along the horizontal air course, v to its right: the same seed flown
  // on course 000 and on course 090 gives the same (u, v, w), rotated by 90 deg.
  typename WindField<S>::Params p;
  p.turbulence = sim::DrydenTurbulence<S>::Params::of(sim::Turbulence::light);
  WindField<S> wf0;
  REQUIRE(wf0.configure(p) == Status::ok);
  wf0.reset(3u);
  WindField<S> wf90;
  REQUIRE(wf90.configure(p) == Status::ok);
  wf90.reset(3u);
  typename WindField<S>::Sample s0, s90;
  for (int i = 0; i < 100; ++i) {
    REQUIRE(wf0.step(S(0), Vector3<S>(S(0), S(0), S(-30)), S(16), S(0), S(0.02f), s0) == Status::ok);
    REQUIRE(wf90.step(S(0), Vector3<S>(S(0), S(0), S(-30)), S(16), half_pi<S>, S(0.02f), s90) == Status::ok);
    // Rotating the course by +90 deg maps (north, east) = (u, v) to (-v, u).
    REQUIRE(s90.gust(0) == Approx(-s0.gust(1)).margin(1e-5));
    REQUIRE(s90.gust(1) == Approx(s0.gust(0)).margin(1e-5));
    REQUIRE(s90.gust(2) == s0.gust(2));
  }
}

TEMPLATE_TEST_CASE("wind field rejects bad inputs with nothing changed", "[sim][wind]", float, double) {
  using S = TestType;
  typename WindField<S>::Params p;
  p.speed = S(3);
  p.direction_walk = S(0.1f);
  p.turbulence = sim::DrydenTurbulence<S>::Params::of(sim::Turbulence::light);
  WindField<S> wf;
  REQUIRE(wf.configure(p) == Status::ok);
  typename WindField<S>::Sample s;
  REQUIRE(wf.step(S(0), Vector3<S>::Zero(), S(16), S(0), S(0.02f), s) == Status::ok);
  const auto before = wf.sample();
  const S dir = wf.drift_direction();
  const S nan = std::numeric_limits<S>::quiet_NaN();
  CHECK(wf.step(nan, Vector3<S>::Zero(), S(16), S(0), S(0.02f), s) == Status::rejected_non_finite);
  CHECK(wf.step(S(0), Vector3<S>(S(0), nan, S(0)), S(16), S(0), S(0.02f), s) == Status::rejected_non_finite);
  CHECK(wf.step(S(0), Vector3<S>::Zero(), S(16), S(0), S(0), s) == Status::rejected_bad_dt);
  CHECK(wf.step(S(0), Vector3<S>::Zero(), S(16), S(0), S(2), s) == Status::rejected_bad_dt);
  CHECK(wf.step(S(0), Vector3<S>::Zero(), S(-1), S(0), S(0.02f), s) == Status::rejected_out_of_range);
  CHECK(wf.sample().total == before.total);
  CHECK(wf.drift_direction() == dir);
  typename WindField<S>::Params bad = p;
  bad.ramp_count = 5;
  CHECK(wf.configure(bad) == Status::invalid_params);
  bad = p;
  bad.ramp_count = 1;
  bad.ramps[0].duration = S(0);
  CHECK(wf.configure(bad) == Status::invalid_params);
  bad = p;
  bad.speed = S(-1);
  CHECK(wf.configure(bad) == Status::invalid_params);
}

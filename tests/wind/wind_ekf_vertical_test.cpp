// WindEkf<S, true>: the optional vertical wind state, observable through an angle of attack.
// Synthetic flight: the air velocity in body axes is b = V (cos alpha, 0, sin alpha) (zero
// sideslip), the ground velocity R b + w with R from the attitude, so the truth satisfies every
// measurement model exactly. The Pitot reads k V + noise (sd 0.3 m/s), the vane alpha + noise
// (sd 0.01 rad); GNSS velocity is exact. Statistical cases run over the frozen seeds 1..10 and
// must pass on every seed; the bounds are stated at each case.
#include <cmath>
#include <cstdint>
#include <limits>

#include <catch2/catch.hpp>

#include "leeway/core/random.hpp"
#include "leeway/filter/jacobian_check.hpp"
#include "leeway/wind/wind_ekf.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

namespace {

constexpr int kSeeds = 10;

/// A coordinated flight at true airspeed V, angle of attack alpha, bank and pitch fixed,
/// heading turning at `turn_rate` (0: a straight line), in a steady 3-D wind.
template <class S>
struct Flight {
  S airspeed{S(18)};
  S alpha{S(0.06f)};
  S bank{S(0.52359877559829887)};  // 30 deg
  S pitch{S(0.04f)};
  S turn_rate{S(9.80665 * 0.57735026918962576 / 18.0)};  // g tan(30 deg) / V: a 20 s orbit
  S heading0{S(0)};
  Vector3<S> wind{S(3), S(-4), S(0.8f)};  // NED, blowing toward; 0.8 m/s down: sinking air

  Quaternion<S> attitude(S t) const { return quat_from_euler(Euler<S>{bank, pitch, wrap_pi(heading0 + turn_rate * t)}); }
  Vector3<S> ground_velocity(S t) const {
    const Vector3<S> b(airspeed * std::cos(alpha), S(0), airspeed * std::sin(alpha));
    return Vector3<S>(attitude(t).toRotationMatrix() * b + wind);
  }
};

/// One 10 Hz cycle: predict, airspeed, synthetic zero sideslip, and the vane when `vane`.
template <class S>
Status cycle(WindEkf<S, true>& f, const Flight<S>& fl, S t, S k_true, Pcg32& g, bool vane) {
  const Vector3<S> vg = fl.ground_velocity(t);
  const Quaternion<S> q = fl.attitude(t);
  if (f.initialized()) REQUIRE(f.predict(S(0.1f)) == Status::ok);
  const Status ts = f.fuse_airspeed(vg, q, k_true * fl.airspeed + normal(g, S(0), S(0.3f)));
  if (!f.initialized()) return ts;
  (void)f.fuse_sideslip(vg, q);
  if (vane) return f.fuse_angle_of_attack(vg, q, fl.alpha + normal(g, S(0), S(0.01f)));
  return ts;
}

}  // namespace

TEMPLATE_TEST_CASE("WindEkf with vertical wind: the 4-state Jacobians match finite differences", "[wind][wind_ekf]",
                   float, double) {
  using S = TestType;
  const S tol = std::is_same_v<S, float> ? S(3e-3f) : S(1e-7);
  const Vector3<S> vg(S(14), S(9), S(-1));
  const Matrix3<S> r = dcm_from_euler(Euler<S>{S(0.4), S(0.1), S(0.6)});
  AirspeedModel<S, 4> a;
  a.ground_velocity = vg;
  SideslipModel<S, 4> b;
  b.ground_velocity = vg;
  b.body_to_ned = r;
  AngleOfAttackModel<S> c;
  c.ground_velocity = vg;
  c.body_to_ned = r;
  const Vector<S, 4> x(S(3), S(-2), S(1.04f), S(0.7f));
  JacobianCheck<S> out;
  REQUIRE(check_measurement_jacobian(a, x, tol, out) == Status::ok);
  CHECK(out.passed);
  REQUIRE(check_measurement_jacobian(b, x, tol, out) == Status::ok);
  CHECK(out.passed);
  REQUIRE(check_measurement_jacobian(c, x, tol, out) == Status::ok);
  CHECK(out.passed);
  // The vertical wind enters every model: dz/dw_d is not zero at this attitude.
  CHECK(a.jacobian(x)(0, 3) != S(0));
  CHECK(b.jacobian(x)(0, 3) != S(0));
  CHECK(c.jacobian(x)(0, 3) != S(0));
  // With w_d = 0 the 4-state models agree with the 3-state ones.
  const Vector<S, 4> x0(S(3), S(-2), S(1.04f), S(0));
  const Vector<S, 3> x3(S(3), S(-2), S(1.04f));
  AirspeedModel<S> a3;
  a3.ground_velocity = vg;
  SideslipModel<S> b3;
  b3.ground_velocity = vg;
  b3.body_to_ned = r;
  CHECK(a.measure(x0)(0) == a3.measure(x3)(0));
  CHECK(b.measure(x0)(0) == b3.measure(x3)(0));
}

TEMPLATE_TEST_CASE("WindEkf with vertical wind: the known answer: alpha 0.05 rad at 20 m/s in level flight gives -1.0 m/s",
                   "[wind][wind_ekf]", float, double) {
  using S = TestType;
  // Level flight north, pitch 0, angle of attack +0.05 rad at 20 m/s true airspeed, no vertical
  // ground speed, ground speed 15 m/s north: b = 20 (cos 0.05, 0, sin 0.05) = v_ground - w, so
  // w = (15 - 19.975, 0, -0.99958). Exact readings, 30 s at 10 Hz.
  const S v = S(20), alpha = S(0.05f);
  const Vector3<S> vg(S(15), S(0), S(0));
  const Quaternion<S> q = Quaternion<S>::Identity();
  WindEkf<S, true> f;
  typename WindEkf<S, true>::Params prm;
  prm.frozen_after = S(1e6f);  // exact, constant readings: not a frozen Pitot here
  // On a straight line the scale and the along-track wind trade off (k |v - w| = 20 is one
  // equation in two unknowns): the scale is held at its true value 1, so the answer is unique.
  prm.initial_scale_variance = S(1e-10f);
  prm.scale_noise_density = S(0);
  REQUIRE(f.set_params(prm) == Status::ok);
  REQUIRE(f.fuse_airspeed(vg, q, v) == Status::ok);
  CHECK(f.wind_ned()(2) == S(0));  // starts at the calm prior
  for (int i = 0; i < 300; ++i) {
    REQUIRE(f.predict(S(0.1f)) == Status::ok);
    REQUIRE(f.fuse_airspeed(vg, q, v) == Status::ok);
    REQUIRE(f.fuse_sideslip(vg, q) == Status::ok);
    REQUIRE_NO_ALLOCATION({ REQUIRE(f.fuse_angle_of_attack(vg, q, alpha) == Status::ok); });
  }
  const double wd_true = -20.0 * std::sin(0.05);  // -0.99958
  CHECK(static_cast<double>(f.vertical_wind()) == Approx(wd_true).margin(1e-4));
  CHECK(static_cast<double>(f.scale()) == Approx(1.0).margin(1e-4));
  CHECK(static_cast<double>(f.wind()(0)) == Approx(15.0 - 20.0 * std::cos(0.05)).margin(1e-3));
  CHECK(static_cast<double>(f.wind()(1)) == Approx(0.0).margin(1e-3));
}

TEMPLATE_TEST_CASE("WindEkf with vertical wind: loiter with a vane and a 5% Pitot error converges (30 s, in turns 40 s)",
                   "[wind][wind_ekf]", float, double) {
  using S = TestType;
  const S k_true = S(1.05f);
  // The scale as a filter state by 30 s, learned in turns (the default) by 40 s: as the
  // 3-state filter (wind_ekf_test.cpp).
  for (const bool in_turns : {false, true}) {
    const int steps = in_turns ? 400 : 300;
    double worst_d = 0.0, worst_h = 0.0, worst_k = 0.0;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      Pcg32 g(static_cast<std::uint64_t>(seed));
      Flight<S> fl;
      fl.heading0 = uniform(g, -pi<S>, pi<S>);
      typename WindEkf<S, true>::Params prm;
      prm.learn_scale_in_turns = in_turns;
      WindEkf<S, true> f;
      REQUIRE(f.set_params(prm) == Status::ok);
      int rejected = 0;
      for (int i = 0; i <= steps; ++i) {
        Status st = Status::ok;
        if (i < 3) {
          REQUIRE_NO_ALLOCATION({ st = cycle(f, fl, S(i) * S(0.1f), k_true, g, true); });
        } else {
          st = cycle(f, fl, S(i) * S(0.1f), k_true, g, true);
        }
        if (i > 0 && st != Status::ok) ++rejected;
      }
      const double ed = std::abs(static_cast<double>(f.vertical_wind() - fl.wind(2)));
      const double eh = static_cast<double>((f.wind() - fl.wind.template head<2>()).norm());
      const double ek = std::abs(static_cast<double>(f.scale() - k_true));
      worst_d = std::max(worst_d, ed);
      worst_h = std::max(worst_h, eh);
      worst_k = std::max(worst_k, ek);
      INFO((in_turns ? "in turns" : "in the filter") << ", seed " << seed << ": vertical " << ed << ", horizontal "
                                                      << eh << ", scale " << ek);
      // The 3-state filter's bounds (scale 1%, wind 0.5 m/s) hold with the fourth state; the
      // vertical wind within 0.2 m/s: the vane's 0.01 rad at 18 m/s is 0.18 m/s per reading,
      // averaged over 300 readings.
      CHECK(ed < 0.2);
      CHECK(eh < 0.5);
      CHECK(ek < 0.01);
      CHECK(rejected == 0);
    }
    WARN("vertical wind, 10 seeds at " << steps / 10 << " s: worst errors vertical " << worst_d << " m/s, horizontal "
                                       << worst_h << " m/s, scale " << worst_k);
  }
}

TEMPLATE_TEST_CASE("WindEkf with vertical wind: without an angle of attack on a level line w_d is not observable",
                   "[wind][wind_ekf]", float, double) {
  using S = TestType;
  // Straight and level (bank and pitch 0): the body y and x axes have no down component, so
  // sideslip carries nothing of w_d, and the airspeed only its second-order share. The variance
  // of w_d must not shrink. With the vane (filter sd 0.05 rad, i.e. V sd = 0.9 m/s of w_d per
  // reading) it falls from 1 to about the random walk's steady state sqrt(Q R') =
  // sqrt(0.001 * 0.81) = 0.028 m^2/s^2 in 10 s: checked below 0.05.
  for (const bool vane : {false, true}) {
    Pcg32 g(5u);
    Flight<S> fl;
    fl.bank = S(0);
    fl.pitch = S(0);
    fl.turn_rate = S(0);
    WindEkf<S, true> f;
    for (int i = 0; i <= 100; ++i) (void)cycle(f, fl, S(i) * S(0.1f), S(1), g, vane);
    const S var = f.covariance()(3, 3);
    INFO("vane " << vane << ": var(w_d) " << var);
    if (vane) {
      CHECK(var < S(0.05f));
    } else {
      CHECK(var >= f.params().initial_vertical_variance);
    }
  }
}

TEMPLATE_TEST_CASE("WindEkf with vertical wind: bad angle-of-attack input leaves the state unchanged",
                   "[wind][wind_ekf]", float, double) {
  using S = TestType;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  Flight<S> fl;
  WindEkf<S, true> f;
  CHECK(f.fuse_angle_of_attack(fl.ground_velocity(S(0)), fl.attitude(S(0)), S(0.05f)) == Status::not_initialized);
  Pcg32 g(11u);
  for (int i = 0; i < 50; ++i) (void)cycle(f, fl, S(i) * S(0.1f), S(1), g, true);
  const Vector<S, 4> x = f.state();
  const Eigen::Matrix<S, 4, 4> p = f.covariance();
  const Vector3<S> vg = fl.ground_velocity(S(5));
  const Quaternion<S> q = fl.attitude(S(5));
  Quaternion<S> zero_q = q;
  zero_q.coeffs().setZero();
  REQUIRE_NO_ALLOCATION({
    CHECK(f.fuse_angle_of_attack(vg, q, nan) == Status::rejected_non_finite);
    CHECK(f.fuse_angle_of_attack(Vector3<S>(nan, S(0), S(0)), q, S(0.05f)) == Status::rejected_non_finite);
    CHECK(f.fuse_angle_of_attack(vg, q, S(0.8f)) == Status::rejected_out_of_range);   // beyond pi/4
    CHECK(f.fuse_angle_of_attack(vg, q, S(-0.8f)) == Status::rejected_out_of_range);
    CHECK(f.fuse_angle_of_attack(vg, zero_q, S(0.05f)) == Status::degenerate_geometry);
    CHECK(f.fuse_angle_of_attack(fl.wind, q, S(0.05f)) == Status::not_observable);  // no air flow
    CHECK(f.fuse_angle_of_attack(vg, q, S(0.7f)) == Status::rejected_gated);        // 0.64 rad off
  });
  CHECK(f.state() == x);
  CHECK(f.covariance() == p);
  typename WindEkf<S, true>::Params bad;
  bad.aoa_variance = S(0);
  CHECK(f.set_params(bad) == Status::invalid_params);
  bad = typename WindEkf<S, true>::Params{};
  bad.initial_vertical_variance = nan;
  CHECK(f.set_params(bad) == Status::invalid_params);
}

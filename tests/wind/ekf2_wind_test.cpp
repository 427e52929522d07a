// Ekf2Wind, the EKF2-like wind of the px4_ekf2 source, on simulated flights at 16 m/s (straight
// legs and 30 deg turns, 10 Hz, GNSS velocity every other step): convergence to a steady wind,
// EKF2's innovation variance and gate semantics and its wind-only airspeed/sideslip gains, the
// Jacobians against central differences, and consistency (NEES of the wind over frozen seeds
// within a chi-square margin) on a flight simulated with the filter's own noise model. There
// are no EKF2 reference outputs here: nothing is compared with EKF2's numbers. Float and double,
// no allocation.
#include <cmath>
#include <cstdint>

#include <catch2/catch.hpp>

#include "leeway/core/random.hpp"
#include "leeway/core/rotation.hpp"
#include "leeway/filter/jacobian_check.hpp"
#include "leeway/wind/ekf2_wind.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

namespace {

// A flight that turns at 30 deg of bank during [30, 50) s and [90, 110) s of every 120 s and
// flies straight otherwise. Air velocity a = v - w, heading = its direction (zero sideslip).
template <class S>
struct Flight {
  S t{0};
  Vector2<S> air{S(16), S(0)};
  Vector2<S> wind{S(3), S(-4)};
  S yaw_rate() const {
    const S phase = std::fmod(t, S(120));
    const bool turning = (phase >= S(30) && phase < S(50)) || (phase >= S(90) && phase < S(110));
    return turning ? S(9.80665) * std::tan(S(0.5235988)) / air.norm() : S(0);
  }
  S bank() const { return yaw_rate() != S(0) ? S(0.5235988) : S(0); }
  S heading() const { return std::atan2(air(1), air(0)); }
  Vector2<S> ground() const { return air + wind; }
  Quaternion<S> attitude() const { return quat_from_euler(Euler<S>{bank(), S(0), heading()}); }
  // The filter's own model: v' = w + Rot(r dt)(v - w) + n_v, w' = w + n_w.
  void step(S dt, S r, Pcg32& gen, S velocity_nsd, S wind_nsd) {
    const S c = std::cos(r * dt), s = std::sin(r * dt);
    const Vector2<S> rotated(c * air(0) - s * air(1), s * air(0) + c * air(1));
    const Vector2<S> nv(velocity_nsd * std::sqrt(dt) * normal<S>(gen), velocity_nsd * std::sqrt(dt) * normal<S>(gen));
    const Vector2<S> nw(wind_nsd * std::sqrt(dt) * normal<S>(gen), wind_nsd * std::sqrt(dt) * normal<S>(gen));
    air = rotated + nv - nw;
    wind += nw;
    t += dt;
  }
};

struct Noise {
  double gnss{0.05}, airspeed{0.3}, gyro{0.005};
};

// Flies `seconds` and returns the filter; readings carry the given white noise.
template <class S>
Ekf2Wind<S> fly(std::uint64_t seed, double seconds, const Noise& n, const typename Ekf2Wind<S>::Params& p,
                S truth_velocity_nsd = S(0), S truth_wind_nsd = S(0), Flight<S>* out = nullptr) {
  Pcg32 gen{seed};
  Flight<S> f;
  Ekf2Wind<S> ekf;
  REQUIRE(ekf.set_params(p) == Status::ok);
  const S dt = S(0.1);
  const int steps = static_cast<int>(seconds / 0.1);
  for (int k = 0; k < steps; ++k) {
    const S r = f.yaw_rate();
    if (ekf.initialized()) REQUIRE(ekf.predict(dt, r + S(n.gyro) * normal<S>(gen)) == Status::ok);
    if (k % 2 == 0) {
      const Vector2<S> vg = f.ground();
      const Vector3<S> v(vg(0) + S(n.gnss) * normal<S>(gen), vg(1) + S(n.gnss) * normal<S>(gen), S(0));
      const S tas = f.air.norm() + S(n.airspeed) * normal<S>(gen);
      if (!ekf.initialized()) {
        REQUIRE(ekf.init(v, f.heading(), tas) == Status::ok);
      } else {
        const Status sv = ekf.fuse_gnss_velocity(Vector2<S>(v.template head<2>()));
        const Status sa = ekf.fuse_airspeed(tas, S(0));
        const Status sb = ekf.fuse_sideslip(f.attitude(), S(0));
        CHECK((sv == Status::ok || sv == Status::rejected_gated));
        INFO("airspeed " << tas << ": " << to_string(sa));
        const bool below = tas <= p.airspeed_threshold && sa == Status::not_observable;  // EKF2_ARSP_THR
        CHECK((sa == Status::ok || sa == Status::rejected_gated || below));
        CHECK((sb == Status::ok || sb == Status::rejected_gated || sb == Status::not_observable));
      }
    }
    f.step(dt, r, gen, truth_velocity_nsd, truth_wind_nsd);
  }
  if (out) *out = f;
  return ekf;
}

}  // namespace

TEMPLATE_TEST_CASE("Ekf2Wind: a steady wind with turns converges to the true wind", "[wind][ekf2]", float, double) {
  using S = TestType;
  // Fixed target: within 0.5 m/s of the true (3, -4) m/s after 120 s (two turns), on each of
  // seeds 1-10, with EKF2's noise parameters and sensors better than they assume.
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Flight<S> f;
    const Ekf2Wind<S> ekf = fly<S>(seed, 120, Noise{}, typename Ekf2Wind<S>::Params{}, S(0), S(0), &f);
    INFO("seed " << seed << ": wind " << ekf.wind().transpose());
    CHECK((ekf.wind() - f.wind).norm() < S(0.5));
    CHECK((ekf.wind_variance().array() > S(0)).all());
  }
}

TEMPLATE_TEST_CASE("Ekf2Wind: EKF2's innovation variance, test ratio and gate; wind-only gains", "[wind][ekf2]", float,
                   double) {
  using S = TestType;
  Ekf2Wind<S> ekf;
  const Vector3<S> vg(S(16), S(2), S(0));
  REQUIRE(ekf.init(vg, S(0), S(16)) == Status::ok);
  REQUIRE(ekf.predict(S(0.1), S(0)) == Status::ok);
  // By hand: the air velocity is (16, 0) - w... at init w = (0, 2), so v - w = (16, 0) and
  // H = (1, 0, -1, 0); S = P00 - 2 P02 + P22 + R.
  const auto p = ekf.covariance();
  const S r = S(1.4) * S(1.4);
  const S s_hand = p(0, 0) - S(2) * p(0, 2) + p(2, 2) + r;
  const auto before = ekf.state();
  // A reading whose test ratio is just above 1 (gate 3 SD) is rejected, state unchanged.
  const S y_over = S(3.02) * std::sqrt(s_hand);
  CHECK(ekf.fuse_airspeed(S(16) + y_over, S(0)) == Status::rejected_gated);
  CHECK(ekf.state() == before);
  CHECK(ekf.airspeed_innovation().variance == Approx(s_hand).epsilon(1e-5));
  CHECK(ekf.airspeed_innovation().test_ratio == Approx(y_over * y_over / (S(9) * s_hand)).epsilon(1e-4));
  CHECK(ekf.airspeed_innovation().test_ratio > S(1));
  CHECK_FALSE(ekf.airspeed_innovation().fused);
  // Just below: fused, and only the wind moves (EKF2's update_wind_only with GNSS aiding).
  const S y_under = S(2.98) * std::sqrt(s_hand);
  CHECK(ekf.fuse_airspeed(S(16) + y_under, S(0)) == Status::ok);
  CHECK(ekf.airspeed_innovation().fused);
  CHECK(ekf.airspeed_innovation().test_ratio < S(1));
  CHECK(ekf.velocity()(0) == before(0));
  CHECK(ekf.velocity()(1) == before(1));
  CHECK(ekf.wind()(0) < before(2));  // a higher airspeed than predicted: more head wind
  // Below EKF2_ARSP_THR (8 m/s on fixed wing) no airspeed is fused.
  CHECK(ekf.fuse_airspeed(S(7.9), S(0)) == Status::not_observable);
  // The synthetic sideslip: 5 SD gate, at most every 150 ms of predicted time.
  const Quaternion<S> q = quat_from_euler(Euler<S>{S(0), S(0), S(0)});
  const Status first = ekf.fuse_sideslip(q, S(0));
  CHECK(first == Status::ok);
  CHECK(ekf.fuse_sideslip(q, S(0)) == Status::not_observable);  // not due yet
  REQUIRE(ekf.predict(S(0.1), S(0)) == Status::ok);
  CHECK(ekf.fuse_sideslip(q, S(0)) == Status::not_observable);  // 0.1 s < 0.15 s
  REQUIRE(ekf.predict(S(0.1), S(0)) == Status::ok);
  const auto v_before = ekf.velocity();
  CHECK(ekf.fuse_sideslip(q, S(0)) == Status::ok);
  CHECK(ekf.velocity() == v_before);
  CHECK(ekf.sideslip_innovation().variance > S(0.09));  // S = H P H^T + EKF2_BETA_NOISE^2
  // GNSS velocity: full gain, 5 SD gate per axis.
  CHECK(ekf.fuse_gnss_velocity(Vector2<S>(S(16), S(2))) == Status::ok);
  CHECK(ekf.fuse_gnss_velocity(Vector2<S>(S(36), S(2))) == Status::rejected_gated);
  // Rejections leave the state unchanged.
  const auto x = ekf.state();
  const auto pp = ekf.covariance();
  CHECK(ekf.predict(S(0), S(0)) == Status::rejected_bad_dt);
  CHECK(ekf.predict(S(0.1), S(20)) == Status::rejected_out_of_range);
  CHECK(ekf.fuse_airspeed(std::numeric_limits<S>::quiet_NaN(), S(0)) == Status::rejected_non_finite);
  CHECK(ekf.fuse_airspeed(S(-1), S(0)) == Status::rejected_out_of_range);
  CHECK(ekf.fuse_sideslip(Quaternion<S>(S(0), S(0), S(0), S(0)), S(0)) == Status::degenerate_geometry);
  CHECK(ekf.state() == x);
  CHECK(ekf.covariance() == pp);
  typename Ekf2Wind<S>::Params bad;
  bad.airspeed_gate = S(0.5);  // EKF2 takes max(gate, 1)
  CHECK(ekf.set_params(bad) == Status::invalid_params);
  Ekf2Wind<S> fresh;
  CHECK(fresh.predict(S(0.1), S(0)) == Status::not_initialized);
  CHECK(fresh.init(vg, S(0), S(5)) == Status::rejected_out_of_range);  // below the threshold, not 0
  CHECK_FALSE(fresh.initialized());
  // Without an airspeed (tas = 0): zero wind, EKF2's initial_wind_uncertainty 1 m/s.
  REQUIRE(fresh.init(vg, S(0), S(0)) == Status::ok);
  CHECK(fresh.wind() == Vector2<S>::Zero());
  CHECK(fresh.wind_variance()(0) == Approx(1.0));
}

TEMPLATE_TEST_CASE("Ekf2Wind: Jacobians against central differences", "[wind][ekf2]", float, double) {
  using S = TestType;
  Pcg32 gen{3u};
  const S tol = std::is_same<S, float>::value ? S(2e-2) : S(1e-6);
  for (int i = 0; i < 50; ++i) {
    const Vector<S, 4> x(uniform<S>(gen, S(-20), S(20)), uniform<S>(gen, S(-20), S(20)), uniform<S>(gen, S(-8), S(8)),
                         uniform<S>(gen, S(-8), S(8)));
    JacobianCheck<S> c;
    detail::Ekf2TurnProcess<S> f{uniform<S>(gen, S(-0.6), S(0.6))};
    REQUIRE(check_process_jacobian(f, x, S(0.1), tol, c) == Status::ok);
    CHECK(c.passed);
    detail::Ekf2AirspeedModel<S> a{uniform<S>(gen, S(-3), S(3))};
    REQUIRE(check_measurement_jacobian(a, x, tol, c) == Status::ok);
    CHECK(c.passed);
    // Sideslip: an attitude near the air velocity's direction (a forward body x).
    detail::Ekf2SideslipModel<S> m;
    m.down_velocity = uniform<S>(gen, S(-2), S(2));
    const S yaw = std::atan2(x(1) - x(3), x(0) - x(2)) + uniform<S>(gen, S(-0.3), S(0.3));
    m.body_to_ned = quat_from_euler(Euler<S>{uniform<S>(gen, S(-0.6), S(0.6)), uniform<S>(gen, S(-0.2), S(0.2)), yaw})
                        .toRotationMatrix();
    if ((x.template head<2>() - x.template tail<2>()).norm() < S(5)) continue;
    REQUIRE(check_measurement_jacobian(m, x, tol, c) == Status::ok);
    CHECK(c.passed);
  }
}

TEST_CASE("Ekf2Wind: NEES of the wind over frozen seeds within a chi-square margin", "[wind][ekf2][statistics]") {
  // A flight simulated with the filter's own model (velocity and wind random walks of the
  // filter's densities, GNSS velocity and airspeed noise equal to EKF2_GPS_V_NOISE and
  // EKF2_EAS_NOISE, exact yaw rate), straight and turning, 150 s. At the end of each of seeds
  // 1-200 the wind NEES e^T P_w^-1 e (2 dof). For a consistent filter the sum is chi-square with
  // 400 dof: mean 400, sd 28.3; accepted within 3 sd. And the count of seeds above the 99%
  // quantile (9.21) is at most 6 (binomial(200, 0.01): P(X > 6) < 0.5%).
  using S = double;
  Ekf2Wind<S>::Params p;
  p.velocity_nsd = 0.1;
  Noise n;
  n.gnss = p.gnss_velocity_noise;
  n.airspeed = p.airspeed_noise;
  n.gyro = 0;
  double sum = 0;
  int above = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    Flight<S> f;
    const Ekf2Wind<S> ekf = fly<S>(seed, 150, n, p, p.velocity_nsd, p.wind_nsd, &f);
    const Vector2<S> e = ekf.wind() - f.wind;
    const Eigen::Matrix2d pw = ekf.covariance().bottomRightCorner<2, 2>();
    const double nees = e.dot(pw.inverse() * e);
    sum += nees;
    above += nees > 9.21 ? 1 : 0;
  }
  INFO("NEES sum " << sum << " over 200 seeds, " << above << " above the 99% quantile");
  CHECK(sum > 400 - 3 * 28.3);
  CHECK(sum < 400 + 3 * 28.3);
  CHECK(above <= 6);
}

TEST_CASE("Ekf2Wind: no allocation", "[wind][ekf2]") {
  Ekf2Wind<float> ekf;
  const Vector3<float> v(16, 1, 0);
  const Quaternion<float> q = quat_from_euler(Euler<float>{0.1f, 0, 0.05f});
  REQUIRE_NO_ALLOCATION({
    REQUIRE(ekf.init(v, 0.0f, 16.0f) == Status::ok);
    for (int i = 0; i < 20; ++i) {
      REQUIRE(ekf.predict(0.1f, 0.1f) == Status::ok);
      (void)ekf.fuse_gnss_velocity(Vector2<float>(16, 1));
      (void)ekf.fuse_airspeed(16.1f, 0);
      (void)ekf.fuse_sideslip(q, 0);
    }
  });
  CHECK(std::isfinite(ekf.wind()(0)));
}

// WindEkf and GnssWindEstimator on synthetic loiters at 18 m/s true airspeed (30 deg bank,
// turn rate g tan(30 deg) / 18 = 0.315 rad/s, a 20 s orbit), 10 Hz, coordinated flight (zero
// sideslip). The Pitot reads k V + noise (sd 0.3 m/s); GNSS velocity is exact. Statistical
// cases run over the frozen seeds 1..10 and must pass on every seed; the bounds are fixed
// targets (scale 1%, wind 0.5 m/s by 30 s; 1 m/s after a 90 deg wind turn), not fitted.
#include <cmath>
#include <cstdint>
#include <limits>

#include <catch2/catch.hpp>

#include "leeway/core/random.hpp"
#include "leeway/filter/jacobian_check.hpp"
#include "leeway/wind/gnss_wind_estimator.hpp"
#include "leeway/wind/wind_ekf.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

namespace {

template <class S>
struct Loiter {
  S airspeed{S(18)};
  S turn_rate{S(9.80665 * 0.57735026918962576 / 18.0)};  // g tan(30 deg) / V
  S bank{S(0.52359877559829887)};
  S heading0{S(0)};

  S heading(S t) const { return wrap_pi(heading0 + turn_rate * t); }
  Quaternion<S> attitude(S t) const { return quat_from_euler(Euler<S>{bank, S(0), heading(t)}); }
  Vector3<S> ground_velocity(S t, const Vector2<S>& wind) const {
    const S h = heading(t);
    return Vector3<S>(airspeed * std::cos(h) + wind(0), airspeed * std::sin(h) + wind(1), S(0));
  }
};

constexpr int kSeeds = 10;
constexpr double kDt = 0.1;

/// One 10 Hz cycle of the WindEkf: predict, airspeed, synthetic zero sideslip.
template <class S>
void cycle(WindEkf<S>& f, const Loiter<S>& l, S t, const Vector2<S>& wind, S tas_reading, Status& tas_status,
           Status& beta_status) {
  const Vector3<S> vg = l.ground_velocity(t, wind);
  const Quaternion<S> q = l.attitude(t);
  if (f.initialized()) REQUIRE(f.predict(S(kDt)) == Status::ok);
  tas_status = f.fuse_airspeed(vg, q, tas_reading);
  beta_status = f.initialized() ? f.fuse_sideslip(vg, q) : Status::not_initialized;
}

}  // namespace

TEMPLATE_TEST_CASE("WindEkf models: analytic Jacobians match finite differences", "[wind][wind_ekf]", float, double) {
  using S = TestType;
  const S tol = std::is_same_v<S, float> ? S(3e-3f) : S(1e-7);
  AirspeedModel<S> a;
  a.ground_velocity = Vector3<S>(S(14), S(9), S(-1));
  SideslipModel<S> b;
  b.ground_velocity = a.ground_velocity;
  b.body_to_ned = dcm_from_euler(Euler<S>{S(0.4), S(0.1), S(0.6)});
  const Vector<S, 3> x(S(3), S(-2), S(1.04f));
  JacobianCheck<S> c;
  REQUIRE(check_measurement_jacobian(a, x, tol, c) == Status::ok);
  CHECK(c.passed);
  REQUIRE(check_measurement_jacobian(b, x, tol, c) == Status::ok);
  CHECK(c.passed);
}

TEMPLATE_TEST_CASE("WindEkf: initialized from the first airspeed through the triangle", "[wind][wind_ekf]", float,
                   double) {
  using S = TestType;
  WindEkf<S> f;
  const Loiter<S> l;
  const Vector2<S> wind(S(3), S(-4));
  CHECK(f.predict(S(0.1)) == Status::not_initialized);
  CHECK(f.fuse_sideslip(l.ground_velocity(S(0), wind), l.attitude(S(0))) == Status::not_initialized);
  // A reading below airspeed_min (on the ground) does not initialize.
  CHECK(f.fuse_airspeed(l.ground_velocity(S(0), wind), l.attitude(S(0)), S(2)) == Status::rejected_out_of_range);
  CHECK_FALSE(f.initialized());
  REQUIRE_NO_ALLOCATION({ REQUIRE(f.fuse_airspeed(l.ground_velocity(S(0), wind), l.attitude(S(0)), S(18)) == Status::ok); });
  REQUIRE(f.initialized());
  // Heading 0: w = v_ground - 18 (1, 0) = the true wind exactly (never zero wind).
  CHECK(f.wind()(0) == Approx(3.0).margin(1e-4));
  CHECK(f.wind()(1) == Approx(-4.0).margin(1e-4));
  CHECK(f.scale() == S(1));
  // Initial covariance: along heading the airspeed variance (1.96) + GNSS (0.25), across it
  // 2 x heading variance x V^2 (2 x 0.01 x 324 = 6.48) + GNSS.
  CHECK(f.covariance()(0, 0) == Approx(2.21).epsilon(1e-5));
  CHECK(f.covariance()(1, 1) == Approx(6.73).epsilon(1e-5));
}

TEMPLATE_TEST_CASE("WindEkf: the initial covariance is the triangle's J Sigma J^T at any heading", "[wind][wind_ekf]",
                   float, double) {
  using S = TestType;
  // Reference: the Jacobian of w = wind_from_airspeed(v, psi, V) by central differences, and
  // Sigma = diag(var_v, var_v, 2 var_psi (heading and sideslip), var_V).
  const typename WindEkf<S>::Params prm;
  for (const double yaw : {0.7, -2.3, 3.0}) {
    const Vector3<S> vg(S(16), S(-5), S(0));
    const S tas = S(18);
    WindEkf<S> f;
    REQUIRE(f.init(vg, quat_from_euler(Euler<S>{S(0), S(0), S(yaw)}), tas) == Status::ok);
    auto w_of = [&](double vn, double ve, double psi, double v) {
      Vector2<double> w;
      REQUIRE(wind_from_airspeed(Vector2<double>(vn, ve), psi, v, w) == Status::ok);
      return w;
    };
    const double x0[4] = {16.0, -5.0, yaw, 18.0};
    Eigen::Matrix<double, 2, 4> j;
    for (int c = 0; c < 4; ++c) {
      double xp[4] = {x0[0], x0[1], x0[2], x0[3]}, xm[4] = {x0[0], x0[1], x0[2], x0[3]};
      xp[c] += 1e-6;
      xm[c] -= 1e-6;
      j.col(c) = (w_of(xp[0], xp[1], xp[2], xp[3]) - w_of(xm[0], xm[1], xm[2], xm[3])) / 2e-6;
    }
    const Eigen::Vector4d sigma(double(prm.initial_velocity_variance), double(prm.initial_velocity_variance),
                                2.0 * double(prm.initial_heading_variance), double(prm.airspeed_variance));
    const Eigen::Matrix2d ref = j * sigma.asDiagonal() * j.transpose();
    INFO("yaw " << yaw);
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c) CHECK(double(f.covariance()(r, c)) == Approx(ref(r, c)).margin(1e-4).epsilon(1e-5));
    CHECK(f.covariance()(2, 2) == prm.initial_scale_variance);
    CHECK(f.covariance()(0, 2) == S(0));
  }
}

TEMPLATE_TEST_CASE("WindEkf: 5% scale error converges to 1% and 0.5 m/s, learned in the filter by 30 s, in turns by 40 s",
                   "[wind][wind_ekf]", float, double) {
  using S = TestType;
  // The Pitot reads 5% high (k = 1.05) in a (3, -4) m/s wind. The scale as a filter state
  // (PX4's way) is learned from every reading; learned in turns (the default) it gets one
  // measurement per half orbit whose variance allows for an error correlated over the
  // correlation time (turn_scale.hpp), so in this calm loiter it takes two half orbits more.
  const S k_true = S(1.05f);
  const Vector2<S> wind(S(3), S(-4));
  for (const bool in_turns : {false, true}) {
    const int steps = in_turns ? 400 : 300;
    double worst_k = 0.0, worst_w = 0.0;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      Pcg32 g(static_cast<std::uint64_t>(seed));
      Loiter<S> l;
      l.heading0 = uniform(g, -pi<S>, pi<S>);
      typename WindEkf<S>::Params prm;
      prm.learn_scale_in_turns = in_turns;
      WindEkf<S> f;
      REQUIRE(f.set_params(prm) == Status::ok);
      Status ts = Status::ok, bs = Status::ok;
      int rejected = 0;
      for (int i = 0; i <= steps; ++i) {
        const S t = S(i) * S(kDt);
        const S z = k_true * l.airspeed + normal(g, S(0), S(0.3f));
        if (i < 3) {
          REQUIRE_NO_ALLOCATION({ cycle(f, l, t, wind, z, ts, bs); });
        } else {
          cycle(f, l, t, wind, z, ts, bs);
        }
        if (ts != Status::ok) ++rejected;
      }
      const double ek = std::abs(static_cast<double>(f.scale() - k_true));
      const double ew = static_cast<double>((f.wind() - wind).norm());
      worst_k = std::max(worst_k, ek);
      worst_w = std::max(worst_w, ew);
      INFO((in_turns ? "in turns" : "in the filter") << ", seed " << seed << ": scale error " << ek << ", wind error "
                                                      << ew << ", rejected " << rejected);
      CHECK(ek < 0.01);
      CHECK(ew < 0.5);
      CHECK(rejected == 0);
    }
    WARN("5% scale error, 10 seeds at " << steps / 10 << " s, scale " << (in_turns ? "learned in turns" : "in the filter")
                                        << ": worst scale error " << worst_k << ", worst wind error " << worst_w << " m/s");
  }
}

TEMPLATE_TEST_CASE("WindEkf: a wind turning 90 deg over 60 s is tracked within 1 m/s after the turn",
                   "[wind][wind_ekf]", float, double) {
  using S = TestType;
  double worst = 0.0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    Pcg32 g(100u + static_cast<std::uint64_t>(seed));
    Loiter<S> l;
    l.heading0 = uniform(g, -pi<S>, pi<S>);
    WindEkf<S> f;
    Status ts = Status::ok, bs = Status::ok;
    // 5 m/s toward north for 30 s, turning to east between 30 s and 90 s, then 30 s more.
    for (int i = 0; i <= 1200; ++i) {
      const S t = S(i) * S(kDt);
      const S a = half_pi<S> * clamp((t - S(30)) / S(60), S(0), S(1));
      const Vector2<S> wind(S(5) * std::cos(a), S(5) * std::sin(a));
      cycle(f, l, t, wind, l.airspeed + normal(g, S(0), S(0.3f)), ts, bs);
      if (t >= S(90)) {
        const double e = static_cast<double>((f.wind() - wind).norm());
        worst = std::max(worst, e);
        INFO("seed " << seed << " t " << t);
        REQUIRE(e < 1.0);
      }
    }
  }
  WARN("wind turning 90 deg in 60 s: worst error after the turn " << worst << " m/s");
}

TEMPLATE_TEST_CASE("WindEkf: a frozen Pitot and a Pitot dropping to zero are reported within 10 s",
                   "[wind][wind_ekf]", float, double) {
  using S = TestType;
  const Vector2<S> wind(S(3), S(-4));
  for (int mode = 0; mode < 2; ++mode) {
    Pcg32 g(7u);
    Loiter<S> l;
    WindEkf<S> f;
    Status ts = Status::ok, bs = Status::ok;
    S frozen_value = S(0);
    double fault_at = -1.0;
    int accepted_after = 0;
    for (int i = 0; i <= 900; ++i) {
      const S t = S(i) * S(kDt);
      S z = l.airspeed + normal(g, S(0), S(0.3f));
      if (i == 400) frozen_value = z;
      if (i >= 400) z = mode == 0 ? frozen_value : S(0);  // the fault starts at 40 s
      cycle(f, l, t, wind, z, ts, bs);
      if (i >= 400 && ts == Status::ok) ++accepted_after;
      if (i >= 400 && ts == Status::sensor_fault && fault_at < 0.0) fault_at = static_cast<double>(t);
      // The sideslip keeps the wind estimate going; it never jumps away.
      REQUIRE((f.wind() - wind).norm() < S(1.5f));
    }
    INFO((mode == 0 ? "frozen" : "zero") << ": fault reported at " << fault_at << " s, accepted after fault "
                                         << accepted_after);
    CHECK(fault_at >= 40.0);
    CHECK(fault_at <= 50.0);
    CHECK(f.airspeed_fault());
    CHECK(ts == Status::sensor_fault);
    // Frozen: the first 2 s of identical readings still agree with the truth and are fused;
    // zero: every reading after the drop is gated (18 m/s innovation, 3 sigma is about 4.3).
    if (mode == 1) CHECK(accepted_after == 0);
    // 2 s of bit-identical readings at 10 Hz plus the frozen value's own (genuine) sample.
    CHECK(accepted_after <= 21);
    CHECK(f.reinit_count() == 0);
  }
}

TEMPLATE_TEST_CASE("WindEkf: NaN and out-of-range inputs leave the state unchanged", "[wind][wind_ekf]", float,
                   double) {
  using S = TestType;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const Loiter<S> l;
  const Vector2<S> wind(S(3), S(-4));
  WindEkf<S> f;
  Status ts = Status::ok, bs = Status::ok;
  Pcg32 g(3u);
  for (int i = 0; i < 50; ++i) cycle(f, l, S(i) * S(kDt), wind, l.airspeed + normal(g, S(0), S(0.3f)), ts, bs);
  const Vector3<S> x = f.state();
  const Eigen::Matrix<S, 3, 3> p = f.covariance();
  const Vector3<S> vg = l.ground_velocity(S(5), wind);
  const Quaternion<S> q = l.attitude(S(5));
  Quaternion<S> zero_q = q;
  zero_q.coeffs().setZero();
  REQUIRE_NO_ALLOCATION({
    CHECK(f.fuse_airspeed(vg, q, nan) == Status::rejected_non_finite);
    CHECK(f.fuse_airspeed(Vector3<S>(nan, S(0), S(0)), q, S(18)) == Status::rejected_non_finite);
    CHECK(f.fuse_airspeed(vg, q, S(-1)) == Status::rejected_out_of_range);
    CHECK(f.fuse_airspeed(vg, q, S(150)) == Status::rejected_out_of_range);
    CHECK(f.fuse_airspeed(vg, zero_q, S(18)) == Status::degenerate_geometry);
    CHECK(f.fuse_sideslip(vg, q, nan) == Status::rejected_non_finite);
    CHECK(f.fuse_sideslip(vg, q, S(2)) == Status::rejected_out_of_range);
    CHECK(f.fuse_sideslip(Vector3<S>(S(3), S(-4), S(0)), q) == Status::not_observable);  // no air flow
    CHECK(f.predict(nan) == Status::rejected_non_finite);
    CHECK(f.predict(S(0)) == Status::rejected_bad_dt);
    CHECK(f.predict(S(2)) == Status::rejected_bad_dt);
  });
  CHECK(f.state() == x);
  CHECK(f.covariance() == p);
  typename WindEkf<S>::Params bad;
  bad.airspeed_gate = S(0);
  CHECK(f.set_params(bad) == Status::invalid_params);
  CHECK(f.params().airspeed_gate == S(3));
}

TEMPLATE_TEST_CASE("WindEkf px4_v114(): no clip at initialization, the diagonal clipped after a fusion, noise once per second",
                   "[wind][wind_ekf]", float, double) {
  using S = TestType;
  WindEkf<S> f;
  REQUIRE(f.set_params(WindEkf<S>::Params::px4_v114()) == Status::ok);
  // Heading north at 30 m/s through the air, 2 m/s of wind toward north: by hand, P00 =
  // 0.25 + 1.96 (GNSS velocity + airspeed along the heading), P11 = 0.25 + 30^2 (15 deg)^2
  // across it (61.93, above the cap of 25), P22 = 0.
  const Vector3<S> vg(S(32), S(0), S(0));
  const Quaternion<S> q = Quaternion<S>::Identity();
  REQUIRE(f.fuse_airspeed(vg, q, S(30)) == Status::ok);
  CHECK(f.wind()(0) == Approx(2.0).margin(1e-5));
  CHECK(f.covariance()(0, 0) == Approx(2.21).epsilon(1e-5));
  CHECK(f.covariance()(1, 1) == Approx(0.25 + 900.0 * 0.0685389).epsilon(1e-5));
  CHECK(f.covariance()(2, 2) == S(0));
  // The zero sideslip takes 26.8 off P11 (61.93^2 / 900 / (61.93 / 900 + 0.09)): 35.1, clipped to 25.
  REQUIRE(f.fuse_sideslip(vg, q) == Status::ok);
  CHECK(f.covariance()(1, 1) == S(25));
  const Vector3<S> x = f.state();
  const Eigen::Matrix<S, 3, 3> p = f.covariance();
  // Bad steps are rejected with nothing changed, the clock included.
  CHECK(f.predict(std::numeric_limits<S>::quiet_NaN()) == Status::rejected_non_finite);
  CHECK(f.predict(S(0)) == Status::rejected_bad_dt);
  CHECK(f.predict(S(2)) == Status::rejected_bad_dt);
  CHECK(f.state() == x);
  CHECK(f.covariance() == p);
  // The first predict starts the clock; 0.9 s later still no noise; at 1 s the noise of 1 s.
  for (int i = 0; i < 10; ++i) REQUIRE(f.predict(S(0.1f)) == Status::ok);
  CHECK(f.covariance() == p);
  REQUIRE(f.predict(S(0.1f)) == Status::ok);
  CHECK(f.covariance()(0, 0) - p(0, 0) == Approx(1e-4).margin(1e-6));  // float: 2.21 has an ulp of 2.4e-7
  CHECK(f.covariance()(2, 2) - p(2, 2) == Approx(1e-8).epsilon(1e-3));
}

TEMPLATE_TEST_CASE("GNSS-only wind: 5 m/s recovered within 1 m/s after one orbit; not observable on a straight line",
                   "[wind][gnss_wind]", float, double) {
  using S = TestType;
  const Vector2<S> wind(S(-3), S(4));  // 5 m/s
  const S heading_noise = S(0.03f);    // 1.7 deg sd heading error
  double worst_observable_at = 0.0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    Pcg32 g(200u + static_cast<std::uint64_t>(seed));
    Loiter<S> l;
    l.heading0 = uniform(g, -pi<S>, pi<S>);
    const S orbit = two_pi<S> / l.turn_rate;  // 19.97 s
    GnssWindEstimator<S> est;
    Vector2<S> w = Vector2<S>::Zero();
    S va = S(0);
    const int n = static_cast<int>(orbit / S(kDt)) + 1;
    double observable_at = -1.0;
    for (int i = 0; i <= n; ++i) {
      const S t = S(i) * S(kDt);
      const Vector3<S> vg = l.ground_velocity(t, wind);
      if (est.initialized()) REQUIRE(est.predict(S(kDt)) == Status::ok);
      const S psi = l.heading(t) + normal(g, S(0), heading_noise);
      REQUIRE_NO_ALLOCATION({ REQUIRE(est.update(Vector2<S>(vg.template head<2>()), psi) == Status::ok); });
      // It must not claim to know before the heading has changed by 10 degrees.
      const Status es = est.estimate(w, va);
      if (l.turn_rate * t < deg_to_rad(S(10))) REQUIRE(es == Status::not_observable);
      if (es == Status::ok && observable_at < 0) observable_at = static_cast<double>(t);
      // Once it claims to know, it is within 3 of its sds (sd <= 1 m/s) of the truth.
      if (es == Status::ok) REQUIRE((w - wind).norm() < S(3));
    }
    worst_observable_at = std::max(worst_observable_at, observable_at);
    REQUIRE(est.estimate(w, va) == Status::ok);
    INFO("seed " << seed << ": wind error " << (w - wind).norm() << ", airspeed " << va);
    CHECK((w - wind).norm() < S(1));
    CHECK(std::abs(va - l.airspeed) < S(1));
  }
  WARN("GNSS-only: observable (sd < 1 m/s) at the latest after " << worst_observable_at << " s of turning at "
                                                                  << 0.315 << " rad/s");
  // Straight and level, 60 s: never observable.
  GnssWindEstimator<S> line;
  Vector2<S> w;
  S va;
  CHECK(line.estimate(w, va) == Status::not_initialized);
  for (int i = 0; i < 600; ++i) {
    if (line.initialized()) REQUIRE(line.predict(S(kDt)) == Status::ok);
    REQUIRE(line.update(Vector2<S>(S(18) - S(3), S(4)), S(0)) == Status::ok);
    REQUIRE(line.estimate(w, va) == Status::not_observable);
  }
  CHECK(line.update(Vector2<S>(std::numeric_limits<S>::quiet_NaN(), S(0)), S(0)) == Status::rejected_non_finite);
}

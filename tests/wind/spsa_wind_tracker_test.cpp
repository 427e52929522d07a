// The SPSA wind tracker: the paper form follows its printed update equations, its trial
// perturbations are independent, zero-mean and of size beta, and the engineered form
// converges, tracks a turning wind, wraps through north, and survives bad input.
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "leeway/core/random.hpp"
#include "leeway/wind/spsa_wind_tracker.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

namespace {
// A synthetic flight: 16 m/s airspeed, pitch 0.03 rad, straight for 20 s then turning at
// 0.15 rad/s for 20 s, repeating; ground velocity = air velocity + wind; fixes at 5 Hz.
template <class S>
struct Flight {
  S psi{0};
  TrackerReadings<S> at(int k, const Vector3<S>& wind, bool airspeed = true) {
    const S t = S(0.1) * S(k);
    const S rate = std::fmod(t, S(40)) < S(20) ? S(0) : S(0.15);
    psi = wrap_pi(psi + rate * S(0.1));
    TrackerReadings<S> in;
    in.attitude = Euler<S>{S(0), S(0.03), psi};
    in.attitude_valid = true;
    const S v = S(16) * std::cos(S(0.03));
    in.gnss_velocity << v * std::cos(psi) + wind(0), v * std::sin(psi) + wind(1), wind(2);
    in.gnss_valid = true;
    in.gnss_fresh = (k % 2) == 0;
    in.airspeed = S(16);
    in.airspeed_valid = airspeed;
    return in;
  }
};
}  // namespace

TEMPLATE_TEST_CASE("paper form: the printed update equations, step by step", "[wind][tracker]", float, double) {
  using S = TestType;
  typename SpsaWindTracker<S>::Params p;
  p.form = TrackerForm::paper;
  p.seed = 77;
  SpsaWindTracker<S> t;
  REQUIRE(t.set_params(p) == Status::ok);
  // The same generator and draws the tracker uses, so the test knows Delta_t in advance.
  Pcg32 gen(77u);
  S theta = S(0), b = S(0), h = S(0);
  TrackerReadings<S> in;
  in.gnss_valid = in.gnss_fresh = in.attitude_valid = true;
  in.on_leg = true;
  in.leg_start = Vector2<S>(S(0), S(0));
  in.leg_end = Vector2<S>(S(1000), S(0));
  in.target_altitude = S(100);
  for (int k = 0; k < 3; ++k) {
    in.position << S(10 * k), S(3 + k), S(-(98 + k));  // 3, 4, 5 m right of the leg; 2, 1, 0 m low
    in.gnss_velocity << S(15), S(1 + k), S(0);
    in.wanted_course = S(0.02) * S(k);
    const S d1 = p.paper.beta * rademacher<S>(gen), d2 = p.paper.beta * rademacher<S>(gen),
            d3 = p.paper.beta * rademacher<S>(gen);
    const S eps_theta = angle_diff(in.wanted_course, std::atan2(in.gnss_velocity(1), in.gnss_velocity(0)));
    const S eps_b = S(3 + k);
    const S eps_h = S(2 - k);
    TrackerOutput<S> out;
    REQUIRE_NO_ALLOCATION({ REQUIRE(t.step(in, S(0.1), out) == Status::ok); });
    // u_t = u^_{t-1} + Delta_t, then the three updates of section 4.3.2.
    CHECK(out.perturbation(0) == d1);
    CHECK(out.perturbation(1) == d2);
    CHECK(out.perturbation(2) == d3);
    CHECK(out.control(0) == Approx((b + d2) * std::cos(theta + d1)).margin(1e-6));
    CHECK(out.control(2) == Approx(h + d3).margin(1e-6));
    theta = wrap_pi(theta - p.paper.alpha1 * d1 * eps_theta);
    b = b - p.paper.alpha2 * d2 * eps_b;
    h = h - p.paper.alpha3 * d3 * eps_h;
    CHECK(out.direction == Approx(theta).margin(1e-6));
    CHECK(out.strength == Approx(b).margin(1e-6));
    CHECK(out.vertical == Approx(h).margin(1e-6));
    CHECK(out.wind(0) == Approx(b * std::cos(theta)).margin(1e-6));
  }
}

TEMPLATE_TEST_CASE("paper form: trial perturbations are +-beta, zero-mean and independent", "[wind][tracker]", float,
                   double) {
  using S = TestType;
  typename SpsaWindTracker<S>::Params p;
  p.form = TrackerForm::paper;
  p.paper.beta = S(0.2);
  SpsaWindTracker<S> t;
  REQUIRE(t.set_params(p) == Status::ok);
  TrackerReadings<S> in;  // no leg: the estimates do not move, the perturbations are drawn
  const int n = 20000;
  double sum[3] = {0, 0, 0}, cross01 = 0, cross12 = 0, lag1 = 0;
  S prev = S(0);
  for (int k = 0; k < n; ++k) {
    TrackerOutput<S> out;
    CHECK(t.step(in, S(0.1), out) == Status::not_observable);
    for (int i = 0; i < 3; ++i) {
      REQUIRE(std::abs(out.perturbation(i)) == p.paper.beta);
      sum[i] += static_cast<double>(out.perturbation(i));
    }
    cross01 += static_cast<double>(out.perturbation(0) * out.perturbation(1));
    cross12 += static_cast<double>(out.perturbation(1) * out.perturbation(2));
    lag1 += static_cast<double>(prev * out.perturbation(0));
    prev = out.perturbation(0);
  }
  // Means and correlations of +-beta draws: standard error beta / sqrt(n) (beta^2 / sqrt(n)
  // for products); the bounds are 5 standard errors.
  const double b = 0.2, se = b / std::sqrt(double(n)), se2 = b * b / std::sqrt(double(n));
  for (int i = 0; i < 3; ++i) CHECK(std::abs(sum[i] / n) < 5 * se);
  CHECK(std::abs(cross01 / n) < 5 * se2);
  CHECK(std::abs(cross12 / n) < 5 * se2);
  CHECK(std::abs(lag1 / n) < 5 * se2);
}

TEMPLATE_TEST_CASE("engineered form: converges to a steady 5 m/s wind within 1 m/s", "[wind][tracker]", float, double) {
  using S = TestType;
  // Stated time: within 1 m/s of the truth by 15 s (min_samples fixes, then 2 SPSA
  // iterations per step at gain 0.15), and stays there.
  for (const bool airspeed : {true, false}) {
    SpsaWindTracker<S> t;
    REQUIRE(t.set_params(typename SpsaWindTracker<S>::Params{}) == Status::ok);
    const Vector3<S> wind(S(3), S(-4), S(0));
    Flight<S> f;
    S worst = S(0);
    REQUIRE_NO_ALLOCATION({
      for (int k = 0; k < 1200; ++k) {
        TrackerOutput<S> out;
        const Status st = t.step(f.at(k, wind, airspeed), S(0.1), out);
        REQUIRE((st == Status::ok || st == Status::not_observable));
        if (k >= 150) worst = std::max(worst, (out.wind - wind).template head<2>().norm());
      }
    });
    INFO("airspeed sensor " << airspeed);
    CHECK(worst < S(1));
  }
}

TEMPLATE_TEST_CASE("engineered form: identifies a heading bias and an airspeed scale error", "[wind][tracker]", float,
                   double) {
  using S = TestType;
  // The aircraft's true heading is 5 deg right of the measured one, its true airspeed 10%
  // above the reading: the turns make both observable.
  SpsaWindTracker<S> t;
  REQUIRE(t.set_params(typename SpsaWindTracker<S>::Params{}) == Status::ok);
  const Vector3<S> wind(S(-2), S(4), S(0));
  Flight<S> f;
  TrackerOutput<S> out;
  for (int k = 0; k < 2400; ++k) {
    TrackerReadings<S> in = f.at(k, Vector3<S>::Zero());
    const S psi_true = in.attitude.yaw + deg_to_rad(S(5));
    const S v = S(17.6) * std::cos(S(0.03));
    in.gnss_velocity << v * std::cos(psi_true) + wind(0), v * std::sin(psi_true) + wind(1), S(0);
    (void)t.step(in, S(0.1), out);
  }
  // The priors (sd 0.1 about a 60 s memory that starts at no error) shrink both estimates
  // toward zero between turns; measured after 240 s: heading bias 20% and scale error 31%
  // below the truth. Bounds: within 40% of each error, and the wind within 0.5 m/s.
  CHECK(out.heading_bias == Approx(deg_to_rad(S(5))).epsilon(0.4));
  CHECK(out.airspeed_scale - S(1) == Approx(S(0.1)).epsilon(0.4));
  CHECK((out.wind - wind).template head<2>().norm() < S(0.5));
}

TEMPLATE_TEST_CASE("engineered form: tracks a wind turning 90 deg over 120 s, through north", "[wind][tracker]", float,
                   double) {
  using S = TestType;
  // 6 m/s blowing toward 315 deg, turning clockwise by 90 deg to 045 deg over 120 s: the
  // direction passes north (the wrap from -pi/4 to +pi/4 through 0, and from the estimate's
  // view through the +-pi boundary of atan2 it must not jump). Bound: within 1 m/s after 20 s.
  SpsaWindTracker<S> t;
  REQUIRE(t.set_params(typename SpsaWindTracker<S>::Params{}) == Status::ok);
  Flight<S> f;
  S worst = S(0);
  for (int k = 0; k < 1600; ++k) {
    const S tt = S(0.1) * S(k);
    const S dir = deg_to_rad(S(-45)) + deg_to_rad(S(90)) * clamp(tt / S(120), S(0), S(1));
    const Vector3<S> wind(S(6) * std::cos(dir), S(6) * std::sin(dir), S(0));
    TrackerOutput<S> out;
    (void)t.step(f.at(k, wind), S(0.1), out);
    if (tt > S(20)) {
      worst = std::max(worst, (out.wind - wind).template head<2>().norm());
      REQUIRE(std::abs(angle_diff(out.direction, dir)) < S(0.3));
    }
  }
  CHECK(worst < S(1));
}

TEMPLATE_TEST_CASE("tracker: bad input leaves the state unchanged", "[wind][tracker]", float, double) {
  using S = TestType;
  SpsaWindTracker<S> t;
  REQUIRE(t.set_params(typename SpsaWindTracker<S>::Params{}) == Status::ok);
  Flight<S> f;
  TrackerOutput<S> out;
  for (int k = 0; k < 100; ++k) (void)t.step(f.at(k, Vector3<S>(S(2), S(1), S(0))), S(0.1), out);
  const auto before = t.parameters();
  TrackerReadings<S> bad = f.at(100, Vector3<S>(S(2), S(1), S(0)));
  bad.gnss_velocity(0) = std::numeric_limits<S>::quiet_NaN();
  CHECK(t.step(bad, S(0.1), out) == Status::rejected_non_finite);
  CHECK(t.step(f.at(101, Vector3<S>::Zero()), S(0), out) == Status::rejected_bad_dt);
  CHECK(t.step(f.at(101, Vector3<S>::Zero()), S(-1), out) == Status::rejected_bad_dt);
  CHECK(t.step(f.at(101, Vector3<S>::Zero()), S(100), out) == Status::rejected_bad_dt);
  CHECK(t.parameters() == before);
  CHECK(t.warm_start(Vector3<S>(std::numeric_limits<S>::infinity(), S(0), S(0))) == Status::rejected_non_finite);
  CHECK(t.warm_start(Vector3<S>(S(100), S(0), S(0))) == Status::rejected_out_of_range);
  CHECK(t.parameters() == before);
  REQUIRE(t.warm_start(Vector3<S>(S(4), S(-1), S(0))) == Status::ok);
  CHECK(t.parameters()(0) == S(4));
  typename SpsaWindTracker<S>::Params p;
  p.paper.beta = S(0);
  CHECK(t.set_params(p) == Status::invalid_params);
}

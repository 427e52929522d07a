// TurnScaleEstimator: the airspeed scale from one turn's readings. Known answers on noise-free
// circles and arcs (the regression is exact when the window's wind is right), the
// observability rule (a straight line never closes a window, a 90 deg arc does not, 180 deg
// does), and the variance it states against a Gauss-Markov along-path error over frozen seeds.
#include <cmath>
#include <cstdint>

#include <catch2/catch.hpp>

#include "leeway/core/random.hpp"
#include "leeway/wind/turn_scale.hpp"
#include "leeway/wind/wind_ekf.hpp"

using namespace leeway;

namespace {

constexpr double kV = 18.0;     // true airspeed [m/s]
constexpr double kRate = 0.3;   // turn rate [rad/s]
constexpr double kDt = 0.1;     // [s]

// Feeds readings of an aircraft turning at `rate` from heading 0 in `wind`, the Pitot reading
// k_true x airspeed + error(i); the estimator regresses against (w0, k0). Returns the status of
// the last reading, with dk and var when a window closed (stops there).
template <class Error>
Status fly(TurnScaleEstimator<double>& est, double rate, int readings, const Vector2<double>& wind,
           const Vector2<double>& w0, double k_true, double k0, Error error, double& dk, double& var, int& closed_at) {
  closed_at = -1;
  Status st = Status::not_observable;
  for (int i = 0; i < readings; ++i) {
    const double t = i * kDt, h = rate * t;
    const Vector3<double> vg(kV * std::cos(h) + wind(0), kV * std::sin(h) + wind(1), 0.0);
    st = est.add(vg, k_true * kV + error(i), t, w0, k0, dk, var);
    if (st == Status::ok) {
      closed_at = i;
      return st;
    }
  }
  return st;
}

}  // namespace

TEST_CASE("TurnScaleEstimator: a noise-free turn with the right wind gives the scale exactly", "[wind][turn_scale]") {
  TurnScaleEstimator<double> est;
  const Vector2<double> wind(3.0, -4.0);
  double dk = 0, var = 0;
  int at = -1;
  // k0 = 1, true 1.07: r = (k - k0) n exactly, so dk = 0.07 to rounding.
  REQUIRE(fly(est, kRate, 400, wind, wind, 1.07, 1.0, [](int) { return 0.0; }, dk, var, at) == Status::ok);
  CHECK(dk == Approx(0.07).margin(1e-9));
  CHECK(var >= 0.0);
  // The window closed near 180 deg of heading: F = 5.3 on a 180 deg arc, 6 closes (a little less).
  const double turned = kRate * at * kDt;
  CHECK(turned > 0.8 * pi<double>);
  CHECK(turned < 1.05 * pi<double>);
  CHECK(est.window_readings() == 0);
}

TEST_CASE("TurnScaleEstimator: a wrong window wind moves the scale only to second order", "[wind][turn_scale]") {
  // w0 off by (1, -0.5) m/s: the linear model takes it as dw; what is left is the curvature
  // k |dw_perp|^2 / (2 n) of the airspeed, at most 1.07 x 1.25 / (2 x 18) = 0.037 m/s, i.e. a
  // scale error of at most 0.037 / 18 = 0.0021.
  TurnScaleEstimator<double> est;
  const Vector2<double> wind(3.0, -4.0), w0(4.0, -4.5);
  double dk = 0, var = 0;
  int at = -1;
  REQUIRE(fly(est, kRate, 400, wind, w0, 1.07, 1.07, [](int) { return 0.0; }, dk, var, at) == Status::ok);
  CHECK(std::abs(dk) < 0.0021);
}

TEST_CASE("TurnScaleEstimator: a straight line never closes a window; 90 deg does not, 180 deg does",
          "[wind][turn_scale]") {
  const Vector2<double> wind(3.0, -4.0);
  double dk = 0, var = 0;
  int at = -1;
  TurnScaleEstimator<double> straight;
  CHECK(fly(straight, 0.0, 3000, wind, wind, 1.05, 1.0, [](int) { return 0.0; }, dk, var, at) == Status::not_observable);
  // It restarts every straight_time (5 s = 50 readings): never more readings than that.
  CHECK(straight.window_readings() <= 51);
  // 90 deg at 0.3 rad/s: 52 readings, then straight for 20 s.
  TurnScaleEstimator<double> quarter;
  const int n90 = static_cast<int>(0.5 * pi<double> / (kRate * kDt));
  for (int i = 0; i < n90 + 200; ++i) {
    const double t = i * kDt, h = kRate * std::min(t, n90 * kDt);
    const Vector3<double> vg(kV * std::cos(h) + wind(0), kV * std::sin(h) + wind(1), 0.0);
    CHECK(quarter.add(vg, 1.05 * kV, t, wind, 1.0, dk, var) == Status::not_observable);
  }
  TurnScaleEstimator<double> half;
  CHECK(fly(half, kRate, 200, wind, wind, 1.05, 1.0, [](int) { return 0.0; }, dk, var, at) == Status::ok);
}

TEST_CASE("TurnScaleEstimator: the stated variance covers a Gauss-Markov along-path error (200 frozen seeds)",
          "[wind][turn_scale]") {
  // An along-path airspeed error correlated over T = 20 s (the default correlation time), sd
  // 1.5 m/s, plus 0.3 m/s of white noise: the scale error of each turn, divided by the stated
  // sd, must exceed 3 on at most 2.5 % of 200 seeds (a Gaussian's 0.27 %; the binomial 99.9 %
  // bound of 0.27 % over 200 is 4 seeds = 2 %, one more for the bound being an envelope).
  const Vector2<double> wind(2.0, 1.0);
  int beyond = 0, closed = 0;
  double z2 = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    Pcg32 g(seed);
    const double a = std::exp(-kDt / 20.0);
    double x = normal(g, 0.0, 1.0);
    double error[600];
    for (double& e : error) {
      x = a * x + std::sqrt(1 - a * a) * normal(g, 0.0, 1.0);
      e = 1.5 * x + normal(g, 0.0, 0.3);
    }
    TurnScaleEstimator<double> est;
    double dk = 0, var = 0;
    int at = -1;
    if (fly(est, kRate, 600, wind, wind, 1.05, 1.0, [&](int i) { return error[i]; }, dk, var, at) != Status::ok) continue;
    ++closed;
    const double z = (dk - 0.05) / std::sqrt(var);
    z2 += z * z;
    if (std::abs(z) > 3) ++beyond;
  }
  INFO("closed " << closed << ", beyond 3 sigma " << beyond << ", RMS z " << std::sqrt(z2 / closed));
  CHECK(closed == 200);
  CHECK(beyond <= 5);
  // Not overly pessimistic either: the RMS of z is between 0.4 and 1.2 (the bound on the
  // correlated part is within 1.7x of the variance it bounds, turn_scale.hpp).
  CHECK(std::sqrt(z2 / closed) > 0.4);
  CHECK(std::sqrt(z2 / closed) < 1.2);
}

TEST_CASE("TurnScaleEstimator and WindEkf: invalid turn parameters are rejected, nothing changed",
          "[wind][turn_scale]") {
  TurnScaleEstimator<double> est;
  TurnScaleEstimator<double>::Params bad;
  bad.diversity = 0.5;  // below a full circle's 1: never reachable
  CHECK(est.set_params(bad) == Status::invalid_params);
  CHECK(est.params().diversity == 6.0);
  bad = {};
  bad.window_max = bad.straight_time;
  CHECK(est.set_params(bad) == Status::invalid_params);
  WindEkf<double>::Params p;
  p.turns.correlation_time = std::nan("");
  WindEkf<double> f;
  CHECK(f.set_params(p) == Status::invalid_params);
  CHECK(f.params().learn_scale_in_turns);
  CHECK_FALSE(WindEkf<double>::Params::px4_v114().learn_scale_in_turns);
}

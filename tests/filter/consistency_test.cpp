// Filter consistency by Monte Carlo (Bar-Shalom, Li, Kirubarajan 2001, 5.4): with the truth
// drawn from the filter's own model, the run-averaged NEES e^T P^-1 e and NIS at step k are
// (1/N) chi-square with N Nx (N Nz) degrees of freedom. Frozen seeds 1000..1099 (N = 100 runs),
// 300 steps. Pass: the per-step averages lie inside their two-sided 95% bands on >= 88% of
// the steps (95% expected; the steps are correlated through the shared past, so the count
// varies more than a binomial(300, 0.95) would, whose 3-sigma low end is 91.2%: 88% is the
// criterion set for these tests) and the averages over all steps and runs lie within 10% of Nx and Nz.
// Scenarios: a 1-D constant-velocity target (position measured), and the wind-estimator shape
// (wind N, wind E, airspeed scale k; z = k |v_ground - w|) on an aircraft orbiting at 18 m/s
// with a 20 s period (30 deg bank), so that wind and scale are observable. EKF and UKF, float
// and double.
#include <cmath>
#include <cstdint>

#include <catch2/catch.hpp>

#include "leeway/core/random.hpp"
#include "leeway/core/velocity_triangle.hpp"
#include "leeway/filter.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

namespace {

constexpr int kRuns = 100;
constexpr int kSteps = 300;
constexpr std::uint64_t kFirstSeed = 1000u;

/// Wilson-Hilferty approximation of the chi-square quantile with k degrees of freedom at
/// the standard normal quantile zq (error below 0.1% for k >= 100).
double chi2_quantile_wh(double k, double zq) {
  const double a = 2.0 / (9.0 * k);
  const double c = 1.0 - a + zq * std::sqrt(a);
  return k * c * c * c;
}

struct Band {
  double lo, hi;
};
/// Two-sided 95% band of the mean of N chi-square(dof) values.
Band band(int dof) {
  const double k = static_cast<double>(kRuns * dof);
  return {chi2_quantile_wh(k, -1.959964) / kRuns, chi2_quantile_wh(k, 1.959964) / kRuns};
}

template <class S>
struct ConstantVelocity {
  S q{S(0.2)};
  Vector<S, 2> propagate(const Vector<S, 2>& x, S dt) const { return Vector<S, 2>(x(0) + dt * x(1), x(1)); }
  Eigen::Matrix<S, 2, 2> jacobian(const Vector<S, 2>&, S dt) const {
    Eigen::Matrix<S, 2, 2> f;
    f << S(1), dt, S(0), S(1);
    return f;
  }
  Eigen::Matrix<S, 2, 2> noise(const Vector<S, 2>&, S dt) const {
    Eigen::Matrix<S, 2, 2> qm;
    qm << dt * dt * dt / S(3), dt * dt / S(2), dt * dt / S(2), dt;
    return q * qm;
  }
};

template <class S>
struct PositionMeasurement {
  static constexpr int size = 1;
  S r{S(0.25)};
  Vector<S, 1> measure(const Vector<S, 2>& x) const { return Vector<S, 1>(x(0)); }
  Eigen::Matrix<S, 1, 2> jacobian(const Vector<S, 2>&) const { return Eigen::Matrix<S, 1, 2>(S(1), S(0)); }
  Eigen::Matrix<S, 1, 1> noise() const { return Eigen::Matrix<S, 1, 1>::Constant(r); }
};

/// Airspeed of the wind-estimator state (wind N, wind E, scale k) at ground velocity vg:
/// z = k |vg - w|; dz/dw = -k (vg - w)^T / |vg - w|, dz/dk = |vg - w|.
template <class S>
struct AirspeedMeasurement {
  static constexpr int size = 1;
  Vector2<S> ground_velocity = Vector2<S>::Zero();
  S r{S(0.25)};
  Vector<S, 1> measure(const Vector<S, 3>& x, Eigen::Matrix<S, 1, 3>& h) const {
    const Vector2<S> a = ground_velocity - x.template head<2>();
    const S n = a.norm();
    h << -x(2) * a(0) / n, -x(2) * a(1) / n, n;
    return Vector<S, 1>(x(2) * n);
  }
  Vector<S, 1> measure(const Vector<S, 3>& x) const {
    return Vector<S, 1>(x(2) * (ground_velocity - x.template head<2>()).norm());
  }
  Eigen::Matrix<S, 1, 3> jacobian(const Vector<S, 3>& x) const {
    Eigen::Matrix<S, 1, 3> h;
    (void)measure(x, h);
    return h;
  }
  Eigen::Matrix<S, 1, 1> noise() const { return Eigen::Matrix<S, 1, 1>::Constant(r); }
};

/// A draw from N(0, C) with C = L L^T.
template <class S, int N, class G>
Vector<S, N> draw(G& g, const Eigen::Matrix<S, N, N>& c) {
  Eigen::Matrix<S, N, N> l = Eigen::Matrix<S, N, N>::Zero();
  // Semi-definite blocks (a zero process-noise entry) factor with a tiny jitter.
  if (cholesky<S, N>(c, l) != Status::ok) {
    const Eigen::Matrix<S, N, N> cj = c + Eigen::Matrix<S, N, N>::Identity() * S(1e-12f);
    REQUIRE(cholesky<S, N>(cj, l) == Status::ok);
  }
  Vector<S, N> n;
  for (int i = 0; i < N; ++i) n(i) = normal<S>(g);
  return l * n;
}

/// e^T P^-1 e with the closed-form inverse.
template <class S, int N>
double nees_of(const Vector<S, N>& e, const Eigen::Matrix<S, N, N>& p) {
  Eigen::Matrix<S, N, N> pinv = Eigen::Matrix<S, N, N>::Zero();
  REQUIRE(invert<S, N>(p, pinv) == Status::ok);
  return static_cast<double>(e.dot(pinv * e));
}

struct Stats {
  double nees_in = 0, nis_in = 0;       // fraction of steps inside the band
  double nees_mean = 0, nis_mean = 0;   // over all steps and runs
};

template <int Nx>
Stats summarize(const double (&nees)[kSteps], const double (&nis)[kSteps]) {
  const Band bx = band(Nx), bz = band(1);
  Stats s;
  int in_x = 0, in_z = 0;
  for (int k = 0; k < kSteps; ++k) {
    const double ax = nees[k] / kRuns, az = nis[k] / kRuns;
    if (ax >= bx.lo && ax <= bx.hi) ++in_x;
    if (az >= bz.lo && az <= bz.hi) ++in_z;
    s.nees_mean += ax / kSteps;
    s.nis_mean += az / kSteps;
  }
  s.nees_in = static_cast<double>(in_x) / kSteps;
  s.nis_in = static_cast<double>(in_z) / kSteps;
  return s;
}

template <class S, class Filter>
Stats run_constant_velocity() {
  const S dt = S(0.1);
  const ConstantVelocity<S> cv{S(0.2)};
  const PositionMeasurement<S> pos{S(0.25)};
  Eigen::Matrix<S, 2, 2> p0;
  p0 << S(4), S(0), S(0), S(1);
  double nees[kSteps] = {}, nis[kSteps] = {};
  for (int run = 0; run < kRuns; ++run) {
    Pcg32 g(kFirstSeed + static_cast<std::uint64_t>(run));
    const Vector<S, 2> x0(S(0), S(1));
    Vector<S, 2> truth = x0 + draw<S, 2>(g, p0);
    Filter f;
    REQUIRE(f.init(x0, p0) == Status::ok);
    for (int k = 0; k < kSteps; ++k) {
      truth = cv.propagate(truth, dt) + draw<S, 2>(g, cv.noise(truth, dt));
      const S z = truth(0) + normal(g, S(0), std::sqrt(pos.r));
      REQUIRE_NO_ALLOCATION({
        REQUIRE(f.predict(cv, dt) == Status::ok);
        REQUIRE(f.update(pos, z) == Status::ok);
      });
      const Vector<S, 2> e = truth - f.state();
      nees[k] += nees_of<S>(e, f.covariance());
      nis[k] += static_cast<double>(f.nis());
    }
  }
  return summarize<2>(nees, nis);
}

template <class S, class Filter>
Stats run_wind_model() {
  const S dt = S(0.1);
  const S airspeed = S(18);
  const S turn_rate = two_pi<S> / S(20);  // 20 s orbit
  RandomWalk<S, 3> rw;
  rw.density = Vector<S, 3>(S(0.01), S(0.01), S(1e-5f));
  AirspeedMeasurement<S> meas;
  meas.r = S(0.25);
  Eigen::Matrix<S, 3, 3> p0 = Eigen::Matrix<S, 3, 3>::Zero();
  p0.diagonal() << S(1), S(1), S(0.03) * S(0.03);
  double nees[kSteps] = {}, nis[kSteps] = {};
  for (int run = 0; run < kRuns; ++run) {
    Pcg32 g(kFirstSeed + static_cast<std::uint64_t>(run));
    const S heading0 = uniform(g, -pi<S>, pi<S>);
    const Vector<S, 3> x0(S(3), S(-4), S(1));
    Vector<S, 3> truth = x0 + draw<S, 3>(g, p0);
    Filter f;
    REQUIRE(f.init(x0, p0) == Status::ok);
    for (int k = 0; k < kSteps; ++k) {
      truth += draw<S, 3>(g, rw.noise(truth, dt));
      const S heading = heading0 + turn_rate * dt * S(k + 1);
      meas.ground_velocity = ground_velocity(heading, airspeed, Vector2<S>(truth.template head<2>()));
      const S z = truth(2) * airspeed + normal(g, S(0), std::sqrt(meas.r));
      REQUIRE_NO_ALLOCATION({
        REQUIRE(f.predict(rw, dt) == Status::ok);
        REQUIRE(f.update(meas, z) == Status::ok);
      });
      const Vector<S, 3> e = truth - f.state();
      nees[k] += nees_of<S>(e, f.covariance());
      nis[k] += static_cast<double>(f.nis());
    }
  }
  return summarize<3>(nees, nis);
}

void check_stats(const Stats& s, int nx, const char* what) {
  INFO(what << ": NEES in band on " << 100.0 * s.nees_in << "% of steps, mean " << s.nees_mean << " (Nx = " << nx
            << "); NIS in band on " << 100.0 * s.nis_in << "%, mean " << s.nis_mean << " (Nz = 1)");
  CHECK(s.nees_in >= 0.88);
  CHECK(s.nis_in >= 0.88);
  CHECK(std::abs(s.nees_mean - nx) <= 0.1 * nx);
  CHECK(std::abs(s.nis_mean - 1.0) <= 0.1);
  WARN(what << ": NEES " << 100.0 * s.nees_in << "% in band, mean " << s.nees_mean << "; NIS " << 100.0 * s.nis_in
            << "% in band, mean " << s.nis_mean);
}

}  // namespace

TEST_CASE("chi-square bands of the run averages", "[filter][consistency]") {
  // The chi-square tables give [2.54, 3.50] for 3 states and [1.63, 2.41] for 2 measurements, N = 100.
  CHECK(band(3).lo == Approx(2.54).margin(0.005));
  CHECK(band(3).hi == Approx(3.50).margin(0.005));
  CHECK(band(2).lo == Approx(1.63).margin(0.005));
  CHECK(band(2).hi == Approx(2.41).margin(0.005));
}

TEMPLATE_TEST_CASE("Monte Carlo consistency: constant-velocity target", "[filter][consistency]", float, double) {
  using S = TestType;
  check_stats(run_constant_velocity<S, Ekf<S, 2>>(), 2, "CV EKF");
  check_stats(run_constant_velocity<S, Ukf<S, 2>>(), 2, "CV UKF");
}

TEMPLATE_TEST_CASE("Monte Carlo consistency: wind-estimator airspeed model", "[filter][consistency]", float, double) {
  using S = TestType;
  check_stats(run_wind_model<S, Ekf<S, 3>>(), 3, "wind EKF");
  check_stats(run_wind_model<S, Ukf<S, 3>>(), 3, "wind UKF");
}

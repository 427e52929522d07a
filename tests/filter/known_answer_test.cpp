// Kalman filters against answers derived by hand, the EKF and UKF against the linear KF on
// linear models, the rejection paths (state unchanged bit for bit), gating of a 20-sigma
// outlier, and the variance bounds.
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "leeway/core/random.hpp"
#include "leeway/filter.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

namespace {

/// Constant velocity in 1-D: state (position, velocity), F = [[1, dt], [0, 1]],
/// Q = q [[dt^3/3, dt^2/2], [dt^2/2, dt]] (white-noise acceleration of density q).
template <class S>
struct ConstantVelocity {
  S q{S(0)};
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

/// Position measurement of the constant-velocity state.
template <class S>
struct PositionMeasurement {
  static constexpr int size = 1;
  S r{S(1)};
  Vector<S, 1> measure(const Vector<S, 2>& x) const { return Vector<S, 1>(x(0)); }
  Eigen::Matrix<S, 1, 2> jacobian(const Vector<S, 2>&) const { return Eigen::Matrix<S, 1, 2>(S(1), S(0)); }
  Eigen::Matrix<S, 1, 1> noise() const { return Eigen::Matrix<S, 1, 1>::Constant(r); }
};

/// Position and velocity measured, R = I.
template <class S>
struct FullStateMeasurement {
  static constexpr int size = 2;
  Vector<S, 2> measure(const Vector<S, 2>& x) const { return x; }
  Eigen::Matrix<S, 2, 2> jacobian(const Vector<S, 2>&) const { return Eigen::Matrix<S, 2, 2>::Identity(); }
  Eigen::Matrix<S, 2, 2> noise() const { return Eigen::Matrix<S, 2, 2>::Identity(); }
};

template <class S>
S tol() {
  return std::is_same_v<S, float> ? S(2e-6f) : S(1e-14);
}

}  // namespace

TEMPLATE_TEST_CASE("1-D random walk: known answer", "[filter][known]", float, double) {
  using S = TestType;
  // x0 = 0, P0 = 1, Q = 1, R = 1. Predict: P = 2. Update with z = 3: S = 3, K = 2/3,
  // x = 2, P = (1 - 2/3)^2 2 + (2/3)^2 1 = 2/3, NIS = 9/3 = 3.
  KalmanFilter<S, 1, 1> kf;
  typename KalmanFilter<S, 1, 1>::Model m;
  m.q(0, 0) = S(1);
  m.h(0, 0) = S(1);
  m.r(0, 0) = S(1);
  REQUIRE(kf.set_model(m) == Status::ok);
  REQUIRE(kf.init(Vector<S, 1>::Zero(), Eigen::Matrix<S, 1, 1>::Identity()) == Status::ok);
  REQUIRE_NO_ALLOCATION({
    REQUIRE(kf.predict() == Status::ok);
    REQUIRE(kf.update(Vector<S, 1>::Constant(S(3))) == Status::ok);
  });
  CHECK(kf.state()(0) == Approx(2.0).epsilon(tol<S>()));
  CHECK(kf.covariance()(0, 0) == Approx(2.0 / 3.0).epsilon(tol<S>()));
  CHECK(kf.nis() == Approx(3.0).epsilon(tol<S>()));
  CHECK(kf.last_innovation().residual(0) == Approx(3.0));
  CHECK(kf.last_innovation().covariance(0, 0) == Approx(3.0));
  CHECK(kf.last_innovation().size == 1);
  // Second cycle, z = 0: P = 2/3 + 1 = 5/3, S = 8/3, K = 5/8, x = 2 - 5/8 * 2 = 3/4,
  // P = (3/8) (5/3) = 5/8.
  REQUIRE(kf.predict() == Status::ok);
  REQUIRE(kf.update(Vector<S, 1>::Zero()) == Status::ok);
  CHECK(kf.state()(0) == Approx(0.75).epsilon(tol<S>()));
  CHECK(kf.covariance()(0, 0) == Approx(0.625).epsilon(tol<S>()));
}

TEMPLATE_TEST_CASE("2-D constant velocity: known answer, scalar and vector measurement", "[filter][known]", float,
                   double) {
  using S = TestType;
  // x0 = (0, 1), P0 = I, dt = 1, Q = 0. Predict: x = (1, 1), P = F F^T = [[2, 1], [1, 1]].
  // Position z = 4, R = 1: y = 3, S = 3, K = (2/3, 1/3), x = (3, 2),
  // P = P - K S K^T = [[2/3, 1/3], [1/3, 2/3]], NIS = 3.
  Ekf<S, 2> ekf;
  REQUIRE(ekf.init(Vector<S, 2>(S(0), S(1)), Eigen::Matrix<S, 2, 2>::Identity()) == Status::ok);
  const ConstantVelocity<S> cv{S(0)};
  const PositionMeasurement<S> pos{S(1)};
  REQUIRE_NO_ALLOCATION({
    REQUIRE(ekf.predict(cv, S(1)) == Status::ok);
    REQUIRE(ekf.update(pos, S(4)) == Status::ok);
  });
  CHECK(ekf.state()(0) == Approx(3.0).epsilon(tol<S>()));
  CHECK(ekf.state()(1) == Approx(2.0).epsilon(tol<S>()));
  CHECK(ekf.covariance()(0, 0) == Approx(2.0 / 3.0).epsilon(tol<S>()));
  CHECK(ekf.covariance()(0, 1) == Approx(1.0 / 3.0).epsilon(tol<S>()));
  CHECK(ekf.covariance()(1, 0) == ekf.covariance()(0, 1));
  CHECK(ekf.covariance()(1, 1) == Approx(2.0 / 3.0).epsilon(tol<S>()));
  CHECK(ekf.nis() == Approx(3.0).epsilon(tol<S>()));

  // The same prior with both components measured, z = (4, 2), R = I:
  // S = [[3, 1], [1, 2]], S^-1 = [[2, -1], [-1, 3]] / 5, K = P S^-1 = [[3, 1], [1, 2]] / 5,
  // y = (3, 1): x = (1, 1) + K y = (3, 2); P = (I - K) P = [[3, 1], [1, 2]] / 5; NIS = 3.
  Ekf<S, 2> e2;
  REQUIRE(e2.init(Vector<S, 2>(S(0), S(1)), Eigen::Matrix<S, 2, 2>::Identity()) == Status::ok);
  REQUIRE_NO_ALLOCATION({
    REQUIRE(e2.predict(cv, S(1)) == Status::ok);
    REQUIRE(e2.update(FullStateMeasurement<S>{}, Vector<S, 2>(S(4), S(2))) == Status::ok);
  });
  CHECK(e2.state()(0) == Approx(3.0).epsilon(tol<S>()));
  CHECK(e2.state()(1) == Approx(2.0).epsilon(tol<S>()));
  CHECK(e2.covariance()(0, 0) == Approx(0.6).epsilon(tol<S>()));
  CHECK(e2.covariance()(0, 1) == Approx(0.2).epsilon(tol<S>()));
  CHECK(e2.covariance()(1, 1) == Approx(0.4).epsilon(tol<S>()));
  CHECK(e2.nis() == Approx(3.0).epsilon(tol<S>()));
  CHECK(e2.last_innovation().size == 2);
  CHECK(e2.last_innovation().covariance(0, 1) == Approx(1.0));
}

TEMPLATE_TEST_CASE("EKF on a linear model equals the KF to rounding; UKF equals it within 1e-5 / 1e-12",
                   "[filter][known]", float, double) {
  using S = TestType;
  const S dt = S(0.1);
  const S q = S(0.5);
  using Kf = KalmanFilter<S, 2, 1>;
  Kf kf;
  typename Kf::Model m;
  m.f = ConstantVelocity<S>{q}.jacobian(Vector<S, 2>::Zero(), dt);
  m.q = ConstantVelocity<S>{q}.noise(Vector<S, 2>::Zero(), dt);
  m.h << S(1), S(0);
  m.r(0, 0) = S(0.25);
  REQUIRE(kf.set_model(m) == Status::ok);
  Ekf<S, 2> ekf;
  Ukf<S, 2> ukf;
  const Vector<S, 2> x0(S(1), S(-2));
  Eigen::Matrix<S, 2, 2> p0;
  p0 << S(4), S(0.5), S(0.5), S(1);
  REQUIRE(kf.init(x0, p0) == Status::ok);
  REQUIRE(ekf.init(x0, p0) == Status::ok);
  REQUIRE(ukf.init(x0, p0) == Status::ok);
  const ConstantVelocity<S> cv{q};
  const PositionMeasurement<S> pos{S(0.25)};
  Pcg32 g(3u);
  // The UKF reproduces the linear KF in exact arithmetic (the unscented transform is exact
  // for linear maps); what remains is rounding in the sigma-point sums: stated tolerance
  // 1e-5 (float) / 1e-12 (double) relative to the state and covariance scale.
  const double ukf_tol = std::is_same_v<S, float> ? 1e-5 : 1e-12;
  double worst_ekf = 0.0, worst_ukf = 0.0;
  for (int k = 0; k < 200; ++k) {
    const S z = S(k) * S(0.1) + normal(g, S(0), S(0.5));
    REQUIRE_NO_ALLOCATION({
      REQUIRE(kf.predict() == Status::ok);
      REQUIRE(ekf.predict(cv, dt) == Status::ok);
      REQUIRE(ukf.predict(cv, dt) == Status::ok);
      REQUIRE(kf.update(Vector<S, 1>::Constant(z)) == Status::ok);
      REQUIRE(ekf.update(pos, z) == Status::ok);
      REQUIRE(ukf.update(pos, z) == Status::ok);
    });
    const double scale = 1.0 + static_cast<double>(kf.state().cwiseAbs().maxCoeff());
    worst_ekf = std::max(worst_ekf, static_cast<double>((ekf.state() - kf.state()).cwiseAbs().maxCoeff()) / scale);
    worst_ekf = std::max(worst_ekf, static_cast<double>((ekf.covariance() - kf.covariance()).cwiseAbs().maxCoeff()));
    worst_ukf = std::max(worst_ukf, static_cast<double>((ukf.state() - kf.state()).cwiseAbs().maxCoeff()) / scale);
    worst_ukf = std::max(worst_ukf, static_cast<double>((ukf.covariance() - kf.covariance()).cwiseAbs().maxCoeff()) /
                                        static_cast<double>(kf.covariance().cwiseAbs().maxCoeff()));
  }
  // EKF and KF run the same arithmetic (shared Joseph update): equal to the last bit.
  CHECK(worst_ekf == 0.0);
  CHECK(worst_ukf < ukf_tol);
  CHECK(ukf.nis() == Approx(kf.nis()).epsilon(ukf_tol * 10));
}

TEMPLATE_TEST_CASE("a 20-sigma outlier is gated, the following good measurements are accepted", "[filter][gating]",
                   float, double) {
  using S = TestType;
  Ekf<S, 2> ekf;
  REQUIRE(ekf.init(Vector<S, 2>(S(0), S(1)), Eigen::Matrix<S, 2, 2>::Identity()) == Status::ok);
  const ConstantVelocity<S> cv{S(0.1)};
  const PositionMeasurement<S> pos{S(0.04)};
  const Gate<S> gate = Gate<S>::chi_square(Confidence::p999);  // NIS <= 10.83, 3.3 sigma
  Pcg32 g(9u);
  S truth = S(0);
  for (int k = 0; k < 50; ++k) {
    truth += S(0.1);
    REQUIRE(ekf.predict(cv, S(0.1)) == Status::ok);
    REQUIRE(ekf.update(pos, truth + normal(g, S(0), S(0.2)), gate) == Status::ok);
  }
  REQUIRE(ekf.predict(cv, S(0.1)) == Status::ok);
  truth += S(0.1);
  const Vector<S, 2> x_before = ekf.state();
  const Eigen::Matrix<S, 2, 2> p_before = ekf.covariance();
  const S s = ekf.covariance()(0, 0) + S(0.04);
  const S outlier = ekf.state()(0) + S(20) * std::sqrt(s);
  Status st = Status::ok;
  REQUIRE_NO_ALLOCATION({ st = ekf.update(pos, outlier, gate); });
  CHECK(st == Status::rejected_gated);
  CHECK(ekf.state() == x_before);
  CHECK(ekf.covariance() == p_before);
  CHECK(ekf.nis() == Approx(400.0).epsilon(1e-4));
  CHECK(ekf.last_innovation().status == Status::rejected_gated);
  // The next good measurements (within 1 sigma of the truth) are accepted.
  for (int k = 0; k < 10; ++k) {
    CHECK(ekf.update(pos, truth + S(0.1), gate) == Status::ok);
    truth += S(0.1);
    REQUIRE(ekf.predict(cv, S(0.1)) == Status::ok);
  }
  // A sigma gate on the same outlier, and on the UKF.
  Ukf<S, 2> ukf;
  REQUIRE(ukf.init(ekf.state(), ekf.covariance()) == Status::ok);
  const S far = ukf.state()(0) + S(20) * std::sqrt(ukf.covariance()(0, 0) + S(0.04));
  CHECK(ukf.update(pos, far, Gate<S>::sigma(S(5))) == Status::rejected_gated);
  CHECK(ukf.state() == ekf.state());
  CHECK(ukf.update(pos, ukf.state()(0) + S(0.1), Gate<S>::sigma(S(5))) == Status::ok);
}

TEMPLATE_TEST_CASE("Gate::checked_threshold is threshold() for a valid gate and NaN for an invalid one",
                   "[filter][gating]", float, double) {
  using S = TestType;
  const S inf = std::numeric_limits<S>::infinity();
  const S nan = std::numeric_limits<S>::quiet_NaN();
  using Kind = typename Gate<S>::Kind;
  const Gate<S> cases[] = {Gate<S>::none(),
                           Gate<S>::sigma(S(3)),
                           Gate<S>::sigma(S(1e-20f)),
                           Gate<S>::chi_square(Confidence::p90),
                           Gate<S>::chi_square(Confidence::p999),
                           Gate<S>::sigma(S(0)),
                           Gate<S>::sigma(S(-1)),
                           Gate<S>::sigma(inf),
                           Gate<S>::sigma(nan),
                           Gate<S>{Kind::chi_square, Confidence::count_, S(3)},
                           Gate<S>{static_cast<Kind>(7), Confidence::p99, S(3)}};
  int valid = 0;
  for (const Gate<S>& g : cases) {
    for (int dof = 1; dof <= 4; ++dof) {
      const S t = g.checked_threshold(dof);
      if (g.valid()) {
        CHECK(t == g.threshold(dof));  // never NaN: the table and k^2 with 0 < k < inf
      } else {
        CHECK(std::isnan(t));
      }
    }
    valid += g.valid() ? 1 : 0;
  }
  CHECK(valid == 5);
  CHECK(Gate<S>::sigma(S(3)).checked_threshold(1) == S(9));
  CHECK(Gate<S>::none().checked_threshold(2) == inf);
}

TEMPLATE_TEST_CASE("Ekf::test_gate answers what update() answers", "[filter][gating]", float,
                   double) {
  using S = TestType;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const Gate<S> gates[] = {Gate<S>::none(), Gate<S>::sigma(S(1)), Gate<S>::sigma(S(3)),
                           Gate<S>::chi_square(Confidence::p99), Gate<S>::sigma(S(0))};
  Ekf<S, 2> uninitialized;
  CHECK(uninitialized.test_gate(PositionMeasurement<S>{}, S(1), gates[1]) == Status::not_initialized);
  Pcg32 g(21u);
  int counts[3] = {0, 0, 0};  // ok, rejected_gated, other
  for (int trial = 0; trial < 400; ++trial) {
    Ekf<S, 2> f;
    const S sd = uniform(g, S(0.1), S(3));
    Eigen::Matrix<S, 2, 2> p0;
    p0 << sd * sd, S(0.3) * sd, S(0.3) * sd, S(1);
    REQUIRE(f.init(Vector<S, 2>(uniform(g, S(-5), S(5)), S(1)), p0) == Status::ok);
    const PositionMeasurement<S> m{trial % 50 == 0 ? S(-10) : uniform(g, S(0.01), S(2))};  // R < 0: S can be <= 0
    const S z = trial % 37 == 0 ? nan : f.state()(0) + normal(g, S(0), S(3));
    const Gate<S>& gate = gates[trial % 5];
    Status verdict = Status::ok;
    REQUIRE_NO_ALLOCATION({ verdict = f.test_gate(m, z, gate); });  // const: nothing can change
    Ekf<S, 2> copy = f;
    CHECK(verdict == copy.update(m, z, gate));
    ++counts[verdict == Status::ok ? 0 : verdict == Status::rejected_gated ? 1 : 2];
  }
  // Every branch was taken: accepted, gated, and the other rejections.
  CHECK(counts[0] > 50);
  CHECK(counts[1] > 50);
  CHECK(counts[2] > 50);
}

TEMPLATE_TEST_CASE("the random-walk prediction (x unchanged, diagonal in place) equals F P F^T + Q bit for bit",
                   "[filter][models]", float, double) {
  using S = TestType;
  // The same random walk through the general path: a process model without the traits.
  RandomWalk<S, 3> rw;
  rw.density = Vector<S, 3>(S(0.3), S(0.01), S(2));
  auto general = process_model([&](const Vector<S, 3>& x, S dt) { return rw.propagate(x, dt); },
                               [&](const Vector<S, 3>& x, S dt) { return rw.jacobian(x, dt); },
                               [&](const Vector<S, 3>& x, S dt) { return rw.noise(x, dt); });
  typename Ekf<S, 3>::Params prm;
  prm.bounds.variance_max = Vector<S, 3>(S(25), S(25), S(4));  // the third state hits its cap
  prm.bounds.variance_min = Vector<S, 3>(S(0), S(1e-3f), S(0));
  Ekf<S, 3> a, b;
  REQUIRE(a.set_params(prm) == Status::ok);
  REQUIRE(b.set_params(prm) == Status::ok);
  Eigen::Matrix<S, 3, 3> p0;
  p0 << S(2), S(0.5), S(-0.3), S(0.5), S(1), S(0.2), S(-0.3), S(0.2), S(1.5);
  const Vector<S, 3> x0(S(1), S(-2), S(0.5));
  REQUIRE(a.init(x0, p0) == Status::ok);
  REQUIRE(b.init(x0, p0) == Status::ok);
  for (int k = 0; k < 40; ++k) {
    const S dt = S(0.05) * S(1 + k % 3);
    REQUIRE_NO_ALLOCATION({ REQUIRE(a.predict(rw, dt) == Status::ok); });
    REQUIRE(b.predict(general, dt) == Status::ok);
    REQUIRE(a.state() == b.state());
    REQUIRE(a.covariance() == b.covariance());
  }
  CHECK(a.state() == x0);
  CHECK(a.covariance()(2, 2) == S(4));  // capped on the way
  // A non-finite noise is rejected by both, nothing changed.
  RandomWalk<S, 3> bad = rw;
  bad.density(1) = std::numeric_limits<S>::infinity();
  const Eigen::Matrix<S, 3, 3> p_before = a.covariance();
  CHECK(a.predict(bad, S(0.1)) == Status::rejected_non_finite);
  CHECK(a.covariance() == p_before);
  CHECK(a.state() == x0);
}

TEMPLATE_TEST_CASE("rejections leave the state unchanged bit for bit", "[filter][robust]", float, double) {
  using S = TestType;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const S inf = std::numeric_limits<S>::infinity();
  const ConstantVelocity<S> cv{S(0.1)};
  const PositionMeasurement<S> pos{S(1)};

  Ekf<S, 2> ekf;
  CHECK(ekf.predict(cv, S(0.1)) == Status::not_initialized);
  CHECK(ekf.update(pos, S(1)) == Status::not_initialized);
  Eigen::Matrix<S, 2, 2> bad;
  bad << S(1), S(2), S(2), S(1);  // |P01| > sqrt(P00 P11)
  CHECK(ekf.init(Vector<S, 2>::Zero(), bad) == Status::rejected_out_of_range);
  CHECK(ekf.init(Vector<S, 2>(nan, S(0)), Eigen::Matrix<S, 2, 2>::Identity()) == Status::rejected_non_finite);
  CHECK_FALSE(ekf.initialized());
  REQUIRE(ekf.init(Vector<S, 2>(S(1), S(2)), Eigen::Matrix<S, 2, 2>::Identity()) == Status::ok);
  const Vector<S, 2> x = ekf.state();
  const Eigen::Matrix<S, 2, 2> p = ekf.covariance();
  auto unchanged = [&](const auto& f) { return f.state() == x && f.covariance() == p; };

  REQUIRE_NO_ALLOCATION({
    CHECK(ekf.predict(cv, S(0)) == Status::rejected_bad_dt);
    CHECK(ekf.predict(cv, S(-0.1)) == Status::rejected_bad_dt);
    CHECK(ekf.predict(cv, S(1.5)) == Status::rejected_bad_dt);  // above dt_max = 1 s
    CHECK(ekf.predict(cv, nan) == Status::rejected_non_finite);
    CHECK(ekf.predict(cv, inf) == Status::rejected_non_finite);
    CHECK(ekf.update(pos, nan) == Status::rejected_non_finite);
    CHECK(ekf.update(pos, -inf) == Status::rejected_non_finite);
    CHECK(ekf.update(PositionMeasurement<S>{nan}, S(1)) == Status::rejected_non_finite);
    CHECK(ekf.update(PositionMeasurement<S>{S(-5)}, S(1)) == Status::numerically_singular);  // S = 1 - 5 < 0
  });
  CHECK(unchanged(ekf));
  // A process model that blows up is rejected as well.
  auto blow_up = process_model(
      [](const Vector<S, 2>& v, S) { return (v * std::numeric_limits<S>::max() * S(4)).eval(); },
      [](const Vector<S, 2>&, S) { return Eigen::Matrix<S, 2, 2>::Identity().eval(); },
      [](const Vector<S, 2>&, S) { return Eigen::Matrix<S, 2, 2>::Zero().eval(); });
  CHECK(ekf.predict(blow_up, S(1)) == Status::rejected_non_finite);
  CHECK(unchanged(ekf));
  // A singular 2x2 innovation covariance: both components the same measurement, R = 0.
  auto twice = measurement_model<2>(
      [](const Vector<S, 2>& v) { return Vector<S, 2>(v(0), v(0)); },
      [](const Vector<S, 2>&) {
        Eigen::Matrix<S, 2, 2> h;
        h << S(1), S(0), S(1), S(0);
        return h;
      },
      [] { return Eigen::Matrix<S, 2, 2>::Zero().eval(); });
  CHECK(ekf.update(twice, Vector<S, 2>(S(1), S(1))) == Status::numerically_singular);
  CHECK(unchanged(ekf));
  // Invalid parameters are refused and the old ones kept.
  typename Ekf<S, 2>::Params bad_params;
  bad_params.dt_max = S(-1);
  CHECK(ekf.set_params(bad_params) == Status::invalid_params);
  CHECK(ekf.params().dt_max == S(1));

  // UKF: the same rejections, plus a covariance that has no Cholesky factor.
  Ukf<S, 2> ukf;
  REQUIRE(ukf.init(x, p) == Status::ok);
  CHECK(ukf.predict(cv, S(0)) == Status::rejected_bad_dt);
  CHECK(ukf.predict(cv, nan) == Status::rejected_non_finite);
  CHECK(ukf.update(pos, nan) == Status::rejected_non_finite);
  CHECK(ukf.update(PositionMeasurement<S>{S(-5)}, S(1)) == Status::numerically_singular);
  CHECK(unchanged(ukf));
  Eigen::Matrix<S, 2, 2> semi;
  semi << S(1), S(1), S(1), S(1);  // positive semi-definite: accepted by init, no Cholesky
  REQUIRE(ukf.init(x, semi) == Status::ok);
  CHECK(ukf.predict(cv, S(0.1)) == Status::numerically_singular);
  CHECK(ukf.update(pos, S(1)) == Status::numerically_singular);
  CHECK(ukf.state() == x);
  CHECK(ukf.covariance() == semi);
  typename Ukf<S, 2>::Params up;
  up.kappa = S(-3);  // Nx + kappa <= 0
  CHECK(ukf.set_params(up) == Status::invalid_params);

  // KF: non-finite control and invalid model.
  KalmanFilter<S, 2, 1, 1> kf;
  typename KalmanFilter<S, 2, 1, 1>::Model m;
  m.h << S(1), S(0);
  REQUIRE(kf.set_model(m) == Status::ok);
  REQUIRE(kf.init(x, p) == Status::ok);
  CHECK(kf.predict(Vector<S, 1>::Constant(nan)) == Status::rejected_non_finite);
  CHECK(kf.update(Vector<S, 1>::Constant(inf)) == Status::rejected_non_finite);
  CHECK(unchanged(kf));
  m.r(0, 0) = S(-1);
  CHECK(kf.set_model(m) == Status::invalid_params);
}

TEMPLATE_TEST_CASE("variance caps scale a row and column, floors raise the diagonal", "[filter][bounds]", float,
                   double) {
  using S = TestType;
  // PX4-like caps: wind variances 25, scale variance 0.1. A random walk with a large density
  // would exceed them in one step.
  Ekf<S, 3> ekf;
  typename Ekf<S, 3>::Params prm;
  prm.bounds.variance_max = Vector<S, 3>(S(25), S(25), S(0.1));
  prm.bounds.variance_min = Vector<S, 3>(S(0), S(0), S(1e-6f));
  REQUIRE(ekf.set_params(prm) == Status::ok);
  Eigen::Matrix<S, 3, 3> p0;
  p0 << S(16), S(8), S(0), S(8), S(16), S(0), S(0), S(0), S(1e-8f);
  REQUIRE(ekf.init(Vector<S, 3>::Zero(), p0) == Status::ok);
  CHECK(ekf.covariance()(2, 2) == S(1e-6f));  // raised to its floor on init
  RandomWalk<S, 3> rw;
  rw.density = Vector<S, 3>(S(20), S(0), S(1));
  REQUIRE_NO_ALLOCATION({ REQUIRE(ekf.predict(rw, S(1)) == Status::ok); });
  // P00 = 36 capped to 25: row and column 0 scaled by 5/6, so P01 = 8 * 5/6 and the
  // correlation 8 / sqrt(36 * 16) is unchanged.
  CHECK(ekf.covariance()(0, 0) == S(25));
  CHECK(ekf.covariance()(0, 1) == Approx(8.0 * 5.0 / 6.0));
  CHECK(ekf.covariance()(1, 0) == ekf.covariance()(0, 1));
  CHECK(ekf.covariance()(1, 1) == Approx(16.0));
  CHECK(ekf.covariance()(2, 2) == Approx(0.1));  // 1 + 1e-6 capped to 0.1
  typename Ekf<S, 3>::Params badb;
  badb.bounds.variance_max(1) = S(-1);
  CHECK(ekf.set_params(badb) == Status::invalid_params);
}

TEMPLATE_TEST_CASE("one filter fuses measurements of different sizes; callables become models", "[filter][models]",
                   float, double) {
  using S = TestType;
  auto process = process_model([](const Vector<S, 2>& x, S dt) { return ConstantVelocity<S>{}.propagate(x, dt); },
                               [](const Vector<S, 2>& x, S dt) { return ConstantVelocity<S>{}.jacobian(x, dt); },
                               [](const Vector<S, 2>& x, S dt) { return ConstantVelocity<S>{S(0.1)}.noise(x, dt); });
  Ekf<S, 2> a, b;
  REQUIRE(a.init(Vector<S, 2>::Zero(), Eigen::Matrix<S, 2, 2>::Identity()) == Status::ok);
  REQUIRE(b.init(Vector<S, 2>::Zero(), Eigen::Matrix<S, 2, 2>::Identity()) == Status::ok);
  REQUIRE_NO_ALLOCATION({
    REQUIRE(a.predict(process, S(0.5)) == Status::ok);
    REQUIRE(a.update(PositionMeasurement<S>{S(1)}, S(1)) == Status::ok);
    REQUIRE(a.update(FullStateMeasurement<S>{}, Vector<S, 2>(S(1), S(0.5))) == Status::ok);
  });
  REQUIRE(b.predict(ConstantVelocity<S>{S(0.1)}, S(0.5)) == Status::ok);
  REQUIRE(b.update(PositionMeasurement<S>{S(1)}, S(1)) == Status::ok);
  REQUIRE(b.update(FullStateMeasurement<S>{}, Vector<S, 2>(S(1), S(0.5))) == Status::ok);
  CHECK(a.state() == b.state());
  CHECK(a.covariance() == b.covariance());
  CHECK(a.last_innovation().size == 2);
}

// Float stress: tiny measurement noise (R = 1e-6) and tiny process noise over 200k steps.
// The Joseph-form update with symmetrization must keep P exactly symmetric with a
// non-negative smallest eigenvalue at every step. The same run with the plain update
// P = P - K H P (written out here, not in the library) is recorded beside it, to show the test
// would catch the failure it guards against. Also: the Jacobian check helper.
#include <cmath>
#include <cstdlib>

#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>

#include "leeway/core/random.hpp"
#include "leeway/core/velocity_triangle.hpp"
#include "leeway/filter.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

namespace {

/// Airspeed z = k |vg - w| of the wind-estimator state (wind N, wind E, scale k).
template <class S>
struct AirspeedMeasurement {
  static constexpr int size = 1;
  Vector2<S> ground_velocity = Vector2<S>::Zero();
  S r{S(1e-6f)};
  Vector<S, 1> measure(const Vector<S, 3>& x) const {
    return Vector<S, 1>(x(2) * (ground_velocity - x.template head<2>()).norm());
  }
  Eigen::Matrix<S, 1, 3> jacobian(const Vector<S, 3>& x) const {
    const Vector2<S> a = ground_velocity - x.template head<2>();
    const S n = a.norm();
    return Eigen::Matrix<S, 1, 3>(-x(2) * a(0) / n, -x(2) * a(1) / n, n);
  }
  Eigen::Matrix<S, 1, 1> noise() const { return Eigen::Matrix<S, 1, 1>::Constant(r); }
};

double min_eigenvalue(const Eigen::Matrix3f& p) {
  const Eigen::Matrix3d pd = p.cast<double>();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(pd, Eigen::EigenvaluesOnly);
  return es.eigenvalues()(0);
}

}  // namespace

TEST_CASE("float stress: R = 1e-6, tiny process noise, 200k steps: P symmetric and PSD", "[filter][stress]") {
  using S = float;
  const S dt = S(0.1);
  const S airspeed = S(18);
  RandomWalk<S, 3> rw;
  rw.density = Vector<S, 3>(S(1e-9f), S(1e-9f), S(1e-12f));
  AirspeedMeasurement<S> meas;
  meas.r = S(1e-6f);
  Eigen::Matrix3f p0 = Eigen::Matrix3f::Zero();
  p0.diagonal() << S(4), S(4), S(0.01f);
  const Vector<S, 3> truth(S(3), S(-4), S(1.02f));
  Ekf<S, 3> ekf;
  REQUIRE(ekf.init(Vector<S, 3>(S(0), S(0), S(1)), p0) == Status::ok);
  // The plain-form reference: same prediction, P = P - K H P without symmetrization.
  Vector<S, 3> xp(S(0), S(0), S(1));
  Eigen::Matrix3f pp = p0;
  double plain_min = 1.0;

  Pcg32 g(2024u);
  const int steps = 200000;
  double joseph_min = 1.0;
  bool symmetric = true;
  int accepted = 0;
  for (int k = 0; k < steps; ++k) {
    const S heading = wrap_pi(S(0.05) * S(k % 100000));  // 12.6 s orbit, angle kept small
    meas.ground_velocity = ground_velocity(heading, airspeed, Vector2<S>(truth.head<2>()));
    const S z = truth(2) * airspeed + normal(g, S(0), S(1e-3f));
    if (k < 3) {
      REQUIRE_NO_ALLOCATION({
        REQUIRE(ekf.predict(rw, dt) == Status::ok);
        REQUIRE(ekf.update(meas, z) == Status::ok);
      });
    } else {
      REQUIRE(ekf.predict(rw, dt) == Status::ok);
      if (ekf.update(meas, z) == Status::ok) ++accepted;
    }
    const Eigen::Matrix3f& p = ekf.covariance();
    symmetric = symmetric && (p == p.transpose());
    joseph_min = std::min(joseph_min, min_eigenvalue(p));

    pp += Eigen::Matrix3f(rw.noise(xp, dt));
    const Eigen::Matrix<S, 1, 3> h = meas.jacobian(xp);
    const S s = (h * pp * h.transpose())(0, 0) + meas.r;
    const Eigen::Vector3f kg = pp * h.transpose() / s;
    xp += kg * (z - meas.measure(xp)(0));
    pp -= kg * (h * pp);
    plain_min = std::min(plain_min, min_eigenvalue(pp));
  }
  INFO("Joseph: smallest eigenvalue " << joseph_min << "; plain P - KHP: " << plain_min);
  CHECK(symmetric);
  CHECK(joseph_min >= 0.0);
  CHECK(plain_min < 0.0);  // the plain form does break here (frozen seed): the test has teeth
  CHECK(accepted == steps - 3);
  CHECK((ekf.state() - truth).cwiseAbs().maxCoeff() < S(0.01f));
  WARN("float stress: Joseph-form smallest eigenvalue " << joseph_min << ", plain P - KHP " << plain_min);
}

TEMPLATE_TEST_CASE("Jacobian check: the airspeed model passes, a wrong Jacobian is caught", "[filter][jacobian]",
                   float, double) {
  using S = TestType;
  AirspeedMeasurement<S> m;
  m.ground_velocity = Vector2<S>(S(15), S(7));
  const Vector<S, 3> x(S(2), S(-3), S(1.05f));
  const S tol = std::is_same_v<S, float> ? S(2e-3f) : S(1e-8);
  JacobianCheck<S> c;
  REQUIRE_NO_ALLOCATION({ REQUIRE(check_measurement_jacobian(m, x, tol, c) == Status::ok); });
  CHECK(c.passed);
  CHECK(c.max_error < tol);
  // A sign error in dz/dw_east.
  Eigen::Matrix<S, 1, 3> wrong = m.jacobian(x);
  wrong(0, 1) = -wrong(0, 1);
  auto h = [&m](const Vector<S, 3>& v) { return m.measure(v); };
  REQUIRE(check_jacobian<1>(h, x, wrong, tol, c) == Status::ok);
  CHECK_FALSE(c.passed);
  CHECK(c.worst_col == 1);
  // A process model: x' = (x0 + dt x1, x1 sin(x0)).
  auto proc = process_model([](const Vector<S, 2>& v, S dt) { return Vector<S, 2>(v(0) + dt * v(1), v(1) * std::sin(v(0))); },
                            [](const Vector<S, 2>& v, S dt) {
                              Eigen::Matrix<S, 2, 2> f;
                              f << S(1), dt, v(1) * std::cos(v(0)), std::sin(v(0));
                              return f;
                            },
                            [](const Vector<S, 2>&, S) { return Eigen::Matrix<S, 2, 2>::Zero().eval(); });
  REQUIRE(check_process_jacobian(proc, Vector<S, 2>(S(0.7), S(-2)), S(0.1), tol, c) == Status::ok);
  CHECK(c.passed);
  const Vector<S, 3> bad(std::numeric_limits<S>::quiet_NaN(), S(0), S(1));
  CHECK(check_measurement_jacobian(m, bad, tol, c) == Status::rejected_non_finite);
}

// Filter layer self-tests in float: a Kalman update with a hand-derived result, the 2x2
// closed-form inverse, the Cholesky factor and a gated outlier that leaves the state unchanged.
#include "checks.hpp"
#include "leeway/filter.hpp"

namespace leeway::selftest {

namespace {

// 1-D constant velocity: x = (position, velocity), F = [[1, 1], [0, 1]], Q = 0.
struct Cv {
  Vector<float, 2> propagate(const Vector<float, 2>& x, float dt) const {
    return Vector<float, 2>(x(0) + dt * x(1), x(1));
  }
  Eigen::Matrix<float, 2, 2> jacobian(const Vector<float, 2>&, float dt) const {
    Eigen::Matrix<float, 2, 2> f;
    f << 1.0f, dt, 0.0f, 1.0f;
    return f;
  }
  Eigen::Matrix<float, 2, 2> noise(const Vector<float, 2>&, float) const { return Eigen::Matrix<float, 2, 2>::Zero(); }
};

}  // namespace

void checks_filter(Runner& r) {
  using S = float;
  r.section("filter/ekf");
  // x0 = (0, 1), P0 = I; predict: x = (1, 1), P = [[2, 1], [1, 1]]; position z = 4, R = 1:
  // S = 3, K = (2/3, 1/3), x = (3, 2), P = [[2/3, 1/3], [1/3, 2/3]], NIS = 3.
  Ekf<S, 2> ekf;
  r.check(ekf.init(Vector<S, 2>(0.0f, 1.0f), Eigen::Matrix<S, 2, 2>::Identity()) == Status::ok, "init");
  LinearMeasurement<S, 1, 2> pos;
  pos.h << 1.0f, 0.0f;
  r.check(ekf.predict(Cv{}, 1.0f) == Status::ok, "predict");
  r.check(ekf.update(pos, 4.0f) == Status::ok, "update");
  r.near(ekf.state()(0), 3.0f, 1e-5f, "position 3");
  r.near(ekf.state()(1), 2.0f, 1e-5f, "velocity 2");
  r.near(ekf.covariance()(0, 0), 2.0f / 3.0f, 1e-6f, "P00 = 2/3");
  r.near(ekf.covariance()(0, 1), 1.0f / 3.0f, 1e-6f, "P01 = 1/3");
  r.near(ekf.covariance()(1, 1), 2.0f / 3.0f, 1e-6f, "P11 = 2/3");
  r.near(ekf.nis(), 3.0f, 1e-5f, "NIS = 3");
  const Vector<S, 2> x = ekf.state();
  r.check(ekf.update(pos, 40.0f, Gate<S>::sigma(3.0f)) == Status::rejected_gated, "outlier gated");
  r.check(ekf.state() == x, "gated update leaves the state");
  r.check(ekf.predict(Cv{}, -1.0f) == Status::rejected_bad_dt, "dt < 0 rejected");

  r.section("filter/small_matrix");
  Eigen::Matrix<S, 2, 2> a, inv = Eigen::Matrix<S, 2, 2>::Zero(), l = Eigen::Matrix<S, 2, 2>::Zero();
  a << 3.0f, 1.0f, 1.0f, 2.0f;
  r.check(invert<S, 2>(a, inv) == Status::ok, "2x2 inverse");
  r.near(inv(0, 0), 0.4f, 1e-6f, "inv00 = 2/5");
  r.near(inv(0, 1), -0.2f, 1e-6f, "inv01 = -1/5");
  a << 4.0f, 2.0f, 2.0f, 5.0f;
  r.check(cholesky<S, 2>(a, l) == Status::ok, "cholesky");
  r.near(l(1, 0), 1.0f, 1e-6f, "L10 = 1");
  r.near(l(1, 1), 2.0f, 1e-6f, "L11 = 2");
  r.near(chi_square_quantile<S>(2, Confidence::p95), 5.9915f, 1e-4f, "chi2(2) 95%");
}

}  // namespace leeway::selftest

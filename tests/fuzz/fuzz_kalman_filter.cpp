// Fuzz harness: KalmanFilter<Scalar, 3, 2, 1> (filter/kalman_filter.hpp). Bytes -> a model
// (F, B, Q, H, R; invalid ones must be refused), an initial state, then a sequence of predicts,
// updates with the filter's own and another linear measurement, gates and covariance bounds.
// After every call: finite state, covariance finite, symmetric, diagonal >= 0; a rejected
// call changes nothing (filter_fuzz.hpp).
#include "filter_fuzz.hpp"
#include "leeway/filter/kalman_filter.hpp"

namespace {

template <class S>
void run(leeway::fuzz::Input& in) {
  using namespace leeway;
  using namespace leeway::fuzz;
  using Kf = KalmanFilter<S, 3, 2, 1>;
  Kf kf;
  typename Kf::Model m;
  m.f = Eigen::Matrix<S, 3, 3>::Identity() + in.matrix<Eigen::Matrix<S, 3, 3>>(S(0.5));
  m.b = in.matrix<Eigen::Matrix<S, 3, 1>>(S(1));
  m.q = decode_noise<S, 3>(in);
  m.h = in.matrix<Eigen::Matrix<S, 2, 3>>(S(1));
  m.r = decode_noise<S, 2>(in);
  const Status ms = kf.set_model(m);
  LEEWAY_FUZZ_CHECK((ms == Status::ok) == m.valid());
  run_filter(in, kf, 4, [&](int op) {
    switch (op) {
      case 0: return kf.predict(Vector<S, 1>(in.scalar<S>(S(10))));
      case 1: return kf.update(in.matrix<Vector<S, 2>>(S(100)), decode_gate<S>(in));
      case 2: {
        LinearMeasurement<S, 1, 3> lm;
        lm.h = in.matrix<Eigen::Matrix<S, 1, 3>>(S(1));
        lm.r = decode_noise<S, 1>(in);
        return kf.update(lm, Vector<S, 1>(in.scalar<S>(S(100))), decode_gate<S>(in));
      }
      default: {
        typename Kf::Params p;
        p.bounds = decode_bounds<S, 3>(in);
        return set_params_checked(kf, p);
      }
    }
  });
}

}  // namespace

LEEWAY_FUZZ_FLOAT_AND_DOUBLE(run)

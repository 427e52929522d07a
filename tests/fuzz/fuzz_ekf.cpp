// Fuzz harness: Ekf<Scalar, 3> (filter/ekf.hpp). Bytes -> an initial state and covariance,
// then predicts with a nonlinear turn model and a random walk, updates with a nonlinear range
// (scalar), a pose with a wrapped heading residual (size 3), gates and covariance bounds.
// After every call: finite state, covariance finite, symmetric, diagonal >= 0; a rejected
// call changes nothing (filter_fuzz.hpp).
#include "filter_fuzz.hpp"
#include "leeway/filter/ekf.hpp"

namespace {

template <class S>
void run(leeway::fuzz::Input& in) {
  using namespace leeway;
  using namespace leeway::fuzz;
  using F = Ekf<S, 3>;
  F f;
  Vector<S, 3> x0;
  Eigen::Matrix<S, 3, 3> p0;
  decode_init(in, x0, p0);
  {
    const FilterGuard<F> g(f);
    g.check(f.init(x0, p0));
  }
  while (!in.done()) {
    const FilterGuard<F> g(f);
    Status st = Status::ok;
    switch (in.range(0, 5)) {
      case 0: {
        TurnProcess<S> pm;
        pm.speed = in.scalar<S>(S(30));
        pm.turn_rate = in.scalar<S>(S(1));
        for (int i = 0; i < 3; ++i) pm.q(i) = in.magnitude<S>(S(1));
        st = f.predict(pm, in.scalar<S>(S(1)));
        break;
      }
      case 1: {
        RandomWalk<S, 3> rw;
        for (int i = 0; i < 3; ++i) rw.density(i) = in.magnitude<S>(S(1));
        st = f.predict(rw, in.scalar<S>(S(1)));
        break;
      }
      case 2: {
        RangeMeasurement<S> rm;
        rm.var = in.scalar<S>(S(1));
        st = f.update(rm, in.scalar<S>(S(200)), decode_gate<S>(in));
        break;
      }
      case 3: {
        PoseMeasurement<S> pm;
        pm.r = decode_noise<S, 3>(in);
        st = f.update(pm, in.matrix<Vector<S, 3>>(S(100)), decode_gate<S>(in));
        break;
      }
      case 4: {
        typename F::Params p;
        p.dt_max = in.scalar<S>(S(2));
        p.bounds = decode_bounds<S, 3>(in);
        st = f.set_params(p);
        LEEWAY_FUZZ_CHECK((st == Status::ok) == p.valid());
        break;
      }
      default: decode_init(in, x0, p0); st = f.init(x0, p0); break;
    }
    g.check(st);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  leeway::fuzz::Input in(data, size);
  if (in.boolean()) {
    run<float>(in);
  } else {
    run<double>(in);
  }
  return 0;
}

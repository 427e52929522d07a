// Fuzz harness: Ukf<Scalar, 3> (filter/ukf.hpp). Bytes -> an initial state and covariance,
// then predicts with a nonlinear turn model and a random walk, updates with a nonlinear range
// (scalar), a pose with a wrapped heading residual (size 3), gates, covariance bounds and the
// sigma-point spread (alpha, beta, kappa). After every call: finite state, covariance finite,
// symmetric, diagonal >= 0; a rejected call changes nothing (filter_fuzz.hpp).
#include "filter_fuzz.hpp"
#include "leeway/filter/ukf.hpp"

namespace {

template <class S>
void run(leeway::fuzz::Input& in) {
  using namespace leeway;
  using namespace leeway::fuzz;
  using F = Ukf<S, 3>;
  F f;
  run_filter(in, f, 5, [&](int op) {
    if (op < 4) return nonlinear_filter_step<S>(in, f, op);
    typename F::Params p;
    p.dt_max = in.scalar<S>(S(2));
    p.alpha = in.scalar<S>(S(2));
    p.beta = in.scalar<S>(S(4));
    p.kappa = in.scalar<S>(S(3));
    p.bounds = decode_bounds<S, 3>(in);
    return set_params_checked(f, p);
  });
}

}  // namespace

LEEWAY_FUZZ_FLOAT_AND_DOUBLE(run)

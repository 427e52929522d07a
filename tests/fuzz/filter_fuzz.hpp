// Shared by the filter harnesses (fuzz_kalman_filter, fuzz_ekf, fuzz_ukf; FilterGuard also by
// fuzz_wind_ekf): the operation loop (run_filter), the nonlinear filters' shared steps, decoding of an
// initial state and covariance, gates and covariance bounds, the test models, and the check
// made after every call: finite state, covariance finite, exactly symmetric with a
// non-negative diagonal, and a rejected call leaves state and covariance bit for bit.
#pragma once

#include <cmath>
#include <type_traits>
#include <utility>

#include "fuzz_input.hpp"
#include "leeway/filter/filter_core.hpp"
#include "leeway/filter/gating.hpp"
#include "leeway/filter/models.hpp"

namespace leeway::fuzz {

/// x0 (scale 100) and P0: a diagonal, L L^T of a decoded lower triangle, or raw symmetric.
template <class S, int N>
void decode_init(Input& in, Vector<S, N>& x0, Eigen::Matrix<S, N, N>& p0) {
  x0 = in.matrix<Vector<S, N>>(S(100));
  const int kind = in.range(0, 2);
  if (kind == 0) {
    p0.setZero();
    for (int i = 0; i < N; ++i) p0(i, i) = in.magnitude<S>(S(10));
  } else if (kind == 1) {
    Eigen::Matrix<S, N, N> l = Eigen::Matrix<S, N, N>::Zero();
    for (int j = 0; j < N; ++j)
      for (int i = j; i < N; ++i) l(i, j) = in.scalar<S>(S(3));
    p0 = l * l.transpose();
  } else {
    p0 = in.matrix<Eigen::Matrix<S, N, N>>(S(10));
    p0 = (S(0.5) * (p0 + p0.transpose())).eval();
  }
}

template <class S>
Gate<S> decode_gate(Input& in) {
  switch (in.range(0, 2)) {
    case 0: return Gate<S>::none();
    case 1: return Gate<S>::chi_square(static_cast<Confidence>(in.range(0, 5)));  // 5: count_, out of table
    default: return Gate<S>::sigma(in.scalar<S>(S(5)));
  }
}

template <class S, int N>
CovarianceBounds<S, N> decode_bounds(Input& in) {
  CovarianceBounds<S, N> b;
  for (int i = 0; i < N; ++i) {
    if (in.boolean()) b.variance_min(i) = in.magnitude<S>(S(1));
    if (in.boolean()) b.variance_max(i) = in.magnitude<S>(S(100));
  }
  return b;
}

/// Snapshot of a filter (or any estimator with initialized(), state() and covariance(): the
/// wind layer's too) before a call; check() after it.
template <class Filter>
struct FilterGuard {
  using X = std::decay_t<decltype(std::declval<const Filter&>().state())>;
  using P = std::decay_t<decltype(std::declval<const Filter&>().covariance())>;
  const Filter& f;
  bool was_initialized;
  X x;
  P p;
  explicit FilterGuard(const Filter& filter) : f(filter), was_initialized(filter.initialized()), x(filter.state()), p(filter.covariance()) {}
  void check(Status st) const {
    if (st != Status::ok) {
      LEEWAY_FUZZ_CHECK(f.initialized() == was_initialized);
      LEEWAY_FUZZ_CHECK(same_bits(f.state(), x));
      LEEWAY_FUZZ_CHECK(same_bits(f.covariance(), p));
    }
    if (f.initialized() && (!finite(f.state()) || !covariance_ok(f.covariance()))) {
      std::fprintf(stderr, "status %d\nP before:\n", static_cast<int>(st));
      for (int i = 0; i < p.rows(); ++i)
        for (int j = 0; j < p.cols(); ++j) std::fprintf(stderr, "%.9g%s", double(p(i, j)), j + 1 < p.cols() ? " " : "\n");
      std::fprintf(stderr, "P after:\n");
      for (int i = 0; i < p.rows(); ++i)
        for (int j = 0; j < p.cols(); ++j)
          std::fprintf(stderr, "%.9g%s", double(f.covariance()(i, j)), j + 1 < p.cols() ? " " : "\n");
      LEEWAY_FUZZ_CHECK(finite(f.state()));
      LEEWAY_FUZZ_CHECK(covariance_ok(f.covariance()));
    }
  }
};

/// A nonlinear process on (x, y, heading): moves at a decoded speed along the heading and
/// turns at a decoded rate; Q = diag(q) dt.
template <class S>
struct TurnProcess {
  S speed{1};
  S turn_rate{0};
  Vector<S, 3> q = Vector<S, 3>::Zero();
  Vector<S, 3> propagate(const Vector<S, 3>& x, S dt) const noexcept {
    return Vector<S, 3>(x(0) + dt * speed * std::cos(x(2)), x(1) + dt * speed * std::sin(x(2)), x(2) + dt * turn_rate);
  }
  Eigen::Matrix<S, 3, 3> jacobian(const Vector<S, 3>& x, S dt) const noexcept {
    Eigen::Matrix<S, 3, 3> f = Eigen::Matrix<S, 3, 3>::Identity();
    f(0, 2) = -dt * speed * std::sin(x(2));
    f(1, 2) = dt * speed * std::cos(x(2));
    return f;
  }
  Eigen::Matrix<S, 3, 3> noise(const Vector<S, 3>&, S dt) const noexcept { return (q * dt).asDiagonal(); }
};

/// Range to a beacon at the origin (scalar, nonlinear).
template <class S>
struct RangeMeasurement {
  static constexpr int size = 1;
  S var{1};
  Vector<S, 1> measure(const Vector<S, 3>& x) const noexcept {
    return Vector<S, 1>(std::sqrt(x(0) * x(0) + x(1) * x(1) + S(1)));
  }
  Eigen::Matrix<S, 1, 3> jacobian(const Vector<S, 3>& x) const noexcept {
    const S r = std::sqrt(x(0) * x(0) + x(1) * x(1) + S(1));
    Eigen::Matrix<S, 1, 3> h;
    h << x(0) / r, x(1) / r, S(0);
    return h;
  }
  Eigen::Matrix<S, 1, 1> noise() const noexcept { return Eigen::Matrix<S, 1, 1>::Constant(var); }
};

/// Position and heading (size 3, the heading residual wrapped to (-pi, pi]).
template <class S>
struct PoseMeasurement {
  static constexpr int size = 3;
  Eigen::Matrix<S, 3, 3> r = Eigen::Matrix<S, 3, 3>::Identity();
  Vector<S, 3> measure(const Vector<S, 3>& x) const noexcept { return x; }
  Eigen::Matrix<S, 3, 3> jacobian(const Vector<S, 3>&) const noexcept { return Eigen::Matrix<S, 3, 3>::Identity(); }
  Eigen::Matrix<S, 3, 3> noise() const noexcept { return r; }
  Vector<S, 3> residual(const Vector<S, 3>& z, const Vector<S, 3>& zp) const noexcept {
    Vector<S, 3> y = z - zp;
    y(2) = std::remainder(y(2), S(6.28318530717958647692L));
    return y;
  }
};

/// A decoded measurement noise: R = L L^T + d I (usually positive definite), or raw symmetric.
template <class S, int N>
Eigen::Matrix<S, N, N> decode_noise(Input& in) {
  if (in.boolean()) {
    Eigen::Matrix<S, N, N> l = Eigen::Matrix<S, N, N>::Zero();
    for (int j = 0; j < N; ++j)
      for (int i = j; i < N; ++i) l(i, j) = in.scalar<S>(S(2));
    return l * l.transpose() + in.magnitude<S>(S(1)) * Eigen::Matrix<S, N, N>::Identity();
  }
  Eigen::Matrix<S, N, N> r = in.matrix<Eigen::Matrix<S, N, N>>(S(2));
  return S(0.5) * (r + r.transpose());
}

/// The sequence of every filter harness: a decoded initial state and covariance and init, then,
/// until the bytes run out, an operation byte in [0, ops]: ops re-initializes from a new decoded
/// state, any other is step(op). Every call is checked by a FilterGuard.
template <class Filter, class Step>
void run_filter(Input& in, Filter& f, int ops, Step&& step) {
  typename Filter::StateVector x0;
  typename Filter::StateMatrix p0;
  decode_init(in, x0, p0);
  {
    const FilterGuard<Filter> g(f);
    g.check(f.init(x0, p0));
  }
  while (!in.done()) {
    const FilterGuard<Filter> g(f);
    const int op = in.range(0, ops);
    Status st;
    if (op == ops) {
      decode_init(in, x0, p0);
      st = f.init(x0, p0);
    } else {
      st = step(op);
    }
    g.check(st);
  }
}

/// The operations the nonlinear filters (Ekf, Ukf on 3 states) share: 0 predict with the turn
/// model, 1 predict with a random walk, 2 update with the range, 3 with the pose.
template <class S, class Filter>
Status nonlinear_filter_step(Input& in, Filter& f, int op) {
  switch (op) {
    case 0: {
      TurnProcess<S> pm;
      pm.speed = in.scalar<S>(S(30));
      pm.turn_rate = in.scalar<S>(S(1));
      for (int i = 0; i < 3; ++i) pm.q(i) = in.magnitude<S>(S(1));
      return f.predict(pm, in.scalar<S>(S(1)));
    }
    case 1: {
      RandomWalk<S, 3> rw;
      for (int i = 0; i < 3; ++i) rw.density(i) = in.magnitude<S>(S(1));
      return f.predict(rw, in.scalar<S>(S(1)));
    }
    case 2: {
      RangeMeasurement<S> rm;
      rm.var = in.scalar<S>(S(1));
      return f.update(rm, in.scalar<S>(S(200)), decode_gate<S>(in));
    }
    default: {
      PoseMeasurement<S> pm;
      pm.r = decode_noise<S, 3>(in);
      return f.update(pm, in.matrix<Vector<S, 3>>(S(100)), decode_gate<S>(in));
    }
  }
}

}  // namespace leeway::fuzz

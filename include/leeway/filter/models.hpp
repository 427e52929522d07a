// Model interfaces of the filters (plain types, resolved at compile time: no virtual, no heap).
//
// Process model P for a state x of size Nx (controls, if any, are members set before predict):
//   Vector<Nx>      propagate(const Vector<Nx>& x, Scalar dt) const;  // f(x, dt)
//   Matrix<Nx,Nx>   jacobian(const Vector<Nx>& x, Scalar dt) const;   // df/dx (Ekf only)
//   Matrix<Nx,Nx>   noise(const Vector<Nx>& x, Scalar dt) const;      // Q, discrete-time
//   optional: static constexpr bool identity_jacobian = true;        // f = x + ..., F = I
//   optional: Vector<Nx> noise_diagonal(const Vector<Nx>& x, Scalar dt) const;  // Q is diagonal
//   optional: static constexpr bool identity_propagation = true;     // f = x (implies F = I)
// Measurement model M of its own size M::size (1 to 4), so one filter fuses several sizes:
//   static constexpr int size;
//   Vector<size>      measure(const Vector<Nx>& x) const;             // h(x)
//   Matrix<size,Nx>   jacobian(const Vector<Nx>& x) const;            // dh/dx (Ekf only)
//   Matrix<size,size> noise() const;                                  // R
//   optional: Vector<size> measure(const Vector<Nx>& x, Matrix<size,Nx>& H) const;  // both at once
//   optional: Vector<size> residual(const Vector<size>& z, const Vector<size>& z_pred) const;
//             (default z - z_pred; wrap angles here)
// Callables (lambdas) become models through process_model(...) and measurement_model<N>(...).
#pragma once

#include <type_traits>
#include <utility>

#include "leeway/core/scalar.hpp"

namespace leeway {

namespace detail {

template <class M, class X, class H, class = void>
struct has_joint_measure : std::false_type {};
template <class M, class X, class H>
struct has_joint_measure<M, X, H,
                         std::void_t<decltype(std::declval<const M&>().measure(std::declval<const X&>(),
                                                                                 std::declval<H&>()))>>
    : std::true_type {};

template <class M, class Z, class = void>
struct has_residual : std::false_type {};
template <class M, class Z>
struct has_residual<M, Z,
                    std::void_t<decltype(std::declval<const M&>().residual(std::declval<const Z&>(),
                                                                             std::declval<const Z&>()))>>
    : std::true_type {};

template <class P, class = void>
struct has_identity_jacobian : std::false_type {};
template <class P>
struct has_identity_jacobian<P, std::void_t<decltype(P::identity_jacobian)>>
    : std::bool_constant<P::identity_jacobian> {};

template <class P, class = void>
struct has_identity_propagation : std::false_type {};
template <class P>
struct has_identity_propagation<P, std::void_t<decltype(P::identity_propagation)>>
    : std::bool_constant<P::identity_propagation> {};

template <class P, class X, class S, class = void>
struct has_noise_diagonal : std::false_type {};
template <class P, class X, class S>
struct has_noise_diagonal<P, X, S,
                          std::void_t<decltype(std::declval<const P&>().noise_diagonal(std::declval<const X&>(),
                                                                                       std::declval<S>()))>>
    : std::true_type {};

/// z - z_pred, or the model's own residual (angle wrapping) when it has one.
template <class M, class Z>
inline Z residual(const M& m, const Z& z, const Z& z_pred) noexcept {
  if constexpr (has_residual<M, Z>::value) {
    return m.residual(z, z_pred);
  } else {
    return z - z_pred;
  }
}

/// h(x) and H = dh/dx, through the model's joint form when it has one.
template <class M, class X, class H>
inline auto measure_and_jacobian(const M& m, const X& x, H& jac) noexcept {
  using Z = Eigen::Matrix<typename X::Scalar, M::size, 1>;
  if constexpr (has_joint_measure<M, X, H>::value) {
    return Z(m.measure(x, jac));
  } else {
    jac = m.jacobian(x);
    return Z(m.measure(x));
  }
}

}  // namespace detail

/// A process model made of three callables: f(x, dt), F(x, dt), Q(x, dt).
template <class F, class J, class Q>
struct CallableProcess {
  F f;
  J j;
  Q q;
  template <class X, class S>
  auto propagate(const X& x, S dt) const { return f(x, dt); }
  template <class X, class S>
  auto jacobian(const X& x, S dt) const { return j(x, dt); }
  template <class X, class S>
  auto noise(const X& x, S dt) const { return q(x, dt); }
};

/// Wraps callables f(x, dt) -> x', F(x, dt) -> df/dx and Q(x, dt) -> Q into a process model.
template <class F, class J, class Q>
inline CallableProcess<F, J, Q> process_model(F f, J j, Q q) {
  return CallableProcess<F, J, Q>{std::move(f), std::move(j), std::move(q)};
}

/// A measurement model of size N made of three callables: h(x), H(x), R().
template <int N, class H, class J, class R>
struct CallableMeasurement {
  static constexpr int size = N;
  H h;
  J j;
  R r;
  template <class X>
  auto measure(const X& x) const { return h(x); }
  template <class X>
  auto jacobian(const X& x) const { return j(x); }
  auto noise() const { return r(); }
};

/// Wraps callables h(x) -> z, H(x) -> dh/dx and R() -> R into a measurement model of size N.
template <int N, class H, class J, class R>
inline CallableMeasurement<N, H, J, R> measurement_model(H h, J j, R r) {
  return CallableMeasurement<N, H, J, R>{std::move(h), std::move(j), std::move(r)};
}

/// Random walk x' = x, Q = diag(q) dt, with q the process noise spectral densities
/// ([unit^2/s] per state). The shape of PX4's wind estimator (wind N, wind E, scale).
template <class Scalar, int Nx>
struct RandomWalk {
  static constexpr bool identity_jacobian = true;
  static constexpr bool identity_propagation = true;
  Vector<Scalar, Nx> density = Vector<Scalar, Nx>::Zero();  ///< q per state [unit^2/s]

  Vector<Scalar, Nx> propagate(const Vector<Scalar, Nx>& x, Scalar) const noexcept { return x; }
  Eigen::Matrix<Scalar, Nx, Nx> jacobian(const Vector<Scalar, Nx>&, Scalar) const noexcept {
    return Eigen::Matrix<Scalar, Nx, Nx>::Identity();
  }
  Eigen::Matrix<Scalar, Nx, Nx> noise(const Vector<Scalar, Nx>&, Scalar dt) const noexcept {
    return (density * dt).asDiagonal();
  }
  Vector<Scalar, Nx> noise_diagonal(const Vector<Scalar, Nx>&, Scalar dt) const noexcept { return density * dt; }
};

/// A linear measurement z = H x + v, v ~ N(0, R), of size N.
template <class Scalar, int N, int Nx>
struct LinearMeasurement {
  static constexpr int size = N;
  Eigen::Matrix<Scalar, N, Nx> h = Eigen::Matrix<Scalar, N, Nx>::Zero();  ///< H
  Eigen::Matrix<Scalar, N, N> r = Eigen::Matrix<Scalar, N, N>::Identity();  ///< R

  Vector<Scalar, N> measure(const Vector<Scalar, Nx>& x) const noexcept { return h * x; }
  Eigen::Matrix<Scalar, N, Nx> jacobian(const Vector<Scalar, Nx>&) const noexcept { return h; }
  Eigen::Matrix<Scalar, N, N> noise() const noexcept { return r; }
};

/// A linear process x' = F x + B u + w, w ~ N(0, Q), with a fixed step (dt is not used).
template <class Scalar, int Nx, int Nu>
struct LinearProcess {
  Eigen::Matrix<Scalar, Nx, Nx> f = Eigen::Matrix<Scalar, Nx, Nx>::Identity();  ///< F
  Eigen::Matrix<Scalar, Nx, Nu> b = Eigen::Matrix<Scalar, Nx, Nu>::Zero();      ///< B
  Eigen::Matrix<Scalar, Nx, Nx> q = Eigen::Matrix<Scalar, Nx, Nx>::Zero();      ///< Q
  Vector<Scalar, Nu> u = Vector<Scalar, Nu>::Zero();                            ///< control

  Vector<Scalar, Nx> propagate(const Vector<Scalar, Nx>& x, Scalar) const noexcept {
    if constexpr (Nu > 0) {
      return f * x + b * u;
    } else {
      return f * x;
    }
  }
  Eigen::Matrix<Scalar, Nx, Nx> jacobian(const Vector<Scalar, Nx>&, Scalar) const noexcept { return f; }
  Eigen::Matrix<Scalar, Nx, Nx> noise(const Vector<Scalar, Nx>&, Scalar) const noexcept { return q; }
};

}  // namespace leeway

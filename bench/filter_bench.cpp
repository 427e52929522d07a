// Filter layer: one predict + update cycle of a 3-state random-walk EKF with airspeed-type
// measurements z = k |v_ground - w| (the shape of PX4's wind estimator: wind N, wind E,
// airspeed scale), one and two scalar measurements, with Joseph form, symmetrization,
// variance caps (25, 25, 0.1 as PX4) and a 3-sigma gate. The UKF cycle for comparison.
#include <cmath>

#include "leeway/core/velocity_triangle.hpp"
#include "leeway/filter.hpp"
#include "support/bench_support.hpp"

namespace {

using leeway::Status;
using leeway::Vector;
using leeway::Vector2;

template <class S>
struct Airspeed {
  static constexpr int size = 1;
  Vector2<S> ground_velocity = Vector2<S>::Zero();
  S r{S(1.96f)};
  Vector<S, 1> measure(const Vector<S, 3>& x, Eigen::Matrix<S, 1, 3>& h) const {
    const Vector2<S> a = ground_velocity - x.template head<2>();
    const S n = a.norm();
    const S kn = x(2) / n;
    h << -kn * a(0), -kn * a(1), n;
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

constexpr int kTable = 64;

/// Ground velocities and airspeed readings of an aircraft orbiting at 18 m/s in a (3, -4) wind.
template <class S>
struct Flight {
  Vector2<S> vg[kTable];
  S z[kTable];
  Flight() {
    for (int i = 0; i < kTable; ++i) {
      const S heading = leeway::two_pi<S> * S(i) / S(kTable);
      vg[i] = leeway::ground_velocity(heading, S(18), Vector2<S>(S(3), S(-4)));
      z[i] = S(18.2f) + S(0.3f) * std::sin(S(7 * i));
    }
  }
};

template <class Filter, class S>
void init_filter(Filter& f) {
  typename Filter::Params p;
  p.bounds.variance_max = Vector<S, 3>(S(25), S(25), S(0.1f));
  if (f.set_params(p) != Status::ok) std::abort();
  Eigen::Matrix<S, 3, 3> p0 = Eigen::Matrix<S, 3, 3>::Zero();
  p0.diagonal() << S(4), S(4), S(1e-4f);
  if (f.init(Vector<S, 3>(S(3), S(-4), S(1)), p0) != Status::ok) std::abort();
}

template <class Filter, class S, int Measurements>
void cycle(benchmark::State& state) {
  const Flight<S> flight;
  Filter f;
  init_filter<Filter, S>(f);
  leeway::RandomWalk<S, 3> rw;
  rw.density = Vector<S, 3>(S(0.01f), S(0.01f), S(1e-8f));  // the WindEkf's own defaults (PX4 v1.14 ships 1e-4 for the wind)
  Airspeed<S> m;
  const leeway::Gate<S> gate = leeway::Gate<S>::sigma(S(3));
  int i = 0;
  int ok = 0;
  for (auto _ : state) {
    m.ground_velocity = flight.vg[i];
    ok += f.predict(rw, S(0.1f)) == Status::ok;
    ok += f.update(m, flight.z[i], gate) == Status::ok;
    if constexpr (Measurements == 2) {
      m.ground_velocity = flight.vg[(i + 1) & (kTable - 1)];
      ok += f.update(m, flight.z[(i + 5) & (kTable - 1)], gate) == Status::ok;
    }
    benchmark::DoNotOptimize(f.state().data());
    i = (i + 1) & (kTable - 1);
  }
  benchmark::DoNotOptimize(ok);
  state.counters["accepted"] = benchmark::Counter(static_cast<double>(ok), benchmark::Counter::kAvgIterations);
}

template <class S>
void BM_ekf_airspeed_1(benchmark::State& s) { cycle<leeway::Ekf<S, 3>, S, 1>(s); }
template <class S>
void BM_ekf_airspeed_2(benchmark::State& s) { cycle<leeway::Ekf<S, 3>, S, 2>(s); }
template <class S>
void BM_ukf_airspeed_1(benchmark::State& s) { cycle<leeway::Ukf<S, 3>, S, 1>(s); }

LEEWAY_BENCH_TEMPLATE(BM_ekf_airspeed_1, float);
LEEWAY_BENCH_TEMPLATE(BM_ekf_airspeed_1, double);
LEEWAY_BENCH_TEMPLATE(BM_ekf_airspeed_2, float);
LEEWAY_BENCH_TEMPLATE(BM_ekf_airspeed_2, double);
LEEWAY_BENCH_TEMPLATE(BM_ukf_airspeed_1, float);
LEEWAY_BENCH_TEMPLATE(BM_ukf_airspeed_1, double);

}  // namespace

BENCHMARK_MAIN();

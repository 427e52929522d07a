// Core layer kernels: angle wrapping, rotations, random draws, the inverse velocity triangle.
#include "leeway/core.hpp"
#include "support/bench_support.hpp"

namespace {

template <class S>
void BM_wrap_pi(benchmark::State& state) {
  S a = S(0.1);
  for (auto _ : state) {
    a += S(2.5);  // leaves (-pi, pi] most of the time: the slow path
    benchmark::DoNotOptimize(a = leeway::wrap_pi(a));
  }
}
LEEWAY_BENCH_TEMPLATE(BM_wrap_pi, float);
LEEWAY_BENCH_TEMPLATE(BM_wrap_pi, double);

template <class S>
void BM_dcm_from_euler(benchmark::State& state) {
  leeway::Euler<S> e{S(0.1), S(0.2), S(0.3)};
  for (auto _ : state) {
    benchmark::DoNotOptimize(e);
    leeway::Matrix3<S> r = leeway::dcm_from_euler(e);
    benchmark::DoNotOptimize(r);
  }
}
LEEWAY_BENCH_TEMPLATE(BM_dcm_from_euler, float);
LEEWAY_BENCH_TEMPLATE(BM_dcm_from_euler, double);

template <class S>
void BM_heading_for_course(benchmark::State& state) {
  S course = S(0.3);
  const leeway::Vector2<S> wind(S(3), S(-4));
  leeway::CourseSolution<S> sol;
  for (auto _ : state) {
    benchmark::DoNotOptimize(course);
    const leeway::Status st = leeway::heading_for_course(course, S(16), wind, sol);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(sol);
  }
}
LEEWAY_BENCH_TEMPLATE(BM_heading_for_course, float);
LEEWAY_BENCH_TEMPLATE(BM_heading_for_course, double);

void BM_pcg32(benchmark::State& state) {
  leeway::Pcg32 g(1u);
  for (auto _ : state) benchmark::DoNotOptimize(g());
}
LEEWAY_BENCH(BM_pcg32);

template <class S>
void BM_normal(benchmark::State& state) {
  leeway::Pcg32 g(1u);
  for (auto _ : state) benchmark::DoNotOptimize(leeway::normal<S>(g));
}
LEEWAY_BENCH_TEMPLATE(BM_normal, float);
LEEWAY_BENCH_TEMPLATE(BM_normal, double);

}  // namespace

BENCHMARK_MAIN();

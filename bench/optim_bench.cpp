// One SPSA iteration, its two evaluations of f(x) = |x|^2 included, at N = 2, 10, 100 in float
// and double: leeway::Spsa through ask()/tell() (the path minimize() runs), the same through
// minimize() over 1000 iterations (per-iteration time = reported time / 1000), and a plain
// hand-written std::array SPSA as the baseline on this machine (same gains, Rademacher signs
// from one generator draw each, the textbook way).
#include <array>
#include <cmath>

#include "leeway/optim.hpp"
#include "support/bench_support.hpp"

namespace {

template <class S, int N>
S sphere(const leeway::Vector<S, N>& x) {
  return x.squaredNorm();
}

template <class S, int N>
void BM_spsa_iteration(benchmark::State& state) {
  typename leeway::Spsa<S, N>::Params p;
  p.seed = 1u;
  leeway::Spsa<S, N> opt(p);
  if (opt.reset(leeway::Vector<S, N>::Ones(), 1000000) != leeway::Status::ok) state.SkipWithError("reset");
  for (auto _ : state) {
    leeway::Status st = opt.tell(sphere<S, N>(opt.ask()));
    benchmark::DoNotOptimize(st);
    st = opt.tell(sphere<S, N>(opt.ask()));
    benchmark::DoNotOptimize(st);
  }
  benchmark::DoNotOptimize(opt.x());
  state.counters["abs_x"] = static_cast<double>(opt.x().norm());
}
LEEWAY_BENCH_TEMPLATE(BM_spsa_iteration, float, 2);
LEEWAY_BENCH_TEMPLATE(BM_spsa_iteration, float, 10);
LEEWAY_BENCH_TEMPLATE(BM_spsa_iteration, float, 100);
LEEWAY_BENCH_TEMPLATE(BM_spsa_iteration, double, 2);
LEEWAY_BENCH_TEMPLATE(BM_spsa_iteration, double, 10);
LEEWAY_BENCH_TEMPLATE(BM_spsa_iteration, double, 100);

template <class S, int N>
void BM_spsa_minimize_1000(benchmark::State& state) {
  typename leeway::Spsa<S, N>::Params p;
  p.seed = 1u;
  leeway::Spsa<S, N> opt(p);
  for (auto _ : state) {
    auto r = opt.minimize([](const leeway::Vector<S, N>& x) { return sphere<S, N>(x); },
                          leeway::Vector<S, N>::Ones(), leeway::SpsaBudget::of_iterations(1000));
    benchmark::DoNotOptimize(r);
  }
}
LEEWAY_BENCH_TEMPLATE(BM_spsa_minimize_1000, float, 2);
LEEWAY_BENCH_TEMPLATE(BM_spsa_minimize_1000, float, 10);
LEEWAY_BENCH_TEMPLATE(BM_spsa_minimize_1000, float, 100);
LEEWAY_BENCH_TEMPLATE(BM_spsa_minimize_1000, double, 2);
LEEWAY_BENCH_TEMPLATE(BM_spsa_minimize_1000, double, 10);
LEEWAY_BENCH_TEMPLATE(BM_spsa_minimize_1000, double, 100);

// The baseline: SPSA written by hand on std::array, as one would without a library.
template <class S, int N>
struct HandSpsa {
  std::array<S, static_cast<std::size_t>(N)> x{};
  leeway::Pcg32 gen{1u};
  long k = 0;
  S a = S(0.16), c = S(0.3), big_a = S(100000), alpha = S(0.602), gamma = S(0.101);

  static S f(const std::array<S, static_cast<std::size_t>(N)>& v) {
    S s = S(0);
    for (int i = 0; i < N; ++i) s += v[static_cast<std::size_t>(i)] * v[static_cast<std::size_t>(i)];
    return s;
  }
  void iterate() {
    const S ak = a / std::pow(static_cast<S>(k + 1) + big_a, alpha);
    const S ck = c / std::pow(static_cast<S>(k + 1), gamma);
    std::array<S, static_cast<std::size_t>(N)> d, xp, xm;
    for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) {
      d[i] = leeway::rademacher<S>(gen);
      xp[i] = x[i] + ck * d[i];
      xm[i] = x[i] - ck * d[i];
    }
    const S g = (f(xp) - f(xm)) / (S(2) * ck);
    for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) x[i] -= ak * g / d[i];
    ++k;
  }
};

template <class S, int N>
void BM_hand_spsa_iteration(benchmark::State& state) {
  HandSpsa<S, N> h;
  h.x.fill(S(1));
  for (auto _ : state) {
    h.iterate();
    benchmark::DoNotOptimize(h.x);
  }
}
LEEWAY_BENCH_TEMPLATE(BM_hand_spsa_iteration, float, 2);
LEEWAY_BENCH_TEMPLATE(BM_hand_spsa_iteration, float, 10);
LEEWAY_BENCH_TEMPLATE(BM_hand_spsa_iteration, float, 100);
LEEWAY_BENCH_TEMPLATE(BM_hand_spsa_iteration, double, 2);
LEEWAY_BENCH_TEMPLATE(BM_hand_spsa_iteration, double, 10);
LEEWAY_BENCH_TEMPLATE(BM_hand_spsa_iteration, double, 100);

}  // namespace

BENCHMARK_MAIN();

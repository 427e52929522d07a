// Shared helpers of leeway's Google Benchmark executables.
//
// Fixed iteration counts: LEEWAY_BENCH(fn) registers a benchmark that runs exactly
// $LEEWAY_BENCH_ITERATIONS iterations when that variable is set (Google Benchmark 1.7.1 has
// no --benchmark_min_time=Nx). bench/callgrind.sh runs a benchmark twice with two counts under
// callgrind and divides the difference of the instruction totals by the difference of the
// counts: instructions per call, with start-up and set-up cancelled out.
#pragma once

#include <cstdlib>

#include <benchmark/benchmark.h>

namespace leeway::bench {

inline void apply_env_iterations(benchmark::internal::Benchmark* b) {
  if (const char* s = std::getenv("LEEWAY_BENCH_ITERATIONS")) {
    const long long n = std::atoll(s);
    if (n > 0) b->Iterations(static_cast<benchmark::IterationCount>(n));
  }
}

}  // namespace leeway::bench

#define LEEWAY_BENCH(...) BENCHMARK(__VA_ARGS__)->Apply(::leeway::bench::apply_env_iterations)
#define LEEWAY_BENCH_TEMPLATE(...) BENCHMARK_TEMPLATE(__VA_ARGS__)->Apply(::leeway::bench::apply_env_iterations)

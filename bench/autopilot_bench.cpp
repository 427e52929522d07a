// Autopilot layer: one cycle of the horizontal position filter (autopilot/position_filter.hpp):
// set the model velocity, predict over 0.1 s, fuse a GNSS fix (gated position, then velocity).
// The aircraft flies a 16 m-radius circle once every 64 cycles (15.7 m/s), the model velocity
// is off by (0.5, -0.3) m/s, the fixes carry a fixed pseudo-random noise of about 1 m.
#include <cmath>

#include "leeway/autopilot/position_filter.hpp"
#include "leeway/core/random.hpp"
#include "support/bench_support.hpp"

namespace {

using leeway::Status;
using leeway::Vector2;

constexpr int kTable = 64;

template <class S>
struct Orbit {
  Vector2<S> fix[kTable];
  Vector2<S> velocity[kTable];
  Vector2<S> model[kTable];
  Orbit() {
    leeway::Pcg32 rng(7);
    const S radius = S(16), omega = leeway::two_pi<S> / (S(kTable) * S(0.1f));
    for (int i = 0; i < kTable; ++i) {
      const S t = S(i) * S(0.1f), angle = omega * t;
      const Vector2<S> p(radius * std::cos(angle), radius * std::sin(angle));
      velocity[i] = Vector2<S>(-radius * omega * std::sin(angle), radius * omega * std::cos(angle));
      model[i] = velocity[i] - Vector2<S>(S(0.5f), S(-0.3f));
      fix[i] = p + Vector2<S>(leeway::normal<S>(rng), leeway::normal<S>(rng));
    }
  }
};

template <class S>
void BM_position_filter_cycle(benchmark::State& state) {
  static const Orbit<S> orbit;
  leeway::PositionFilter<S> f;
  if (f.set_params(typename leeway::PositionFilter<S>::Params{}) != Status::ok) std::abort();
  if (f.init(orbit.fix[0]) != Status::ok) std::abort();
  int i = 1, failures = 0;
  for (auto _ : state) {
    (void)f.set_model_velocity(orbit.model[i]);
    failures += f.predict(S(0.1f)) != Status::ok;
    failures += f.update_gnss(orbit.fix[i], orbit.velocity[i]) != Status::ok;
    i = (i + 1) & (kTable - 1);
    benchmark::DoNotOptimize(f);
  }
  if (failures != 0) state.SkipWithError("a position filter call was rejected");
}

}  // namespace

LEEWAY_BENCH_TEMPLATE(BM_position_filter_cycle, float);
LEEWAY_BENCH_TEMPLATE(BM_position_filter_cycle, double);

BENCHMARK_MAIN();

// The WindEkf's airspeed scale in closed loop, against the simulated truth: the Pitot reads
// (1 + scale_error) x true airspeed + offset (PX4-class sensors: 5 % and 0.3 m/s), so the true
// scale k = reading / true airspeed is 1.05 + 0.3 / V at the true airspeed V of each step.
// Flown on NPFG with the WindEkf (leeway's defaults) as the wind source, seeds 1-20 of each
// scenario; the estimate is compared with the truth after every accepted autopilot step.
#include <algorithm>
#include <cmath>
#include <string>

#include <catch2/catch.hpp>

#include "runner.hpp"
#include "scenario.hpp"

using namespace leeway;
using namespace leeway::loop;

namespace {

struct ScaleTrack {
  double worst_sigmas = 0;  ///< max |k - k_true| / sd over the flight
  double worst_error = 0;   ///< max |k - k_true| after the first learned turn
  double end_error = 0;     ///< k - k_true at the end
  int learned = 0;          ///< steps at which the scale changed (turns learned)
  int beyond3 = 0;          ///< of those, the ones after which |k - k_true| > 3 sd
  int reinits = 0;
};

ScaleTrack fly(const std::string& scenario, std::uint64_t seed) {
  const Scenario sc = make_scenario(scenario);
  const double k_nominal = 1.0 + sc.plant.sensors.pitot.scale_error;
  const double offset = sc.plant.sensors.pitot.offset;
  ScaleTrack tr;
  double last_k = std::numeric_limits<double>::quiet_NaN();
  RunConfig cfg{scenario, GuidanceLaw::npfg, WindSource::wind_ekf, seed};
  cfg.observe = [&](const LoopAutopilot& ap, const SimPlant& plant) {
    const WindEkf<double>& f = ap.wind_ekf();
    if (!f.initialized()) return;
    const double k_true = k_nominal + offset / plant.truth().airspeed;
    const double e = f.scale() - k_true;
    tr.worst_sigmas = std::max(tr.worst_sigmas, std::abs(e) / std::sqrt(f.covariance()(2, 2)));
    if (last_k == last_k && f.scale() != last_k) {
      ++tr.learned;
      if (std::abs(e) > 3.0 * std::sqrt(f.covariance()(2, 2))) ++tr.beyond3;
    }
    if (tr.learned > 0) tr.worst_error = std::max(tr.worst_error, std::abs(e));
    tr.end_error = e;
    tr.reinits = f.reinit_count();
    last_k = f.scale();
  };
  (void)run(sc, cfg);
  return tr;
}

}  // namespace

TEST_CASE("WindEkf scale in closed loop: beyond 3 sigma of the true scale within the binomial margin, never "
          "re-initialized",
          "[loop][wind_ekf][scale]") {
  // With an honest variance each learned turn leaves |k - k_true| / sd standard normal, beyond 3
  // with probability 0.27 %; over the ~100 turns of 20 flights the largest is about 3, so "within
  // 3 sigma on every seed" would hold or fail by chance (it measured 2.95 on one compiler and
  // 3.18 on another). Asserted instead, per scenario: at most 3 of the learned turns beyond 3
  // sigma (the binomial 99.9 % bound for p = 0.27 % over 100 is 2; one more for the variance
  // being an estimate).
  for (const char* scenario : {"strong", "gentle", "crosswind", "gust-front"}) {
    double worst_sigmas = 0, worst_error = 0, worst_end = 0;
    int turns = 0, beyond = 0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      const ScaleTrack tr = fly(scenario, seed);
      INFO(scenario << " seed " << seed << ": worst " << tr.worst_sigmas << " sigma, worst error " << tr.worst_error
                    << ", end error " << tr.end_error << ", turns learned " << tr.learned);
      CHECK(tr.reinits == 0);
      // At least one turn learned: a turn-around that turns the heading by much less than
      // 180 deg (in a crosswind, 180 deg less twice the crab angle) does not close a window.
      CHECK(tr.learned >= 1);
      turns += tr.learned;
      beyond += tr.beyond3;
      worst_sigmas = std::max(worst_sigmas, tr.worst_sigmas);
      worst_error = std::max(worst_error, tr.worst_error);
      worst_end = std::max(worst_end, std::abs(tr.end_error));
    }
    INFO(scenario << ": " << beyond << " of " << turns << " learned turns beyond 3 sigma");
    CHECK(beyond <= 3);
    // Reported, not asserted: the worst over the flights, the scale's error after the first
    // learned turn and at the end (docs/wind_sources.md: one turn measures k to about
    // sigma_u / V, so a survey of a few turn-arounds cannot reach 0.05 in moderate turbulence).
    WARN(scenario << ", seeds 1-20: " << beyond << " of " << turns << " learned turns beyond 3 sigma; worst "
                  << worst_sigmas << " sigma, worst error after the first turn " << worst_error
                  << ", worst end error " << worst_end);
  }
}

// The closed-loop benchmark: Monte Carlo over seeds of every scenario x guidance law x wind
// source, on all cores; writes a markdown table (mean and 95% confidence interval) that the
// README quotes.
//
//   bench_closed_loop [--seeds 100] [--out FILE.md] [--scenario NAME ...] [--quick]
//
// --quick (CI): 2 seeds per cell, every cell run twice; fails (exit 1) on any non-finite value,
// any rejected autopilot step or any difference between the two runs (determinism).
#include <chrono>
#include <cmath>
#include <thread>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "monte_carlo.hpp"

using namespace leeway;
using namespace leeway::loop;

int main(int argc, char** argv) {
  CLI::App app{"Closed-loop Monte Carlo benchmark of leeway's wind sources and guidance laws"};
  int seeds = 100;
  std::string out;
  std::vector<std::string> scenarios;
  bool quick = false;
  app.add_option("--seeds", seeds, "seeds per cell")->check(CLI::Range(1, 100000));
  app.add_option("--out", out, "markdown file to write");
  app.add_option("--scenario", scenarios, "scenarios (default: all)")->check(CLI::IsMember(scenario_names()));
  app.add_flag("--quick", quick, "CI mode: few seeds, determinism and finiteness only");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "bench_closed_loop: %s\n", e.what());
    return 2;
  }
  if (scenarios.empty()) scenarios = scenario_names();
  if (quick) seeds = 2;

  std::vector<RunConfig> configs;
  for (const auto& s : scenarios) {
    for (GuidanceLaw g : all_guidance_laws()) {
      for (WindSource w : all_wind_sources()) configs.push_back(RunConfig{s, g, w, 1});
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto progress = [](std::size_t done, std::size_t total) {
    if (done % 50 == 0 || done == total) std::fprintf(stderr, "\r%zu/%zu runs", done, total);
    if (done == total) std::fprintf(stderr, "\n");
  };
  const auto cells = run_cells(configs, seeds, 1, 0, progress);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  int failures = 0;
  if (quick) {
    const auto again = run_cells(configs, seeds, 1, 0);
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const auto& a = cells[c];
      const auto& b = again[c];
      bool same = true;
      for (std::size_t i = 0; i < a.per_run.size(); ++i) {
        same = same && a.per_run[i].cross_track_true.mean_abs == b.per_run[i].cross_track_true.mean_abs &&
               a.per_run[i].wind_error.rms == b.per_run[i].wind_error.rms && a.per_run[i].distance == b.per_run[i].distance;
      }
      const bool finite = a.non_finite == 0 && std::isfinite(a.deviation_true.mean) && std::isfinite(a.wind_rms.mean);
      if (!same || !finite || a.rejections != 0) {
        ++failures;
        std::fprintf(stderr, "FAIL %s %s %s: %s%s%s\n", a.config.scenario.c_str(), to_string(a.config.guidance),
                     to_string(a.config.wind), same ? "" : "not deterministic ", finite ? "" : "non-finite ",
                     a.rejections ? "rejected steps" : "");
      }
    }
  }

  std::ostringstream md;
  md << "| scenario | guidance | wind source | deviation, true [m] | deviation, own [m] | altitude RMS [m] | wind error RMS [m/s] |\n";
  md << "|---|---|---|---:|---:|---:|---:|\n";
  char buf[512];
  for (const auto& c : cells) {
    std::snprintf(buf, sizeof buf, "| %s | %s | %s | %.2f +- %.2f | %.2f +- %.2f | %.2f | %.2f |%s\n",
                  c.config.scenario.c_str(), to_string(c.config.guidance), to_string(c.config.wind),
                  c.deviation_true.mean, c.deviation_true.ci95, c.deviation_own.mean, c.deviation_own.ci95,
                  c.altitude_rms.mean, c.wind_rms.mean, c.unfinished ? " (time cap hit)" : "");
    md << buf;
  }
  std::snprintf(buf, sizeof buf,
                "\n%d seeds per cell (seeds 1-%d), %zu runs in %.0f s on %u threads. Deviation: mean |cross-track| on the "
                "survey lines (excluding turn-arounds and 10 s after each switch), mean over seeds +- 95%% CI.\n",
                seeds, seeds, configs.size() * static_cast<std::size_t>(seeds), seconds,
                std::max(1u, std::thread::hardware_concurrency()));
  md << buf;
  std::fputs(md.str().c_str(), stdout);
  if (!out.empty()) {
    std::ofstream f(out);
    if (!f) {
      std::fprintf(stderr, "bench_closed_loop: cannot write %s\n", out.c_str());
      return 2;
    }
    f << md.str();
  }
  if (quick) std::printf("%s: %d cells, %d failed\n", failures ? "FAILED" : "ok", static_cast<int>(cells.size()), failures);
  return failures ? 1 : 0;
}

// The closed-loop benchmark: Monte Carlo over seeds of every scenario x guidance law x wind
// source (or the ones named), on all cores; prints a markdown table (mean and 95% confidence
// interval) that docs/results.md quotes, and with --out writes it as closed_loop.md and
// closed_loop.csv into that folder (docs/tools.md).
//
// --quick (CI): 2 seeds per cell, every cell run twice; fails (exit 1) on any non-finite value,
// any rejected autopilot step or any difference between the two runs (determinism).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "csv.hpp"
#include "monte_carlo.hpp"

using namespace leeway;
using namespace leeway::loop;

namespace {
constexpr const char* kTool = "bench_closed_loop";

std::string estimate_text(const Estimate& e) { return format_fixed(e.mean, 2) + " +- " + format_fixed(e.ci95, 2); }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Closed-loop Monte Carlo benchmark of leeway's wind sources and guidance laws (docs/tools.md)"};
  std::vector<std::string> scenarios = scenario_names(), guidance = cli::guidance_names(), winds = cli::wind_names();
  int seeds = 100;
  std::uint64_t first_seed = 1;
  unsigned threads = 0;
  std::string out;
  bool quick = false;
  cli::add_names(app, "--scenario", scenarios, scenario_names(), "scenarios");
  cli::add_names(app, "--guidance", guidance, cli::guidance_names(), "guidance laws");
  cli::add_names(app, "--wind", winds, cli::wind_names(), "wind sources");
  auto* seeds_option = cli::add_seeds(app, seeds);
  cli::add_first_seed(app, first_seed);
  cli::add_threads(app, threads);
  cli::add_out(app, out, "folder for closed_loop.md and closed_loop.csv, created if missing (default: none, stdout only)");
  app.add_flag("--quick", quick, "CI mode: 2 seeds (unless --seeds is given), every cell run twice; exit 1 on a "
                                 "non-finite value, a rejected step or a difference between the two runs");
  if (const int rc = cli::parse(app, argc, argv, kTool); rc >= 0) return rc;
  if (quick && seeds_option->count() == 0) seeds = 2;

  std::vector<RunConfig> configs;
  for (const auto& s : scenarios) {
    for (GuidanceLaw g : cli::to_guidance(guidance)) {
      for (WindSource w : cli::to_wind(winds)) configs.push_back(table_config(s, g, w, first_seed));
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  cli::Progress progress("runs");
  const auto cells = run_cells(configs, seeds, first_seed, threads, std::ref(progress));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  int failures = 0;
  if (quick) {
    cli::Progress again_progress("runs (determinism check)");
    const auto again = run_cells(configs, seeds, first_seed, threads, std::ref(again_progress));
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
  std::vector<std::vector<std::string>> rows;
  for (const auto& c : cells) {
    md << "| " << c.config.scenario << " | " << to_string(c.config.guidance) << " | " << wind_source_label(c.config.wind)
       << " | " << estimate_text(c.deviation_true) << " | " << estimate_text(c.deviation_own) << " | "
       << format_fixed(c.altitude_rms.mean, 2) << " | " << format_fixed(c.wind_rms.mean, 2) << " |"
       << (c.unfinished ? " (time cap hit)" : "") << "\n";
    rows.push_back({c.config.scenario, to_string(c.config.guidance), to_string(c.config.wind), std::to_string(c.runs),
                    format_general(c.deviation_true.mean, 6), format_general(c.deviation_true.ci95, 6),
                    format_general(c.deviation_own.mean, 6), format_general(c.deviation_own.ci95, 6),
                    format_general(c.altitude_rms.mean, 6), format_general(c.wind_rms.mean, 6),
                    std::to_string(c.unfinished)});
  }
  md << "\n" << seeds << " seeds per cell (seeds " << first_seed << "-" << first_seed + static_cast<std::uint64_t>(seeds) - 1
     << "), " << configs.size() * static_cast<std::size_t>(seeds) << " runs in " << format_fixed(seconds, 0) << " s on "
     << threads << " threads. Deviation: mean |cross-track| on the survey lines (excluding turn-arounds and 10 s after "
        "each switch), mean over seeds +- 95% CI.\n";
  std::fputs(md.str().c_str(), stdout);
  if (!out.empty() &&
      cli::write_tables(out, "closed_loop", md.str(),
                        {"scenario_name", "guidance_name", "wind_name", "runs_count", "deviation_true_mean_m",
                         "deviation_true_ci95_m", "deviation_own_mean_m", "deviation_own_ci95_m", "altitude_rms_mean_m",
                         "wind_error_rms_mean_mps", "unfinished_count"},
                        rows, kTool) != 0) {
    return 1;
  }
  if (quick) std::printf("%s: %d cells, %d failed\n", failures ? "FAILED" : "ok", static_cast<int>(cells.size()), failures);
  return failures ? 1 : 0;
}

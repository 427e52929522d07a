// fixed_wing_loop: the main demo. Flies survey scenarios with each wind source and guidance
// law over several seeds, prints a table like the paper's (mean deviation from the route per
// configuration, own and true, and the paired difference with px4_ekf2 on the same guidance
// law and seed, the EKF2-like wind stock PX4 flies NPFG with; a reduced filter, not checked
// against EKF2's own outputs; the line capture, the whole route: results_table.hpp), and
// writes into --out (docs/tools.md):
//   results_<scenario>.md / .csv              the table
//   <scenario>_<guidance>_<wind>_seed<S>.csv  the 10 Hz log of each logged run (--log-seeds)
//   <scenario>_<guidance>_<wind>_seed<S>.ulg  the same run as a PX4 ULog (--ulog)
//   <scenario>_<guidance>_seed<S>_route.svg   the route and one flown track (first seed)
//   <scenario>_<guidance>_seed<S>_xtrack.svg  cross-track error, one panel per wind source
//   <scenario>_<guidance>_seed<S>_wind.svg    the true wind and each estimate's error
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "cli.hpp"
#include "csv.hpp"
#include "monte_carlo.hpp"
#include "plots.hpp"
#include "results_table.hpp"
#include "run_log.hpp"
#include "svg.hpp"
#include "ulog_writer.hpp"

using namespace leeway;
using namespace leeway::loop;

namespace {
constexpr const char* kTool = "fixed_wing_loop";

// The table of one scenario as markdown (what stdout shows) and as CSV rows (results_table.hpp).
std::string markdown_table(const Scenario& sc, const std::vector<CellResult>& cells, int seeds, std::uint64_t first) {
  std::string md = "scenario " + sc.name + ": " + sc.description + "\n" + std::to_string(seeds) +
                   " run(s) per configuration, seeds " + std::to_string(first) + ".." +
                   std::to_string(first + static_cast<std::uint64_t>(seeds) - 1) + "\n\n";
  md += results_markdown_header(false);
  for (const auto& c : cells) {
    if (c.config.scenario == sc.name) md += results_markdown_row(cells, c, false);
  }
  md += "\n" + results_footer(format_general(sc.settle_time, 6) + " s");
  return md;
}

std::vector<std::vector<std::string>> table_rows(const std::string& scenario, const std::vector<CellResult>& cells) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& c : cells) {
    if (c.config.scenario == scenario) rows.push_back(results_row(cells, c));
  }
  return rows;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Fly survey scenarios in wind with each wind source and guidance law over several seeds; print the "
               "paper-style table and write it, the run logs and the plots into --out (docs/tools.md)"};
  std::vector<std::string> scenarios{"gentle"}, guidance = cli::guidance_names(), winds = cli::wind_names();
  int seeds = 10, log_seeds = 1;
  std::uint64_t first_seed = 1;
  unsigned threads = 0;
  std::string out = "fixed_wing_loop_out";
  cli::add_names(app, "--scenario", scenarios, scenario_names(), "scenarios");
  cli::add_names(app, "--guidance", guidance, cli::guidance_names(), "guidance laws");
  cli::add_names(app, "--wind", winds, cli::wind_names(), "wind sources");
  cli::add_seeds(app, seeds);
  cli::add_first_seed(app, first_seed);
  app.add_option("--log-seeds", log_seeds,
                 "how many seeds, from the first, get a CSV log per configuration, 0..N (default: 1); the plots show "
                 "the first seed")
      ->type_name("K")
      ->check(CLI::Range(0, 1000000));
  bool ulog = false;
  app.add_flag("--ulog", ulog,
               "also write each logged run as a PX4 ULog, <scenario>_<guidance>_<wind>_seed<S>.ulg (docs/tools.md)");
  cli::add_threads(app, threads);
  auto* out_option = cli::add_out(app, out, "output folder, created if missing");
  if (const int rc = cli::parse(app, argc, argv, kTool); rc >= 0) return rc;
  if (log_seeds > seeds) {
    std::fprintf(stderr, "%s: --log-seeds %d is more than --seeds %d\n", kTool, log_seeds, seeds);
    return cli::kUsageError;
  }
  if (out_option->count() == 0) {
    if (const int rc = cli::require_directory(out, kTool); rc >= 0) return rc;
  }

  try {
    const std::vector<GuidanceLaw> laws = cli::to_guidance(guidance);
    const std::vector<WindSource> sources = cli::to_wind(winds);
    std::vector<RunConfig> configs;
    for (const auto& s : scenarios) {
      for (GuidanceLaw g : laws) {
        for (WindSource w : sources) configs.push_back(table_config(s, g, w, first_seed));
      }
    }
    cli::Progress progress("runs");
    const auto cells = run_cells(configs, seeds, first_seed, threads, std::ref(progress), log_seeds);

    std::size_t logs = 0, plots = 0;
    for (const auto& name : scenarios) {
      const Scenario sc = make_scenario(name);
      const std::string md = markdown_table(sc, cells, seeds, first_seed);
      std::fputs(md.c_str(), stdout);
      std::fputs("\n", stdout);
      if (cli::write_tables(out, "results_" + name, md, results_columns(), table_rows(name, cells), kTool) != 0) return 1;
      for (GuidanceLaw g : laws) {
        std::vector<PlotRun> runs;
        for (const auto& c : cells) {
          if (c.config.scenario != name || c.config.guidance != g) continue;
          for (std::size_t k = 0; k < c.logs.size(); ++k) {
            const std::string stem = out + "/" + run_name(name, g, c.config.wind, first_seed + k);
            write_run_log(stem + ".csv", c.logs[k]);
            ++logs;
            if (ulog) {
              write_run_ulog(stem + ".ulg", UlogRun{&sc, g, c.config.wind, first_seed + k}, c.logs[k]);
              ++logs;
            }
          }
          if (!c.logs.empty()) runs.push_back(PlotRun{c.config.wind, &c.logs.front()});
        }
        if (runs.empty()) continue;
        std::string stem = out;
        stem.append("/").append(name).append("_").append(to_string(g)).append("_seed").append(std::to_string(first_seed));
        const PlotRun* shown = &runs.front();
        for (const auto& r : runs) {
          if (r.wind == kBaselineWindSource) shown = &r;
        }
        write_svg(stem + "_route.svg", route_figure(sc, g, first_seed, *shown));
        write_svg(stem + "_xtrack.svg", cross_track_figure(sc, g, first_seed, runs));
        write_svg(stem + "_wind.svg", wind_figure(sc, g, first_seed, runs));
        plots += 3;
      }
    }
    std::fprintf(stderr, "%s: wrote %zu log(s) and %zu plot(s) into %s\n", kTool, logs, plots, out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", kTool, e.what());
    return 1;
  }
  return 0;
}

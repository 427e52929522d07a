// fixed_wing_loop: the main demo. Flies a survey scenario with each wind source and each
// guidance law over several seeds, prints a table like the paper's (mean deviation from the
// route per configuration, and its change against the air-data WindEkf on the same guidance
// law, which is what stock PX4 flies), and writes into the output folder:
//   route_<guidance>.svg   the route with the flown tracks of every wind source (first seed)
//   timeline_<guidance>.svg cross-track error and wind estimate over time (first seed)
//   run_<guidance>_<wind>.csv  the 10 Hz log of each first-seed run
//
//   fixed_wing_loop [--scenario gentle] [--guidance l1,vector_field] [--wind none,...]
//                   [--seed 1] [--runs 10] [--out DIR]
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "csv.hpp"
#include "monte_carlo.hpp"
#include "svg.hpp"

using namespace leeway;
using namespace leeway::loop;

namespace {
std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

const char* kColors[] = {"#7f7f7f", "#2ca02c", "#1f77b4", "#d62728", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2"};
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Fly a survey in wind with each wind source and guidance law; print the paper-style table"};
  std::string scenario = "gentle", guidance_list, wind_list, out_dir = "fixed_wing_loop_out";
  std::uint64_t seed = 1;
  int runs = 10;
  std::string names;
  for (const auto& n : scenario_names()) names += (names.empty() ? "" : ", ") + n;
  app.add_option("--scenario", scenario, "scenario: " + names)->check(CLI::IsMember(scenario_names()));
  app.add_option("--guidance", guidance_list, "comma-separated guidance laws (default: all)");
  app.add_option("--wind", wind_list, "comma-separated wind sources (default: all)");
  app.add_option("--seed", seed, "first seed");
  app.add_option("--runs", runs, "Monte Carlo runs (seeds) per configuration")->check(CLI::Range(1, 100000));
  app.add_option("--out", out_dir, "output folder (created if missing)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "fixed_wing_loop: %s\n", e.what());
    return 2;
  }

  std::vector<GuidanceLaw> laws;
  std::vector<WindSource> winds;
  try {
    if (guidance_list.empty()) laws = all_guidance_laws();
    for (const auto& g : split_list(guidance_list)) laws.push_back(parse_guidance(g));
    if (wind_list.empty()) winds = all_wind_sources();
    for (const auto& w : split_list(wind_list)) winds.push_back(parse_wind_source(w));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fixed_wing_loop: %s\n", e.what());
    return 2;
  }
  if (laws.empty() || winds.empty()) {
    std::fprintf(stderr, "fixed_wing_loop: empty --guidance or --wind list\n");
    return 2;
  }

  try {
    std::filesystem::create_directories(out_dir);
    const Scenario sc = make_scenario(scenario);
    std::printf("scenario %s: %s\n%d run(s) per configuration, seeds %llu..%llu\n\n", sc.name.c_str(),
                sc.description.c_str(), runs, static_cast<unsigned long long>(seed),
                static_cast<unsigned long long>(seed + static_cast<std::uint64_t>(runs) - 1));
    std::vector<RunConfig> configs;
    for (GuidanceLaw g : laws) {
      for (WindSource w : winds) configs.push_back(RunConfig{scenario, g, w, seed});
    }
    const auto cells = run_cells(configs, runs, seed, 0, [&](std::size_t done, std::size_t total) {
      if (total > 40 && (done % 20 == 0 || done == total)) std::fprintf(stderr, "\r%zu/%zu runs", done, total);
      if (total > 40 && done == total) std::fprintf(stderr, "\n");
    });

    std::printf("| guidance | wind source | mean deviation, true position [m] | mean deviation, own position [m] | vs %s, true | altitude RMS [m] | wind error RMS [m/s] |\n",
                to_string(kBaselineWindSource));
    std::printf("|---|---|---:|---:|---:|---:|---:|\n");
    for (const auto& c : cells) {
      const CellResult* base = nullptr;
      for (const auto& b : cells) {
        if (b.config.guidance == c.config.guidance && b.config.wind == kBaselineWindSource) base = &b;
      }
      std::string change = "";
      if (base != nullptr && base != &c && base->deviation_true.mean > 0) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%+.0f%%", 100.0 * (c.deviation_true.mean / base->deviation_true.mean - 1.0));
        change = buf;
      } else if (base == &c) {
        change = "baseline";
      }
      std::printf("| %s | %s | %.2f +- %.2f | %.2f +- %.2f | %s | %.2f | %.2f |\n", to_string(c.config.guidance),
                  to_string(c.config.wind), c.deviation_true.mean, c.deviation_true.ci95, c.deviation_own.mean,
                  c.deviation_own.ci95, change.c_str(), c.altitude_rms.mean, c.wind_rms.mean);
    }
    std::printf("\n(+- is the 95%% confidence interval over seeds; deviation = mean |cross-track| on the survey lines,\n"
                "excluding the turn-arounds and %.0f s after each switch)\n\n", sc.settle_time);

    // Plots and logs of the first seed.
    for (GuidanceLaw g : laws) {
      Figure route;
      route.title = sc.name + ", " + to_string(g) + ": route and flown tracks (seed " + std::to_string(seed) + ")";
      route.x_label = "east [m]";
      route.equal_axes = true;
      route.panels.resize(1);
      route.panels[0].y_label = "north [m]";
      Series plan{"route", {}, {}, "#000000", true};
      for (int i = 0; i < sc.mission.count; ++i) {
        const auto& s = sc.mission.segments[i];
        const int pieces = s.kind == SurveySegment<double>::Kind::line ? 1 : 24;
        for (int k = 0; k <= pieces; ++k) {
          const double f = double(k) / pieces;
          Vector2<double> p = s.kind == SurveySegment<double>::Kind::line
                                  ? Vector2<double>(s.line.a + f * (s.line.b - s.line.a))
                                  : s.arc.point_at(s.arc.start_angle + s.arc.orbit.direction * f * s.arc.sweep);
          plan.x.push_back(p(1));
          plan.y.push_back(p(0));
        }
      }
      route.panels[0].series.push_back(plan);
      Figure timeline;
      timeline.title = sc.name + ", " + to_string(g) + ": cross-track error and wind estimate (seed " + std::to_string(seed) + ")";
      timeline.x_label = "time [s]";
      timeline.panels.resize(3);
      timeline.panels[0].y_label = "cross-track, true [m]";
      timeline.panels[1].y_label = "wind north [m/s]";
      timeline.panels[2].y_label = "wind east [m/s]";
      std::size_t color = 0;
      bool truth_drawn = false;
      for (WindSource w : winds) {
        std::vector<LogRow> log;
        (void)run(RunConfig{scenario, g, w, seed}, &log);
        const std::string c = kColors[color++ % 8];
        Series track{to_string(w), {}, {}, c, false}, xt{to_string(w), {}, {}, c, false};
        Series wn{to_string(w), {}, {}, c, false}, we{to_string(w), {}, {}, c, false};
        std::vector<std::vector<double>> rows;
        for (const auto& r : log) {
          track.x.push_back(r.east);
          track.y.push_back(r.north);
          xt.x.push_back(r.t);
          xt.y.push_back(r.imaging ? r.xtrack_true : std::numeric_limits<double>::quiet_NaN());
          wn.x.push_back(r.t);
          wn.y.push_back(r.wind_n);
          we.x.push_back(r.t);
          we.y.push_back(r.wind_e);
          rows.push_back({r.t, r.north, r.east, r.alt, r.own_north, r.own_east, r.xtrack_true, r.xtrack_own, r.roll_cmd,
                          r.airspeed_cmd, r.wind_n, r.wind_e, r.wind_d, r.true_wind_n, r.true_wind_e, r.true_wind_d,
                          double(r.segment), double(r.imaging)});
        }
        if (!truth_drawn) {
          Series tn{"true wind", {}, {}, "#000000", true}, te{"true wind", {}, {}, "#000000", true};
          for (const auto& r : log) {
            tn.x.push_back(r.t), tn.y.push_back(r.true_wind_n);
            te.x.push_back(r.t), te.y.push_back(r.true_wind_e);
          }
          timeline.panels[1].series.push_back(tn);
          timeline.panels[2].series.push_back(te);
          truth_drawn = true;
        }
        route.panels[0].series.push_back(track);
        timeline.panels[0].series.push_back(xt);
        timeline.panels[1].series.push_back(wn);
        timeline.panels[2].series.push_back(we);
        write_csv(out_dir + "/run_" + to_string(g) + "_" + to_string(w) + ".csv",
                  {"t_s", "north", "east", "alt", "own_north", "own_east", "xtrack_true", "xtrack_own", "roll_cmd",
                   "airspeed_cmd", "wind_n", "wind_e", "wind_d", "true_wind_n", "true_wind_e", "true_wind_d", "segment",
                   "imaging"},
                  rows);
      }
      write_svg(out_dir + "/route_" + std::string(to_string(g)) + ".svg", route);
      write_svg(out_dir + "/timeline_" + std::string(to_string(g)) + ".svg", timeline);
    }
    std::printf("wrote route_*.svg, timeline_*.svg and run_*.csv into %s\n", out_dir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fixed_wing_loop: %s\n", e.what());
    return 2;
  }
  return 0;
}

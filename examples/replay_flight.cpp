// replay_flight: runs leeway's wind estimators over a real flight log and scores them without
// ground truth (how well each wind predicts the GNSS ground velocity H seconds ahead), beside
// the autopilot's own estimate, zero wind and low-passes of the raw triangle.
//
//   replay_flight FILE.csv --out DIR [--mapping alfa|px4] [--horizon 1 --horizon 10]
//
// Writes DIR/<flight>_estimates.csv (every estimator's wind at every sample; the 3-D triangle's
// also down) and DIR/<flight>_wind.svg (our wind north and east against the autopilot's), and
// prints the score table. Errors (missing file, column or bad value): one line on stderr, exit code 2.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "csv.hpp"
#include "flight_log.hpp"
#include "svg.hpp"
#include "wind_replay.hpp"

using namespace leeway::loop;

int main(int argc, char** argv) {
  CLI::App app{"Replay leeway's wind estimators over a real flight and score them without ground truth"};
  std::string file, out_dir, mapping = "alfa";
  std::vector<double> horizons{1.0, 10.0};
  app.add_option("file", file, "flight log (ALFA CSV, or one ulog2csv topic CSV for --mapping px4)")->required();
  app.add_option("--out", out_dir, "output folder (created if missing)")->required();
  app.add_option("--mapping", mapping, "column mapping of the log")->check(CLI::IsMember({"alfa", "px4"}));
  app.add_option("--horizon", horizons, "prediction horizons H [s]")->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "replay_flight: %s\n", e.what());
    return 2;
  }

  try {
    const FlightLog f = load_flight(file, mapping);
    std::filesystem::create_directories(out_dir);
    const std::vector<WindTrack> tracks = all_estimators(f);

    std::printf("%s: %zu samples at %.1f Hz, airspeed sensor: %s\n\n", f.name.c_str(), f.size(), 1.0 / f.dt,
                f.has_airspeed ? "yes" : "no");
    std::printf("| estimate |");
    for (double h : horizons) std::printf(" H = %g s [m/s] |", h);
    std::printf(" RMS vs autopilot [m/s] |\n|---|");
    for (std::size_t k = 0; k < horizons.size(); ++k) std::printf("---:|");
    std::printf("---:|\n");
    const WindTrack* ap = nullptr;
    for (const auto& w : tracks) {
      if (w.key == "autopilot") ap = &w;
    }
    for (const auto& w : tracks) {
      std::printf("| %s |", w.label.c_str());
      for (double h : horizons) std::printf(" %.2f |", prediction_score(f, w, h).rms);
      if (ap != nullptr && &w != ap) {
        std::printf(" %.2f |\n", rms_difference(f, w, *ap).rms);
      } else {
        std::printf(" |\n");
      }
    }
    std::printf("\nscored pairs: %zu at H = %g s (rows with fault == 0 and airspeed above 5 m/s)\n",
                prediction_score(f, tracks.front(), horizons.back()).pairs, horizons.back());

    std::vector<std::string> header{"t_s"};
    for (const auto& w : tracks) {
      header.push_back(w.key + "_n");
      header.push_back(w.key + "_e");
      if (!w.d.empty()) header.push_back(w.key + "_d");
    }
    std::vector<std::vector<double>> rows(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) {
      rows[i].push_back(f.t[i]);
      for (const auto& w : tracks) {
        rows[i].push_back(w.n[i]);
        rows[i].push_back(w.e[i]);
        if (!w.d.empty()) rows[i].push_back(w.d[i]);
      }
    }
    const std::string base = (std::filesystem::path(out_dir) / f.name).string();
    write_csv(base + "_estimates.csv", header, rows);

    static const char* colors[] = {"#000000", "#999999", "#d62728", "#2ca02c", "#1f77b4", "#9467bd", "#ff7f0e", "#8c564b"};
    Figure fig;
    fig.title = f.name + ": wind estimates (toward), leeway vs the autopilot";
    fig.x_label = "time [s]";
    fig.panels.resize(2);
    fig.panels[0].y_label = "wind north [m/s]";
    fig.panels[1].y_label = "wind east [m/s]";
    std::size_t c = 0;
    for (const auto& w : tracks) {
      if (w.key == "zero" || w.key.rfind("triangle", 0) == 0) continue;  // zero is flat; raw triangles are noise
      for (int p = 0; p < 2; ++p) {
        Series s{w.label, f.t, p == 0 ? w.n : w.e, colors[c % 8], w.key == "autopilot"};
        fig.panels[static_cast<std::size_t>(p)].series.push_back(std::move(s));
      }
      ++c;
    }
    write_svg(base + "_wind.svg", fig);
    std::printf("wrote %s_estimates.csv and %s_wind.svg\n", base.c_str(), base.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "replay_flight: %s\n", e.what());
    return 2;
  }
  return 0;
}

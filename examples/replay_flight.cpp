// replay_flight: runs leeway's wind estimators over a real flight log and scores them without
// ground truth (how well each wind predicts the GNSS ground velocity H seconds ahead), beside
// the autopilot's own estimate, zero wind and low-passes of the raw triangle.
//
//   replay_flight FILE.csv|FILE.ulg --out DIR [--mapping alfa|px4|ulog] [--horizon 1,10] [--max-age 1] [--max-gap 1]
//
// A file ending in .ulg is read with the ulog mapping unless --mapping says otherwise; the px4
// and ulog mappings print the topic and instance each signal was read from, one line each.
//
// A missing or non-finite cell is a missing sample: it takes the latest valid sample at most
// --max-age seconds old, else the estimators skip what needs it; a gap above --max-gap seconds
// ends a scoring segment; the table's header says what was missing (docs/replay.md).
// Writes DIR/<flight>_estimates.csv (every estimator's wind at every sample, columns
// <estimator>_n_mps, _e_mps and for the 3-D triangle _d_mps), DIR/<flight>_wind.svg (our
// wind north and east against the autopilot's, in the colours of the closed-loop plots) and
// DIR/<flight>_scores.md / .csv (the score table it prints; docs/tools.md). Errors (missing file
// or column, a value that is no number, time that does not increase, a horizon shorter than the
// step, longer than the flight or with too few scorable pairs, unwritable --out): one line on
// stderr, exit code 2, nothing written.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cli.hpp"
#include "csv.hpp"
#include "flight_log.hpp"
#include "plots.hpp"
#include "svg.hpp"
#include "wind_replay.hpp"

using namespace leeway::loop;

namespace {
constexpr const char* kTool = "replay_flight";

// The closed-loop colour of the wind source an estimator implements (docs/tools.md).
const char* estimator_color(const std::string& key) {
  if (key == "autopilot") return kTruthColor;  // the reference of this plot
  if (key == "wind_ekf") return wind_source_color(leeway::WindSource::wind_ekf);
  if (key == "px4_wind_estimator") return wind_source_color(leeway::WindSource::wind_ekf);
  if (key == "px4_ekf2") return wind_source_color(leeway::WindSource::px4_ekf2);
  if (key == "gnss_only") return wind_source_color(leeway::WindSource::gnss_only);
  if (key == "tracker") return wind_source_color(leeway::WindSource::tracker_engineered);
  return wind_source_color(leeway::WindSource::triangle);  // the triangle and its low-passes
}
// A horizon in a column name: "1s", "0p5s".
std::string horizon_tag(double h) {
  std::string t = format_general(h, 6);
  for (char& c : t) {
    if (c == '.') c = 'p';
  }
  return t + "s";
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Replay leeway's wind estimators over a real flight and score them without ground truth (docs/tools.md)"};
  std::string file, out_dir, mapping = "alfa";
  std::vector<double> horizons{1.0, 10.0};
  ReadOptions reading;
  app.add_option("file", file, "flight log (ALFA CSV, one ulog2csv topic CSV for --mapping px4, or a PX4 .ulg)")
      ->required()
      ->check(CLI::ExistingFile);
  cli::add_out(app, out_dir, "output folder, created if missing")->required();
  cli::add_name(app, "--mapping", mapping, {"alfa", "px4", "ulog"}, "mapping of the log (default: ulog for a .ulg, else alfa)");
  app.add_option("--horizon", horizons,
                 "prediction horizons H [s], a comma list of numbers > 0, each from the log's step to the flight's "
                 "length (default: 1,10)")
      ->delimiter(',')
      ->type_name("S[,S...]")
      ->check(cli::positive_number());
  app.add_option("--max-age", reading.max_sample_age_s,
                 "a missing sample takes the latest valid one at most this old [s], else it is skipped (default: " +
                     format_general(kMaxSampleAge, 6) + ")")
      ->type_name("S")
      ->check(cli::positive_number());
  app.add_option("--max-gap", reading.max_gap_s,
                 "a longer gap between rows with the score's inputs ends a scoring segment [s] (default: " +
                     format_general(kMaxGap, 6) + ")")
      ->type_name("S")
      ->check(cli::positive_number());
  if (const int rc = cli::parse(app, argc, argv, kTool); rc >= 0) return rc;
  const std::string ulg = ".ulg";
  if (app.count("--mapping") == 0 && file.size() >= ulg.size() && file.compare(file.size() - ulg.size(), ulg.size(), ulg) == 0)
    mapping = "ulog";

  try {
    const FlightLog f = load_flight(file, mapping, reading);
    for (const auto& line : f.sources) std::printf("%s\n", line.c_str());
    for (double h : horizons) check_horizon(f, h);  // before any output
    const std::vector<WindTrack> tracks = all_estimators(f);

    // The score table: markdown on stdout and in DIR/<flight>_scores.md, and its CSV.
    std::string md = f.name + ": " + std::to_string(f.size()) + " samples at " + format_fixed(1.0 / f.dt, 1) +
                     " Hz, airspeed sensor: " + (f.has_airspeed ? "yes" : "no") + "\n\n" + missing_summary(f) +
                     "\n| estimate |";
    std::vector<std::string> columns{"estimator_name"};
    for (double h : horizons) {
      md += " H = " + format_general(h, 6) + " s [m/s] |";
      columns.push_back("prediction_rms_" + horizon_tag(h) + "_mps");
      columns.push_back("pairs_" + horizon_tag(h) + "_count");
    }
    columns.push_back("rms_vs_autopilot_mps");
    md += " RMS vs autopilot [m/s] |\n|---|";
    for (std::size_t k = 0; k < horizons.size(); ++k) md += "---:|";
    md += "---:|\n";
    const WindTrack* ap = nullptr;
    for (const auto& w : tracks) {
      if (w.key == "autopilot") ap = &w;
    }
    std::vector<std::vector<std::string>> score_rows;
    for (const auto& w : tracks) {
      md += "| " + w.label + " |";
      std::vector<std::string> row{w.key};
      for (double h : horizons) {
        const auto score = prediction_score(f, w, h);
        md += " " + format_fixed(score.rms, 2) + " |";
        row.push_back(format_cell(score.rms));
        row.push_back(std::to_string(score.pairs));
      }
      const bool versus = ap != nullptr && &w != ap;
      const double vs_ap = versus ? rms_difference(f, w, *ap).rms : std::nan("");
      md += versus ? " " + format_fixed(vs_ap, 2) + " |\n" : std::string(" |\n");
      row.push_back(format_cell(vs_ap));
      score_rows.push_back(std::move(row));
    }
    md += "\nscored pairs: " + std::to_string(prediction_score(f, tracks.front(), horizons.back()).pairs) + " at H = " +
          format_general(horizons.back(), 6) + " s (rows with fault == 0 and airspeed above 5 m/s, H apart in one segment)\n";
    std::fputs(md.c_str(), stdout);
    if (cli::write_tables(out_dir, f.name + "_scores", md, columns, score_rows, kTool) != 0) return 1;

    std::vector<std::string> header{"t_s"};
    for (const auto& w : tracks) {
      header.push_back(w.key + "_n_mps");
      header.push_back(w.key + "_e_mps");
      if (!w.d.empty()) header.push_back(w.key + "_d_mps");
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

    Figure fig;
    fig.title = f.name + ": wind estimates (toward), leeway vs the autopilot";
    fig.x_label = "time [s]";
    fig.panels.resize(2);
    fig.panels[0].y_label = "wind north [m/s]";
    fig.panels[1].y_label = "wind east [m/s]";
    for (const auto& w : tracks) {
      if (w.key == "zero" || w.key.rfind("triangle", 0) == 0) continue;  // zero is flat; raw triangles are noise
      for (int p = 0; p < 2; ++p) {
        // The autopilot dashed; the two low-passes share the triangle's colour, the slower dashed.
        const bool dashed = w.key == "autopilot" || w.key == "lowpass30";
        Series s{w.label, f.t, p == 0 ? w.n : w.e, estimator_color(w.key), dashed, 1.3};
        fig.panels[static_cast<std::size_t>(p)].series.push_back(std::move(s));
      }
    }
    write_svg(base + "_wind.svg", fig);
    std::fprintf(stderr, "%s: wrote %s_estimates.csv and %s_wind.svg\n", kTool, base.c_str(), base.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", kTool, e.what());
    return 2;
  }
  return 0;
}

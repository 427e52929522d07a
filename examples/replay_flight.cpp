// replay_flight: runs leeway's wind estimators over real flight logs and scores them without
// ground truth (how well each wind predicts the GNSS ground velocity H seconds ahead), beside
// the autopilot's own estimate, zero wind and low-passes of the raw triangle, with two scores:
// the fair one (each estimator's own air-data model) and the common-model one.
//
//   replay_flight FILE... | DIR --out DIR [--mapping alfa|px4|ulog] [--horizon 1,10] [--max-age 1] [--max-gap 1]
//
// Without --mapping a file ending in .ulg is read with the ulog mapping and any other with alfa
// (a folder: its ALFA CSVs and .ulg files); the px4 and ulog mappings print the topic and
// instance each signal was read from, one line each.
// A missing or non-finite cell is a missing sample: it takes the latest valid sample at most
// --max-age seconds old, else the estimators skip what needs it; a gap above --max-gap seconds
// ends a scoring segment; the table's header says what was missing (docs/replay.md).
// Writes, per flight, DIR/<flight>_estimates.csv (every estimator's wind at every sample,
// columns <estimator>_n_mps, _e_mps and for the 3-D triangle _d_mps), DIR/<flight>_wind.svg
// (the wind north and east against the autopilot's, one colour per estimator, the rows after
// a fault shaded) and DIR/<flight>_scores.md / .csv (its score table; docs/tools.md). One
// flight: its table is printed. Several (or a folder: its files of the mapping): the table
// over all of them is printed and written as DIR/replay_flights.md / .csv. Errors (missing
// file or column, a value that is no number, time that does not increase, a horizon shorter
// than the step, longer than the flight or with too few scorable pairs): one line on stderr
// per flight, nothing written for it, the others scored; exit code 2 at the end.
#include <cstdio>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "cli.hpp"
#include "csv.hpp"
#include "flight_log.hpp"
#include "replay_report.hpp"
#include "svg.hpp"
#include "wind_replay.hpp"

using namespace leeway::loop;

namespace {
constexpr const char* kTool = "replay_flight";

// Reads and scores one flight and writes its files; prints its table when `print`. Throws on
// a flight that cannot be read or scored, or whose name (its output files') is in `names`,
// before anything of it is written.
FlightScores replay_one(const std::string& file, const std::string& mapping, const ReadOptions& reading,
                        const std::vector<double>& horizons, const std::string& out_dir, bool print,
                        std::set<std::string>& names) {
  const FlightLog f = load_flight(file, mapping, reading);
  for (const auto& line : f.sources) std::printf("%s\n", line.c_str());
  if (names.count(f.name) != 0) {
    throw std::runtime_error(file + ": a flight named " + f.name + " was replayed already (its files would be overwritten)");
  }
  for (double h : horizons) check_horizon(f, h);  // before any output
  const std::vector<WindTrack> tracks = all_estimators(f);
  FlightScores scores = score_flight(f, tracks, horizons);
  const ReportTable table = flight_table(f, scores);
  if (print) std::fputs(table.markdown.c_str(), stdout);
  if (cli::write_tables(out_dir, f.name + "_scores", table.markdown, table.columns, table.rows, kTool) != 0) {
    throw std::runtime_error(f.name + ": its score table could not be written");
  }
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
  names.insert(f.name);
  const std::string base = (std::filesystem::path(out_dir) / f.name).string();
  write_csv(base + "_estimates.csv", header, rows);
  write_svg(base + "_wind.svg", replay_wind_figure(f, tracks));
  std::fprintf(stderr, "%s: wrote %s_estimates.csv and %s_wind.svg\n", kTool, base.c_str(), base.c_str());
  return scores;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Replay leeway's wind estimators over real flights and score them without ground truth (docs/tools.md)"};
  std::vector<std::string> inputs;
  std::string out_dir, mapping = "alfa";
  std::vector<double> horizons{1.0, 10.0};
  ReadOptions reading;
  app.add_option("files", inputs,
                 "flight logs (ALFA CSVs, PX4 .ulg files, or one ulog2csv topic CSV per log for --mapping px4), or "
                 "folders of them")
      ->required();
  cli::add_out(app, out_dir, "output folder, created if missing")->required();
  cli::add_name(app, "--mapping", mapping, {"alfa", "px4", "ulog"},
                "mapping of the logs (default: ulog for a .ulg, else alfa)");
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

  // One flight: its table; several: the table over all. A flight that fails is reported and
  // skipped; the exit code says so at the end.
  const std::vector<FlightInput> files = flight_files(inputs, app.count("--mapping") > 0 ? mapping : std::string());
  std::error_code ec;
  const bool several = files.size() > 1 || std::filesystem::is_directory(inputs.front(), ec);
  std::vector<FlightScores> scored;
  std::vector<std::string> failed;
  std::set<std::string> names;
  for (const auto& in : files) {
    try {
      if (!in.error.empty()) throw std::runtime_error(in.error);
      scored.push_back(replay_one(in.path, in.mapping, reading, horizons, out_dir, !several, names));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", kTool, e.what());
      failed.emplace_back(e.what());
    }
  }
  if (several && !scored.empty()) {
    const ReportTable table = flights_table(scored, failed);
    std::fputs(table.markdown.c_str(), stdout);
    if (cli::write_tables(out_dir, "replay_flights", table.markdown, table.columns, table.rows, kTool) != 0) return 1;
  }
  return failed.empty() ? 0 : 2;
}

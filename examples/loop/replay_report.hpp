// What replay_flight reports (docs/replay.md, docs/tools.md): the score table of one flight,
// the table over many flights (per-flight rows, the mean, and each estimator's win count
// against each reference, for both scores), the wind figure of a flight (one fixed colour per
// estimator key, the rows after a fault shaded) and the flight files a folder holds.
#pragma once

#include <string>
#include <vector>

#include "flight_log.hpp"
#include "svg.hpp"
#include "wind_replay.hpp"

namespace leeway::loop {

/// The colour of an estimator in every replay figure, by its key alone (WindTrack::key; the
/// colours of the closed-loop plots where the key is a wind source). Throws
/// std::invalid_argument for a key without one.
const char* estimator_color(const std::string& key);

/// The wind figure of one flight: wind north and east of the estimators (the raw triangles
/// and zero wind left out) against the autopilot's (black, dashed), each estimator in
/// estimator_color(); the rows with fault != 0 shaded, each run of them from the midpoint
/// before its first row to the midpoint after its last (clipped to the flight).
Figure replay_wind_figure(const FlightLog& f, const std::vector<WindTrack>& tracks);

/// The scores of one flight at each horizon.
struct FlightScores {
  struct Row {
    std::string key, label;
    std::vector<Score> fair, common;  ///< per horizon (AirModel::own, AirModel::common)
    double rms_vs_autopilot;          ///< NaN on the autopilot's row or without it
  };
  std::string name;
  bool has_airspeed = false;
  std::vector<double> horizons;
  std::vector<Row> rows;  ///< in all_estimators() order
};
/// Scores every track at every horizon.
FlightScores score_flight(const FlightLog& f, const std::vector<WindTrack>& tracks, const std::vector<double>& horizons);

/// A table as the tools write it: the markdown printed and its CSV.
struct ReportTable {
  std::string markdown;
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
};
/// The table of one flight (after its missing-samples summary): a row per estimator with the
/// fair and the common-model score per horizon and the RMS against the autopilot; CSV columns
/// estimator_name, then per horizon fair_rms_<H>s_mps, common_rms_<H>s_mps, pairs_<H>s_count,
/// then rms_vs_autopilot_mps.
ReportTable flight_table(const FlightLog& f, const FlightScores& s);

/// The references a win is counted against, in table order (those a group has).
const std::vector<std::string>& reference_keys();
/// The table over many flights: one group per estimator set (flights with an airspeed sensor,
/// flights without), each with, per score and horizon, a row per flight, the mean of the
/// per-flight figures and, per reference, the flights on which each estimator's figure is
/// below the reference's. CSV (one row per cell): group_name, score_name, horizon_s, row_name
/// (the flight, "mean" or "vs_<reference>"), estimator_name, prediction_rms_mps, pairs_count,
/// wins_count, flights_count (empty where the quantity does not exist).
ReportTable flights_table(const std::vector<FlightScores>& flights, const std::vector<std::string>& failed);

/// The flight files of the inputs: a file as it is; a folder, its files of the mapping's types
/// (kFlightFileTypes), sorted by name. A folder without one is `error` of its entry.
struct FlightInput {
  std::string path;
  std::string error;    ///< empty when the input is a flight file
  std::string mapping;  ///< the mapping it is read with
};
/// `mapping` empty: none was asked for; then a file ending in .ulg is read with the ulog
/// mapping and any other with alfa, and a folder gives its ALFA CSVs and .ulg files.
std::vector<FlightInput> flight_files(const std::vector<std::string>& inputs, const std::string& mapping);

}  // namespace leeway::loop

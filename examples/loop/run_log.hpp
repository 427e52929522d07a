// The 10 Hz run log of the closed-loop tools as CSV: the file is named after everything that
// made the run (scenario, guidance law, wind source, seed), and every column name ends in its
// unit (_s, _m, _rad, _mps) or, for a value without one, in its kind (_idx: an index, _flag:
// 0 or 1). Columns in docs/tools.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "runner.hpp"

namespace leeway::loop {

/// "<scenario>_<guidance>_<wind>_seed<seed>", e.g. "gentle_npfg_wind_ekf_seed3".
std::string run_name(const std::string& scenario, GuidanceLaw g, WindSource w, std::uint64_t seed);
/// The column names of a run log, in file order.
const std::vector<std::string>& run_log_columns();
/// Writes `log` as CSV; throws CsvError when the file cannot be written.
void write_run_log(const std::string& path, const std::vector<LogRow>& log);
/// True when a column name ends in one of the unit or kind suffixes above (or _deg, _pct,
/// _count, _name for the tables).
bool has_unit_suffix(const std::string& column);

}  // namespace leeway::loop

// The fault table of docs/faults.md (issue 15): every fault of examples/loop/faults.cpp x wind
// source x guidance law over a frozen list of seeds, each faulted run beside its fault-free
// twin; medians and worst over seeds. Definitions in faults.hpp and docs/faults.md.
//
//   fault_table [--seeds 20] [--first-seed 1] [--guidance npfg --guidance vector_field]
//               [--scenario gentle] [--out FILE.md]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "faults.hpp"

using namespace leeway;
using namespace leeway::loop;

namespace {

std::string num(double x) {
  if (std::isnan(x)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", x);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Faults in closed loop: deviation, flags and recovery per fault x wind source x guidance law"};
  int seeds = 20;
  std::uint64_t first_seed = 1;
  std::vector<std::string> laws{"npfg", "vector_field"};
  std::string scenario = "gentle";
  std::string out;
  app.add_option("--seeds", seeds, "seeds per cell")->check(CLI::Range(1, 10000));
  app.add_option("--first-seed", first_seed, "first seed of the list");
  app.add_option("--guidance", laws, "guidance laws (l1, vector_field, npfg)");
  app.add_option("--scenario", scenario, "base scenario")->check(CLI::IsMember(scenario_names()));
  app.add_option("--out", out, "markdown file to write");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "fault_table: %s\n", e.what());
    return 2;
  }
  std::vector<GuidanceLaw> gl;
  try {
    for (const auto& l : laws) gl.push_back(parse_guidance(l));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fault_table: %s\n", e.what());
    return 2;
  }
  const std::vector<WindSource> sources{WindSource::none,          WindSource::triangle,      WindSource::wind_ekf,
                                        WindSource::gnss_only,     WindSource::tracker_paper, WindSource::tracker_engineered,
                                        WindSource::oracle};
  const auto t0 = std::chrono::steady_clock::now();
  const auto cells = run_fault_cells(scenario, gl, sources, {}, seeds, first_seed);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::ostringstream md;
  int bad = 0;
  for (GuidanceLaw g : gl) {
    md << "\n### " << to_string(g) << "\n\n";
    md << "| fault | wind source | max during [m] | nominal | max after [m] | nominal | flagged | latency [s] | "
          "recovered | recovery [s] | false flags |\n";
    md << "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& c : cells) {
      if (c.guidance != g) continue;
      const int n = static_cast<int>(c.runs.size());
      bad += c.non_finite + c.rejections;
      md << "| " << c.fault << " | " << to_string(c.wind) << " | " << num(c.median_during) << " / "
         << num(c.worst_during) << " | " << num(c.median_nominal_during) << " | " << num(c.median_after) << " / "
         << num(c.worst_after) << " | " << num(c.median_nominal_after) << " | " << c.flagged << "/" << n << " | "
         << num(c.median_latency) << " / " << num(c.worst_latency) << " | " << c.recovered << "/" << n << " | "
         << num(c.median_recovery) << " / " << num(c.worst_recovery) << " | " << c.false_flags << "/" << n << " |"
         << (c.non_finite || c.rejections ? " **non-finite or rejected steps**" : "") << "\n";
    }
  }
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "\nScenario %s, seeds %llu-%llu (%d per cell), %zu cells, %zu faulted runs and %zu twins in %.0f s on %u "
                "threads. Cells: median / worst over seeds; latency and recovery over the runs that flagged or recovered.\n",
                scenario.c_str(), static_cast<unsigned long long>(first_seed),
                static_cast<unsigned long long>(first_seed + static_cast<std::uint64_t>(seeds) - 1), seeds, cells.size(),
                cells.size() * static_cast<std::size_t>(seeds), gl.size() * sources.size() * static_cast<std::size_t>(seeds),
                seconds, std::max(1u, std::thread::hardware_concurrency()));
  md << buf;
  std::fputs(md.str().c_str(), stdout);
  if (!out.empty()) {
    std::ofstream f(out);
    if (!f) {
      std::fprintf(stderr, "fault_table: cannot write %s\n", out.c_str());
      return 2;
    }
    f << md.str();
  }
  if (bad) std::fprintf(stderr, "fault_table: %d non-finite runs or rejected steps\n", bad);
  return bad ? 1 : 0;
}

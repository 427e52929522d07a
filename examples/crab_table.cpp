// crab_table: for a given airspeed and wind, the heading, crab angle and ground speed that
// fly each course of a survey (every --course-step-deg), from the core 2-D velocity triangle,
// and which courses cannot be flown. Prints a markdown table; with --out also writes it as
// crab_table.md and crab_table.csv into that folder (docs/tools.md).
//
// The wind is given as leeway states it everywhere: the direction it blows TOWARD (clockwise
// from north). The printed report also names the meteorological "from" direction, labelled.
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "csv.hpp"
#include "leeway/core.hpp"

using leeway::loop::format_fixed;
using leeway::loop::format_general;
namespace cli = leeway::loop::cli;

int main(int argc, char** argv) {
  constexpr const char* kTool = "crab_table";
  CLI::App app{"Heading, crab angle and ground speed for each course in a given wind (docs/tools.md)"};
  double airspeed = 16.0, wind_speed = 5.0, wind_toward_deg = 60.0, step_deg = 30.0;
  std::string out;
  app.add_option("--airspeed", airspeed, "true airspeed [m/s], > 0 (default: 16)")
      ->type_name("MPS")
      ->check(cli::positive_number());
  app.add_option("--wind-speed", wind_speed, "wind speed [m/s], >= 0 (default: 5)")
      ->type_name("MPS")
      ->check(cli::non_negative_number());
  app.add_option("--wind-toward-deg", wind_toward_deg,
                 "direction the wind blows TOWARD [deg], clockwise from north, -360..360 (default: 60, i.e. a wind "
                 "from 240)")
      ->type_name("DEG")
      ->check(cli::number_in(-360.0, 360.0));
  app.add_option("--course-step-deg", step_deg, "spacing of the courses in the table [deg], 1..180 (default: 30)")
      ->type_name("DEG")
      ->check(cli::number_in(1.0, 180.0));
  cli::add_out(app, out, "folder for crab_table.md and crab_table.csv, created if missing (default: none, stdout only)");
  if (const int rc = cli::parse(app, argc, argv, kTool); rc >= 0) return rc;

  const double toward = leeway::deg_to_rad(wind_toward_deg);
  const leeway::Vector2<double> wind(wind_speed * std::cos(toward), wind_speed * std::sin(toward));
  std::ostringstream md;
  md << "airspeed " << format_fixed(airspeed, 1) << " m/s, wind " << format_fixed(wind_speed, 1)
     << " m/s toward " << format_fixed(leeway::rad_to_deg(leeway::wrap_two_pi(toward)), 0)
     << " deg (meteorological: from " << format_fixed(leeway::rad_to_deg(leeway::wrap_two_pi(toward + leeway::pi<double>)), 0)
     << " deg)\n\n";
  md << "| course [deg] | heading [deg] | crab [deg] | ground speed [m/s] |\n";
  md << "|---:|---:|---:|---:|\n";
  std::vector<std::vector<std::string>> rows;
  for (int k = 0; k * step_deg < 360.0 - 1e-9; ++k) {
    const double c = k * step_deg;
    leeway::CourseSolution<double> sol;
    const leeway::Status st = leeway::heading_for_course(leeway::deg_to_rad(c), airspeed, wind, sol);
    if (st == leeway::Status::ok) {
      const double heading = leeway::rad_to_deg(leeway::wrap_two_pi(sol.heading)), crab = leeway::rad_to_deg(sol.crab);
      std::string crab_text = format_fixed(crab, 1);
      if (crab_text == "-0.0") crab_text = "0.0";
      if (crab_text[0] != '-' && crab_text != "0.0") crab_text.insert(0, 1, '+');
      md << "| " << format_general(c, 6) << " | " << format_fixed(heading, 1) << " | " << crab_text << " | "
         << format_fixed(sol.ground_speed, 2) << " |\n";
      rows.push_back({format_general(c, 6), "ok", format_fixed(heading, 6), format_fixed(crab, 6),
                      format_fixed(sol.ground_speed, 6)});
    } else {
      md << "| " << format_general(c, 6) << " | cannot be flown (" << leeway::to_string(st) << ") | | |\n";
      rows.push_back({format_general(c, 6), leeway::to_string(st), "", "", ""});
    }
  }
  std::fputs(md.str().c_str(), stdout);
  if (!out.empty()) {
    return cli::write_tables(out, "crab_table", md.str(),
                             {"course_deg", "status_name", "heading_deg", "crab_deg", "ground_speed_mps"}, rows, kTool);
  }
  return 0;
}

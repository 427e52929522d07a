// crab_table: for a given airspeed and wind, the heading, crab angle and ground speed that
// fly each course of a survey (every 30 degrees), from the core 2-D velocity triangle, and
// which courses cannot be flown. Prints a table and optionally writes it as CSV.
//
//   crab_table [--airspeed V] [--wind-speed W] [--wind-from DEG] [--out FILE.csv]
//
// The wind is given the meteorological way here, as the direction it blows FROM (a printed
// report); inside leeway a wind vector always points where the air goes.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "leeway/core.hpp"

namespace {
bool parse_number(const char* text, double& out) {
  char* end = nullptr;
  out = std::strtod(text, &end);
  return end != text && *end == '\0' && std::isfinite(out);
}

[[noreturn]] void usage_error(const std::string& message) {
  std::fprintf(stderr, "crab_table: %s (try --help)\n", message.c_str());
  std::exit(2);
}
}  // namespace

int main(int argc, char** argv) {
  double airspeed = 16.0, wind_speed = 5.0, wind_from_deg = 240.0;
  const char* csv_path = nullptr;
  for (int i = 1; i < argc; ++i) {
    const char* arg = argv[i];
    if (std::strcmp(arg, "--help") == 0) {
      std::printf("usage: crab_table [--airspeed V] [--wind-speed W] [--wind-from DEG] [--out FILE.csv]\n");
      return 0;
    }
    if (i + 1 >= argc) usage_error(std::string("missing value after ") + arg);
    const char* value = argv[++i];
    double* target = nullptr;
    if (std::strcmp(arg, "--airspeed") == 0) target = &airspeed;
    else if (std::strcmp(arg, "--wind-speed") == 0) target = &wind_speed;
    else if (std::strcmp(arg, "--wind-from") == 0) target = &wind_from_deg;
    else if (std::strcmp(arg, "--out") == 0) csv_path = value;
    else usage_error(std::string("unknown option ") + arg);
    if (target != nullptr && !parse_number(value, *target)) {
      usage_error(std::string("bad value '") + value + "' for " + arg);
    }
  }
  if (!(airspeed > 0.0)) usage_error("--airspeed must be positive");
  if (wind_speed < 0.0) usage_error("--wind-speed must not be negative");

  // The air moves toward wind_from + 180 degrees.
  const double toward = leeway::deg_to_rad(wind_from_deg + 180.0);
  const leeway::Vector2<double> wind(wind_speed * std::cos(toward), wind_speed * std::sin(toward));

  std::FILE* csv = nullptr;
  if (csv_path != nullptr) {
    csv = std::fopen(csv_path, "w");
    if (csv == nullptr) usage_error(std::string("cannot write ") + csv_path);
    std::fprintf(csv, "course_deg,status,heading_deg,crab_deg,ground_speed_mps\n");
  }
  std::printf("airspeed %.1f m/s, wind %.1f m/s from %.0f deg (blowing toward %.0f deg)\n\n", airspeed,
              wind_speed, wind_from_deg, leeway::rad_to_deg(leeway::wrap_two_pi(toward)));
  std::printf("| course [deg] | heading [deg] | crab [deg] | ground speed [m/s] |\n");
  std::printf("|---:|---:|---:|---:|\n");
  for (int c = 0; c < 360; c += 30) {
    leeway::CourseSolution<double> sol;
    const leeway::Status st = leeway::heading_for_course(leeway::deg_to_rad(double(c)), airspeed, wind, sol);
    if (st == leeway::Status::ok) {
      std::printf("| %3d | %6.1f | %+5.1f | %5.2f |\n", c, leeway::rad_to_deg(leeway::wrap_two_pi(sol.heading)),
                  leeway::rad_to_deg(sol.crab), sol.ground_speed);
    } else {
      std::printf("| %3d | cannot be flown (%s) | | |\n", c, leeway::to_string(st));
    }
    if (csv != nullptr) {
      if (st == leeway::Status::ok) {
        std::fprintf(csv, "%d,ok,%.6f,%.6f,%.6f\n", c, leeway::rad_to_deg(leeway::wrap_two_pi(sol.heading)),
                     leeway::rad_to_deg(sol.crab), sol.ground_speed);
      } else {
        std::fprintf(csv, "%d,%s,,,\n", c, leeway::to_string(st));
      }
    }
  }
  if (csv != nullptr) {
    std::fclose(csv);
    std::printf("\nwrote %s\n", csv_path);
  }
  return 0;
}

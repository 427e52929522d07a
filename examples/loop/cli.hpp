// The command-line vocabulary shared by every tool (docs/tools.md), on CLI11: --scenario,
// --guidance, --wind (comma lists checked against the valid names, which --help lists with
// the default), --seeds N, --first-seed S, --threads, --out DIR. Every check runs while the
// command line is parsed, before any work: a bad value gives one line on stderr and exit
// code 2. Progress goes to stderr, and only when stderr is a terminal.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "runner.hpp"

namespace leeway::loop::cli {

/// Exit code of a usage error (unknown name, bad number, unwritable output).
constexpr int kUsageError = 2;

/// "a, b, c".
std::string join(const std::vector<std::string>& names, const char* separator = ", ");
/// Names of all guidance laws / wind sources, in table order.
std::vector<std::string> guidance_names();
std::vector<std::string> wind_names();

/// A comma list option checked against `valid`; --help shows the valid names and `value`'s
/// initial content as the default.
CLI::Option* add_names(CLI::App& app, const std::string& flag, std::vector<std::string>& value,
                       const std::vector<std::string>& valid, const std::string& what);
/// A single name checked against `valid`.
CLI::Option* add_name(CLI::App& app, const std::string& flag, std::string& value, const std::vector<std::string>& valid,
                      const std::string& what);
/// --seeds N: how many seeds (N >= 1).
CLI::Option* add_seeds(CLI::App& app, int& seeds);
/// --first-seed S: an unsigned integer ("-1" and "1.5" are errors).
CLI::Option* add_first_seed(CLI::App& app, std::uint64_t& first_seed);
/// --threads N: worker threads (N >= 1; the default is the number of cores).
CLI::Option* add_threads(CLI::App& app, unsigned& threads);
/// --out DIR: created if missing and checked writable while parsing.
CLI::Option* add_out(CLI::App& app, std::string& dir, const std::string& what);

/// Validators of real numbers: finite ("nan" and "inf" are errors; CLI::Range lets NaN
/// through), then > 0, >= 0, or in [lo, hi].
CLI::Validator finite_number();
CLI::Validator positive_number();
CLI::Validator non_negative_number();
CLI::Validator number_in(double lo, double hi);
/// Validator: an unsigned decimal integer.
CLI::Validator unsigned_integer();
/// Creates `dir` if missing and checks that a file can be written into it; returns the
/// reason when not ("" when it can).
std::string prepare_directory(const std::string& dir);
/// Validator: prepare_directory() as a CLI11 check (runs on a value given on the command line).
CLI::Validator writable_directory();
/// prepare_directory() for a default that was not given: -1 to go on, or 2 after one line on
/// stderr.
int require_directory(const std::string& dir, const char* tool);

/// Parses the command line. Returns -1 to go on, or the exit code to return at once: 0 after
/// --help (printed on stdout), 2 after a usage error (one line on stderr naming the tool).
int parse(CLI::App& app, int argc, char** argv, const char* tool);

/// Writes a result table into `dir` as <stem>.md (the markdown printed on stdout) and
/// <stem>.csv (`header` and `rows`); says so on stderr. Returns 0, or 1 after one line on
/// stderr when a file cannot be written.
int write_tables(const std::string& dir, const std::string& stem, const std::string& markdown,
                 const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows,
                 const char* tool);

/// Guidance laws and wind sources from their (already checked) names.
std::vector<GuidanceLaw> to_guidance(const std::vector<std::string>& names);
std::vector<WindSource> to_wind(const std::vector<std::string>& names);

/// Progress on stderr when it is a terminal: "\r<done>/<total> <unit>, <t> s left"; a line
/// end once everything is done. Call from one thread at a time (run_cells serializes it).
class Progress {
 public:
  explicit Progress(std::string unit);
  void operator()(std::size_t done, std::size_t total);
  bool enabled() const { return enabled_; }

 private:
  std::string unit_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace leeway::loop::cli

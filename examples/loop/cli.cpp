#include "cli.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <thread>

#include <unistd.h>

#include "csv.hpp"

namespace leeway::loop::cli {

std::string join(const std::vector<std::string>& names, const char* separator) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : separator) + n;
  return s;
}

std::vector<std::string> guidance_names() {
  std::vector<std::string> v;
  for (GuidanceLaw g : all_guidance_laws()) v.emplace_back(to_string(g));
  return v;
}

std::vector<std::string> wind_names() {
  std::vector<std::string> v;
  for (WindSource w : all_wind_sources()) v.emplace_back(to_string(w));
  return v;
}

CLI::Option* add_names(CLI::App& app, const std::string& flag, std::vector<std::string>& value,
                       const std::vector<std::string>& valid, const std::string& what) {
  return app
      .add_option(flag, value, what + ", a comma list of the names above (default: " + join(value, ",") + ")")
      ->delimiter(',')
      ->type_name("NAME[,NAME...]")
      ->check(CLI::IsMember(valid));
}

CLI::Option* add_name(CLI::App& app, const std::string& flag, std::string& value, const std::vector<std::string>& valid,
                      const std::string& what) {
  return app.add_option(flag, value, what + ", one of the names above (default: " + value + ")")
      ->type_name("NAME")
      ->check(CLI::IsMember(valid));
}

CLI::Option* add_seeds(CLI::App& app, int& seeds) {
  return app
      .add_option("--seeds", seeds, "how many seeds (runs of each configuration), N >= 1 (default: " + std::to_string(seeds) + ")")
      ->type_name("N")
      ->check(CLI::Range(1, 1000000));
}

CLI::Option* add_first_seed(CLI::App& app, std::uint64_t& first_seed) {
  return app
      .add_option("--first-seed", first_seed,
                  "first seed S, an unsigned integer; the seeds are S .. S+N-1 (default: " + std::to_string(first_seed) + ")")
      ->type_name("S")
      ->check(unsigned_integer());
}

CLI::Option* add_threads(CLI::App& app, unsigned& threads) {
  threads = std::max(1u, std::thread::hardware_concurrency());
  return app
      .add_option("--threads", threads, "worker threads, N >= 1 (default: the number of cores, " + std::to_string(threads) + ")")
      ->type_name("N")
      ->check(CLI::Range(1u, 4096u));
}

CLI::Option* add_out(CLI::App& app, std::string& dir, const std::string& what) {
  return app.add_option("--out", dir, what + (dir.empty() ? std::string() : " (default: " + dir + ")"))
      ->type_name("DIR")
      ->check(writable_directory());
}

CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(s, v) || !std::isfinite(v)) return "'" + s + "' is not a finite number";
        return {};
      },
      "NUMBER");
}

namespace {
// A finite number within [lo, hi] (lo excluded when `open_lo`), or the reason why not.
std::string check_number(const std::string& s, double lo, double hi, bool open_lo) {
  double v = 0;
  if (!CLI::detail::lexical_cast(s, v) || !std::isfinite(v)) return "'" + s + "' is not a finite number";
  if (open_lo && !(v > lo)) return "'" + s + "' must be above " + format_general(lo, 6);
  if (v < lo || v > hi) return "'" + s + "' is not within " + format_general(lo, 6) + " .. " + format_general(hi, 6);
  return {};
}
}  // namespace

CLI::Validator positive_number() {
  return CLI::Validator([](std::string& s) { return check_number(s, 0.0, HUGE_VAL, true); }, "POSITIVE");
}

CLI::Validator non_negative_number() {
  return CLI::Validator([](std::string& s) { return check_number(s, 0.0, HUGE_VAL, false); }, "NONNEGATIVE");
}

CLI::Validator number_in(double lo, double hi) {
  return CLI::Validator([lo, hi](std::string& s) { return check_number(s, lo, hi, false); },
                        "[" + format_general(lo, 6) + ", " + format_general(hi, 6) + "]");
}

CLI::Validator unsigned_integer() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) {
          return "'" + s + "' is not an unsigned integer";
        }
        const std::string digits = s.substr(std::min(s.find_first_not_of('0'), s.size() - 1));
        const std::string max = "18446744073709551615";  // 2^64 - 1
        if (digits.size() > max.size() || (digits.size() == max.size() && digits > max)) {
          return "'" + s + "' is out of range (above 2^64 - 1)";
        }
        return {};
      },
      "UINT");
}

std::string prepare_directory(const std::string& dir) {
  namespace fs = std::filesystem;
  if (dir.empty()) return "an empty folder name";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) return "cannot create the folder '" + dir + "'" + (ec ? ": " + ec.message() : std::string());
  const fs::path probe = fs::path(dir) / (".leeway_write_test_" + std::to_string(::getpid()));
  bool written = false;
  {
    std::ofstream f(probe);
    written = static_cast<bool>(f << "x") && static_cast<bool>(f.flush());
  }
  fs::remove(probe, ec);
  return written ? std::string() : "cannot write into the folder '" + dir + "'";
}

CLI::Validator writable_directory() {
  return CLI::Validator([](std::string& dir) { return prepare_directory(dir); }, "DIR");
}

int require_directory(const std::string& dir, const char* tool) {
  const std::string error = prepare_directory(dir);
  if (error.empty()) return -1;
  std::fprintf(stderr, "%s: --out: %s\n", tool, error.c_str());
  return kUsageError;
}

int parse(CLI::App& app, int argc, char** argv, const char* tool) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: %s (see %s --help)\n", tool, e.what(), tool);
    return kUsageError;
  }
  return -1;
}

int write_tables(const std::string& dir, const std::string& stem, const std::string& markdown,
                 const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows,
                 const char* tool) {
  try {
    const std::string md = dir + "/" + stem + ".md";
    std::ofstream f(md);
    if (!(f << markdown) || !f.flush()) throw std::runtime_error(md + ": cannot write file");
    write_csv(dir + "/" + stem + ".csv", header, rows);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", tool, e.what());
    return 1;
  }
  std::fprintf(stderr, "%s: wrote %s.md and %s.csv into %s\n", tool, stem.c_str(), stem.c_str(), dir.c_str());
  return 0;
}

std::vector<GuidanceLaw> to_guidance(const std::vector<std::string>& names) {
  std::vector<GuidanceLaw> v;
  v.reserve(names.size());
  for (const auto& n : names) v.push_back(parse_guidance(n));
  return v;
}

std::vector<WindSource> to_wind(const std::vector<std::string>& names) {
  std::vector<WindSource> v;
  v.reserve(names.size());
  for (const auto& n : names) v.push_back(parse_wind_source(n));
  return v;
}

Progress::Progress(std::string unit)
    : unit_(std::move(unit)), enabled_(::isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void Progress::operator()(std::size_t done, std::size_t total) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total && now - last_ < std::chrono::milliseconds(250)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double left = done > 0 ? elapsed * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
  std::fprintf(stderr, "\r%zu/%zu %s, %.0f s left   ", done, total, unit_.c_str(), left);
  if (done == total) std::fprintf(stderr, "\r%zu/%zu %s in %.0f s          \n", done, total, unit_.c_str(), elapsed);
  std::fflush(stderr);
}

}  // namespace leeway::loop::cli

// The plots and logs of the tools: decimation keeps at most two points per pixel column and
// the extremes of each column; a non-finite sample breaks the line; the wind-source palette
// gives every source its own colour; the shared range rule; log names and column units.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "plots.hpp"
#include "run_log.hpp"
#include "svg.hpp"

using namespace leeway;
using namespace leeway::loop;

namespace {
std::string read_all(const std::string& path) {
  std::ifstream f(path);
  std::string text, line;
  while (std::getline(f, line)) text += line + "\n";
  return text;
}
std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}
}  // namespace

TEST_CASE("decimation: at most two points per pixel column, the column's extremes kept", "[loop][plots]") {
  // 10 samples per column over 50 columns, y = a sawtooth whose extremes are known.
  std::vector<PixelPoint> piece;
  for (int i = 0; i < 500; ++i) piece.push_back({10.0 + 0.1 * i, double((i * 7) % 10)});
  const auto kept = decimate(piece);
  REQUIRE(kept.size() <= 2 * 50u);
  std::map<int, std::pair<double, double>> range;
  for (const auto& p : kept) {
    auto& r = range.emplace(int(std::floor(p.x)), std::make_pair(1e9, -1e9)).first->second;
    r.first = std::min(r.first, p.y), r.second = std::max(r.second, p.y);
  }
  CHECK(range.size() == 50u);
  for (const auto& [column, r] : range) {
    INFO("column " << column);
    CHECK(r.first == 0.0);  // every column of 10 samples holds a 0 and a 9
    CHECK(r.second == 9.0);
  }
  // Time order is kept.
  CHECK(std::is_sorted(kept.begin(), kept.end(), [](const PixelPoint& a, const PixelPoint& b) { return a.x < b.x; }));
}

TEST_CASE("decimation of a map track: no two kept points closer than 1 px, the ends kept", "[loop][plots]") {
  // A circle of radius 100 px sampled every 0.01 rad (1 px apart) and then 0.001 rad.
  std::vector<PixelPoint> piece;
  for (int i = 0; i <= 6283; ++i) piece.push_back({200 + 100 * std::cos(0.001 * i), 200 + 100 * std::sin(0.001 * i)});
  const auto kept = decimate(piece);
  CHECK(kept.size() < 700u);  // about 628 px of arc
  CHECK(kept.size() > 500u);
  CHECK(kept.front().x == piece.front().x);
  CHECK(kept.back().y == piece.back().y);
  for (std::size_t i = 1; i + 1 < kept.size(); ++i) {
    CHECK(std::hypot(kept[i].x - kept[i - 1].x, kept[i].y - kept[i - 1].y) >= 1.0);
  }
}

TEST_CASE("svg: a non-finite sample breaks the line; coordinates at 0.1 px", "[loop][plots]") {
  const std::string d = std::string(LEEWAY_TEST_OUT) + "/plots";
  std::filesystem::create_directories(d);
  Figure fig;
  fig.panels.resize(1);
  Series s{"a", {}, {}, "#0072B2", false, 1.3};
  for (int i = 0; i < 300; ++i) {
    s.x.push_back(i);
    s.y.push_back((i >= 100 && i < 150) || i == 220 ? std::numeric_limits<double>::quiet_NaN() : std::sin(0.1 * i));
  }
  fig.panels[0].series.push_back(s);
  write_svg(d + "/breaks.svg", fig);
  const std::string svg = read_all(d + "/breaks.svg");
  CHECK(count(svg, "<polyline") == 3u);  // [0, 100), [150, 220), (220, 300)
  // Every coordinate has one decimal.
  const std::size_t points = svg.find("points='");
  REQUIRE(points != std::string::npos);
  std::istringstream is(svg.substr(points + 8, svg.find('\'', points + 8) - points - 8));
  std::string xy;
  while (is >> xy) {
    INFO(xy);
    const auto comma = xy.find(',');
    REQUIRE(comma != std::string::npos);
    auto one_decimal = [](const std::string& v) {
      const auto dot = v.find('.');
      return dot != std::string::npos && v.size() - dot - 1 == 1u;
    };
    CHECK(one_decimal(xy.substr(0, comma)));
    CHECK(one_decimal(xy.substr(comma + 1)));
  }
}

TEST_CASE("palette: one colour per wind source, none of them the truth's", "[loop][plots]") {
  std::set<std::string> colours;
  for (WindSource w : all_wind_sources()) colours.insert(wind_source_color(w));
  CHECK(colours.size() == all_wind_sources().size());
  CHECK(std::string(wind_source_color(WindSource::tracker_paper)) != wind_source_color(WindSource::tracker_engineered));
  // The truth is black, and only the oracle (which is the truth) shares it.
  for (WindSource w : all_wind_sources()) {
    if (w != WindSource::oracle) CHECK(std::string(wind_source_color(w)) != kTruthColor);
  }
}

TEST_CASE("shared range: 1.5 x the median panel's 99th percentile, rounded up to 1, 2, 5 x 10^k", "[loop][plots]") {
  // Panels of 101 samples 0..k: 99th percentiles 0.99 k (index 99 of 0..100 scaled).
  auto panel = [](double k) {
    std::vector<double> v;
    for (int i = 0; i <= 100; ++i) v.push_back(-k * i / 100.0);
    return v;
  };
  // Median of {0.99, 1.98, 99} is 1.98; x 1.5 = 2.97 -> 5.
  CHECK(shared_range({panel(1), panel(2), panel(100)}) == 5.0);
  // {0.99 x 3} -> 2.97 x 1.5 = 4.455 -> 5; a single panel of 13.2 -> 19.8 -> 20.
  CHECK(shared_range({panel(3)}) == 5.0);
  CHECK(shared_range({panel(13.2 / 0.99)}) == Approx(20.0));
  CHECK(shared_range({}) == 1.0);
}

TEST_CASE("run logs: named by scenario, guidance, wind source and seed; a unit in every column name", "[loop][plots]") {
  CHECK(run_name("gentle", GuidanceLaw::npfg, WindSource::wind_ekf, 3) == "gentle_npfg_wind_ekf_seed3");
  CHECK(run_name("pitot-blocked", GuidanceLaw::l1, WindSource::tracker_engineered, 18446744073709551615ull) ==
        "pitot-blocked_l1_tracker_engineered_seed18446744073709551615");
  for (const auto& c : run_log_columns()) {
    INFO(c);
    CHECK(has_unit_suffix(c));
  }
  CHECK_FALSE(has_unit_suffix("segment"));
  CHECK_FALSE(has_unit_suffix("xtrack_true"));
  CHECK_FALSE(has_unit_suffix("_m"));
}

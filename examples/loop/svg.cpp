#include "svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace leeway::loop {
namespace {
struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  void finish() {
    if (!(lo <= hi)) lo = 0, hi = 1;
    if (hi - lo < 1e-9) lo -= 0.5, hi += 0.5;
  }
};

double nice_step(double span) {
  const double raw = span / 6.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10 * p;
}

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else o += c;
  }
  return o;
}
}  // namespace

void write_svg(const std::string& path, const Figure& fig) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error(path + ": cannot write file");
  // The legend column grows with the longest label (about 7 px per character at 12 px).
  std::size_t longest = 0;
  for (const auto& panel : fig.panels) {
    for (const auto& s : panel.series) longest = std::max(longest, s.label.size());
  }
  const double left = 70, top = 40, gap = 40, bottom = 50;
  const double right = std::max(180.0, 40.0 + 7.0 * static_cast<double>(longest));
  const double pw = fig.width - left - 180.0;
  const double total_width = left + pw + right;
  double ph = fig.panel_height;
  Range xr;
  std::vector<Range> yr(fig.panels.size());
  for (std::size_t p = 0; p < fig.panels.size(); ++p) {
    for (const auto& s : fig.panels[p].series) {
      for (double v : s.x) xr.add(v);
      for (double v : s.y) yr[p].add(v);
    }
    yr[p].finish();
  }
  xr.finish();
  if (fig.equal_axes && !fig.panels.empty()) {
    // Same metres per pixel on both axes: grow the smaller span.
    const double sx = (xr.hi - xr.lo) / pw;
    ph = std::min(900.0, std::max(200.0, (yr[0].hi - yr[0].lo) / sx));
    const double sy = (yr[0].hi - yr[0].lo) / ph;
    const double s = std::max(sx, sy);
    const double cx = 0.5 * (xr.lo + xr.hi), cy = 0.5 * (yr[0].lo + yr[0].hi);
    xr.lo = cx - 0.5 * s * pw, xr.hi = cx + 0.5 * s * pw;
    yr[0].lo = cy - 0.5 * s * ph, yr[0].hi = cy + 0.5 * s * ph;
  }
  const double height = top + static_cast<double>(fig.panels.size()) * (ph + gap) + bottom;
  std::fprintf(f, "<svg xmlns='http://www.w3.org/2000/svg' width='%.0f' height='%.0f' font-family='sans-serif' font-size='12'>\n",
               total_width, height);
  std::fprintf(f, "<rect width='100%%' height='100%%' fill='white'/>\n");
  std::fprintf(f, "<text x='%.0f' y='22' font-size='15'>%s</text>\n", left, esc(fig.title).c_str());
  for (std::size_t p = 0; p < fig.panels.size(); ++p) {
    const double y0 = top + static_cast<double>(p) * (ph + gap);
    auto X = [&](double v) { return left + (v - xr.lo) / (xr.hi - xr.lo) * pw; };
    auto Y = [&](double v) { return y0 + ph - (v - yr[p].lo) / (yr[p].hi - yr[p].lo) * ph; };
    std::fprintf(f, "<rect x='%.1f' y='%.1f' width='%.1f' height='%.1f' fill='none' stroke='#444'/>\n", left, y0, pw, ph);
    const double ys = nice_step(yr[p].hi - yr[p].lo);
    for (double v = std::ceil(yr[p].lo / ys) * ys; v <= yr[p].hi + 1e-9; v += ys) {
      std::fprintf(f, "<line x1='%.1f' x2='%.1f' y1='%.1f' y2='%.1f' stroke='#ddd'/>", left, left + pw, Y(v), Y(v));
      std::fprintf(f, "<text x='%.1f' y='%.1f' text-anchor='end'>%g</text>\n", left - 5, Y(v) + 4, std::abs(v) < 1e-12 ? 0.0 : v);
    }
    const double xs = nice_step(xr.hi - xr.lo);
    for (double v = std::ceil(xr.lo / xs) * xs; v <= xr.hi + 1e-9; v += xs) {
      std::fprintf(f, "<line x1='%.1f' x2='%.1f' y1='%.1f' y2='%.1f' stroke='#eee'/>", X(v), X(v), y0, y0 + ph);
      if (p + 1 == fig.panels.size() || fig.equal_axes) {
        std::fprintf(f, "<text x='%.1f' y='%.1f' text-anchor='middle'>%g</text>\n", X(v), y0 + ph + 16, std::abs(v) < 1e-12 ? 0.0 : v);
      }
    }
    std::fprintf(f, "<text transform='translate(%.1f,%.1f) rotate(-90)' text-anchor='middle'>%s</text>\n", 18.0,
                 y0 + ph / 2, esc(fig.panels[p].y_label).c_str());
    int legend = 0;
    for (const auto& s : fig.panels[p].series) {
      std::fprintf(f, "<polyline fill='none' stroke='%s' stroke-width='1.3'%s points='", s.color.c_str(),
                   s.dashed ? " stroke-dasharray='5,3'" : "");
      const std::size_t n = std::min(s.x.size(), s.y.size());
      for (std::size_t i = 0; i < n; ++i) {
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) std::fprintf(f, "%.1f,%.1f ", X(s.x[i]), Y(s.y[i]));
      }
      std::fprintf(f, "'/>\n");
      const double ly = y0 + 14 + 16 * legend++;
      std::fprintf(f, "<line x1='%.1f' x2='%.1f' y1='%.1f' y2='%.1f' stroke='%s' stroke-width='2'%s/>", left + pw + 10,
                   left + pw + 30, ly - 4, ly - 4, s.color.c_str(), s.dashed ? " stroke-dasharray='5,3'" : "");
      std::fprintf(f, "<text x='%.1f' y='%.1f'>%s</text>\n", left + pw + 35, ly, esc(s.label).c_str());
    }
  }
  std::fprintf(f, "<text x='%.1f' y='%.1f' text-anchor='middle'>%s</text>\n", left + pw / 2, height - 12,
               esc(fig.x_label).c_str());
  std::fprintf(f, "</svg>\n");
  if (std::fclose(f) != 0) throw std::runtime_error(path + ": write failed");
}

}  // namespace leeway::loop

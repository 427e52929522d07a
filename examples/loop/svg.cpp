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

double nice_step(double span, double ticks) {
  const double raw = span / ticks;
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
    else if (c == '\'') o += "&apos;";
    else o += c;
  }
  return o;
}

bool monotonic_x(const std::vector<PixelPoint>& piece) {
  for (std::size_t i = 1; i < piece.size(); ++i) {
    if (piece[i].x < piece[i - 1].x) return false;
  }
  return true;
}
}  // namespace

std::vector<PixelPoint> decimate(const std::vector<PixelPoint>& piece) {
  std::vector<PixelPoint> out;
  if (piece.size() <= 2) return piece;
  if (!monotonic_x(piece)) {
    // A map track: keep a point when it lies at least 1 px from the last one kept, and the end.
    out.push_back(piece.front());
    for (std::size_t i = 1; i + 1 < piece.size(); ++i) {
      if (std::hypot(piece[i].x - out.back().x, piece[i].y - out.back().y) >= 1.0) out.push_back(piece[i]);
    }
    out.push_back(piece.back());
    return out;
  }
  // A time series: per pixel column the lowest and the highest sample, in their order.
  std::size_t i = 0;
  while (i < piece.size()) {
    const double column = std::floor(piece[i].x);
    std::size_t lo = i, hi = i, j = i;
    for (; j < piece.size() && std::floor(piece[j].x) == column; ++j) {
      if (piece[j].y < piece[lo].y) lo = j;
      if (piece[j].y > piece[hi].y) hi = j;
    }
    out.push_back(piece[std::min(lo, hi)]);
    if (lo != hi) out.push_back(piece[std::max(lo, hi)]);
    i = j;
  }
  return out;
}

void write_svg(const std::string& path, const Figure& fig) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error(path + ": cannot write file");
  const std::size_t n_panels = fig.panels.size();
  const std::size_t columns = static_cast<std::size_t>(std::max(1, fig.columns));
  const std::size_t rows = (n_panels + columns - 1) / columns;
  // The legend column grows with the longest label (about 7 px per character at 12 px).
  std::size_t longest = 0;
  for (const auto& panel : fig.panels) {
    for (const auto& s : panel.series) longest = std::max(longest, s.label.size());
  }
  const double left = 70, top = 40, title_h = fig.panels.empty() || fig.panels[0].title.empty() ? 0.0 : 18.0;
  const double gap = 42, bottom = 44;
  const double right = fig.legend ? std::max(150.0, 40.0 + 7.0 * static_cast<double>(longest)) : 20.0;
  const double pw = std::max(100.0, fig.width - left - right);
  const double cell_w = left + pw + right;
  const double total_width = cell_w * static_cast<double>(columns);
  double ph = fig.panel_height;
  Range xr;
  std::vector<Range> yr(n_panels);
  for (std::size_t p = 0; p < n_panels; ++p) {
    for (const auto& s : fig.panels[p].series) {
      for (double v : s.x) xr.add(v);
      for (double v : s.y) yr[p].add(v);
    }
    if (fig.panels[p].fixed_range) yr[p].lo = fig.panels[p].y_lo, yr[p].hi = fig.panels[p].y_hi;
    yr[p].finish();
  }
  xr.finish();
  if (fig.equal_axes && n_panels > 0) {
    // Same metres per pixel on both axes: grow the smaller span.
    const double sx = (xr.hi - xr.lo) / pw;
    ph = std::min(900.0, std::max(200.0, (yr[0].hi - yr[0].lo) / sx));
    const double sy = (yr[0].hi - yr[0].lo) / ph;
    const double s = std::max(sx, sy);
    const double cx = 0.5 * (xr.lo + xr.hi), cy = 0.5 * (yr[0].lo + yr[0].hi);
    xr.lo = cx - 0.5 * s * pw, xr.hi = cx + 0.5 * s * pw;
    yr[0].lo = cy - 0.5 * s * ph, yr[0].hi = cy + 0.5 * s * ph;
  }
  const double row_h = title_h + ph + gap;
  const double height = top + static_cast<double>(rows) * row_h + bottom - gap + 20;
  std::fprintf(f, "<svg xmlns='http://www.w3.org/2000/svg' width='%.0f' height='%.0f' font-family='sans-serif' font-size='12'>\n",
               total_width, height);
  std::fprintf(f, "<rect width='100%%' height='100%%' fill='white'/>\n");
  std::fprintf(f, "<text x='%.0f' y='22' font-size='15'>%s</text>\n", left, esc(fig.title).c_str());
  const double xs = nice_step(xr.hi - xr.lo, pw / 60.0);
  for (std::size_t p = 0; p < n_panels; ++p) {
    const Panel& panel = fig.panels[p];
    const double x0 = static_cast<double>(p % columns) * cell_w + left;
    const std::size_t row = p / columns;  // integer: the panel's row in the grid
    const double y0 = top + static_cast<double>(row) * row_h + title_h;
    const bool bottom_row = p + columns >= n_panels;
    auto X = [&](double v) { return x0 + (v - xr.lo) / (xr.hi - xr.lo) * pw; };
    auto Y = [&](double v) { return y0 + ph - (v - yr[p].lo) / (yr[p].hi - yr[p].lo) * ph; };
    if (!panel.title.empty()) {
      std::fprintf(f, "<text x='%.1f' y='%.1f' font-weight='bold'>%s</text>\n", x0, y0 - 5, esc(panel.title).c_str());
    }
    std::fprintf(f, "<rect x='%.1f' y='%.1f' width='%.1f' height='%.1f' fill='none' stroke='#444'/>\n", x0, y0, pw, ph);
    std::fprintf(f, "<clipPath id='clip%zu'><rect x='%.1f' y='%.1f' width='%.1f' height='%.1f'/></clipPath>\n", p, x0,
                 y0, pw, ph);
    const double ys = nice_step(yr[p].hi - yr[p].lo, std::max(4.0, ph / 35.0));
    for (double v = std::ceil(yr[p].lo / ys) * ys; v <= yr[p].hi + 1e-9 * ys; v += ys) {
      std::fprintf(f, "<line x1='%.1f' x2='%.1f' y1='%.1f' y2='%.1f' stroke='#ddd'/>", x0, x0 + pw, Y(v), Y(v));
      std::fprintf(f, "<text x='%.1f' y='%.1f' text-anchor='end'>%g</text>\n", x0 - 5, Y(v) + 4,
                   std::abs(v) < 1e-9 * ys ? 0.0 : v);
    }
    for (double v = std::ceil(xr.lo / xs) * xs; v <= xr.hi + 1e-9 * xs; v += xs) {
      std::fprintf(f, "<line x1='%.1f' x2='%.1f' y1='%.1f' y2='%.1f' stroke='#eee'/>", X(v), X(v), y0, y0 + ph);
      if (bottom_row || fig.equal_axes) {
        std::fprintf(f, "<text x='%.1f' y='%.1f' text-anchor='middle'>%g</text>\n", X(v), y0 + ph + 16,
                     std::abs(v) < 1e-9 * xs ? 0.0 : v);
      }
    }
    std::fprintf(f, "<text transform='translate(%.1f,%.1f) rotate(-90)' text-anchor='middle'>%s</text>\n", x0 - 52,
                 y0 + ph / 2, esc(panel.y_label).c_str());
    std::fprintf(f, "<g clip-path='url(#clip%zu)' fill='none'>\n", p);
    for (const Shade& sh : fig.shades) {
      std::fprintf(f, "<rect class='shade' x='%.1f' y='%.1f' width='%.1f' height='%.1f' fill='#000000' fill-opacity='0.1'>",
                   X(sh.from), y0, X(sh.to) - X(sh.from), ph);
      std::fprintf(f, "<title>%s</title></rect>\n", esc(sh.label).c_str());
    }
    for (const auto& s : panel.series) {
      // One polyline per run of finite samples.
      const std::size_t n = std::min(s.x.size(), s.y.size());
      std::vector<PixelPoint> piece;
      auto flush = [&] {
        if (piece.size() >= 2) {
          std::fprintf(f, "<polyline stroke='%s' stroke-width='%.1f'%s points='", s.color.c_str(), s.width,
                       s.dashed ? " stroke-dasharray='5,3'" : "");
          const auto kept = decimate(piece);
          for (std::size_t i = 0; i < kept.size(); ++i) {
            std::fprintf(f, "%s%.1f,%.1f", i ? " " : "", kept[i].x, kept[i].y);
          }
          std::fprintf(f, "'/>\n");
        }
        piece.clear();
      };
      for (std::size_t i = 0; i < n; ++i) {
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
          piece.push_back(PixelPoint{X(s.x[i]), Y(s.y[i])});
        } else {
          flush();
        }
      }
      flush();
    }
    std::fprintf(f, "</g>\n");
    if (fig.legend) {
      int legend = 0;
      for (const auto& s : panel.series) {
        const double ly = y0 + 14 + 16 * legend++;
        std::fprintf(f, "<line x1='%.1f' x2='%.1f' y1='%.1f' y2='%.1f' stroke='%s' stroke-width='2.5'%s/>", x0 + pw + 10,
                     x0 + pw + 30, ly - 4, ly - 4, s.color.c_str(), s.dashed ? " stroke-dasharray='5,3'" : "");
        std::fprintf(f, "<text x='%.1f' y='%.1f'>%s</text>\n", x0 + pw + 35, ly, esc(s.label).c_str());
      }
    }
    if (bottom_row) {
      std::fprintf(f, "<text x='%.1f' y='%.1f' text-anchor='middle'>%s</text>\n", x0 + pw / 2, y0 + ph + 34,
                   esc(fig.x_label).c_str());
    }
  }
  std::fprintf(f, "</svg>\n");
  if (std::fclose(f) != 0) throw std::runtime_error(path + ": write failed");
}

}  // namespace leeway::loop

#include "clients/eval/internal/svg_chart.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace altpilot::eval::internal {
namespace {

// Pixel layout of a chart: the plot area sits inside these margins; the legend fills the right one.
constexpr double kMarginLeft = 64;
constexpr double kMarginRight = 150;
constexpr double kMarginTop = 34;
constexpr double kMarginBottom = 46;
constexpr int kTickTarget = 6;

struct Range {
  double lo = 0;
  double hi = 1;
  double span() const { return hi - lo; }
};

// A 1/2/5·10^k step giving about `target` intervals over `span` (> 0).
double NiceStep(double span, int target) {
  const double raw = span / std::max(1, target);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / magnitude;
  const double nice = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
  return nice * magnitude;
}

// `r` widened when empty, then out to whole steps, so that the frame sits on ticks.
Range NiceRange(Range r, bool from_zero) {
  if (from_zero) {
    r.lo = std::min(r.lo, 0.0);
    r.hi = std::max(r.hi, 0.0);
  }
  if (r.span() < 1e-12) {
    const double pad = std::max(1.0, std::abs(r.lo) * 0.1);
    r.lo = (from_zero && r.lo >= 0) ? r.lo : r.lo - pad;
    r.hi += pad;
  }
  const double step = NiceStep(r.span(), kTickTarget);
  return {std::floor(r.lo / step + 1e-9) * step, std::ceil(r.hi / step - 1e-9) * step};
}

std::string TickLabel(double value, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  return absl::StrFormat("%.*f", decimals, value);
}

std::string Px(double v) { return absl::StrFormat("%.1f", v); }

}  // namespace

std::string EscapeHtml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  if (!(hi > lo)) return {lo};
  const double step = NiceStep(hi - lo, target);
  std::vector<double> ticks;
  const double first = std::ceil(lo / step - 1e-9);
  for (int i = 0;; ++i) {
    double v = (first + i) * step;
    if (v > hi + step * 1e-9) break;
    if (std::abs(v) < step * 1e-9) v = 0;
    ticks.push_back(v);
  }
  return ticks;
}

std::string LineChart(const std::vector<ChartSeries>& series, const ChartOptions& options) {
  const double width = options.width_px;
  const double height = options.height_px;
  const double plot_w = std::max(10.0, width - kMarginLeft - kMarginRight);
  const double plot_h = std::max(10.0, height - kMarginTop - kMarginBottom);
  const double left = kMarginLeft;
  const double top = kMarginTop;
  const double bottom = top + plot_h;

  const std::string title = EscapeHtml(options.title);
  std::string svg = absl::StrFormat(
      "<svg class=\"chart\" viewBox=\"0 0 %d %d\" width=\"%d\" height=\"%d\" role=\"img\" aria-label=\"%s\" "
      "font-family=\"sans-serif\" font-size=\"11\">\n<title>%s</title>\n",
      options.width_px, options.height_px, options.width_px, options.height_px, title, title);
  absl::StrAppend(&svg, "<text x=\"", Px(left + plot_w / 2), "\" y=\"20\" text-anchor=\"middle\" font-size=\"13\" ",
                  "font-weight=\"bold\">", title, "</text>\n");
  absl::StrAppend(&svg, "<rect x=\"", Px(left), "\" y=\"", Px(top), "\" width=\"", Px(plot_w), "\" height=\"",
                  Px(plot_h), "\" fill=\"#ffffff\" stroke=\"#444444\"/>\n");
  absl::StrAppend(&svg, "<text x=\"", Px(left + plot_w / 2), "\" y=\"", Px(height - 8), "\" text-anchor=\"middle\">",
                  EscapeHtml(options.x_label), "</text>\n");
  absl::StrAppend(&svg, "<text transform=\"translate(14 ", Px(top + plot_h / 2), ") rotate(-90)\" ",
                  "text-anchor=\"middle\">", EscapeHtml(options.y_label), "</text>\n");

  bool any = false;
  Range x{INFINITY, -INFINITY}, y{INFINITY, -INFINITY};
  for (const ChartSeries& s : series) {
    for (const ChartPoint& p : s.points) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
      any = true;
      x = {std::min(x.lo, p.x), std::max(x.hi, p.x)};
      y = {std::min(y.lo, p.y), std::max(y.hi, p.y)};
    }
  }
  if (!any) {
    absl::StrAppend(&svg, "<text x=\"", Px(left + plot_w / 2), "\" y=\"", Px(top + plot_h / 2),
                    "\" text-anchor=\"middle\" fill=\"#777777\">no data</text>\n</svg>\n");
    return svg;
  }
  x = NiceRange(x, options.x_from_zero);
  y = NiceRange(y, options.y_from_zero);
  if (options.equal_aspect) {
    // The same metres per pixel on both axes: the tighter axis is widened about its centre.
    const double per_px = std::max(x.span() / plot_w, y.span() / plot_h);
    const double cx = (x.lo + x.hi) / 2, cy = (y.lo + y.hi) / 2;
    x = {cx - per_px * plot_w / 2, cx + per_px * plot_w / 2};
    y = {cy - per_px * plot_h / 2, cy + per_px * plot_h / 2};
  }
  const auto sx = [&](double v) { return left + (v - x.lo) / x.span() * plot_w; };
  const auto sy = [&](double v) { return bottom - (v - y.lo) / y.span() * plot_h; };

  const double x_step = NiceStep(x.span(), kTickTarget);
  for (const double t : NiceTicks(x.lo, x.hi, kTickTarget)) {
    const std::string px = Px(sx(t));
    absl::StrAppend(&svg, "<line x1=\"", px, "\" y1=\"", Px(top), "\" x2=\"", px, "\" y2=\"", Px(bottom),
                    "\" stroke=\"#e4e4e4\"/><line x1=\"", px, "\" y1=\"", Px(bottom), "\" x2=\"", px, "\" y2=\"",
                    Px(bottom + 4), "\" stroke=\"#444444\"/><text x=\"", px, "\" y=\"", Px(bottom + 16),
                    "\" text-anchor=\"middle\">", TickLabel(t, x_step), "</text>\n");
  }
  const double y_step = NiceStep(y.span(), kTickTarget);
  for (const double t : NiceTicks(y.lo, y.hi, kTickTarget)) {
    const std::string py = Px(sy(t));
    absl::StrAppend(&svg, "<line x1=\"", Px(left), "\" y1=\"", py, "\" x2=\"", Px(left + plot_w), "\" y2=\"", py,
                    "\" stroke=\"#e4e4e4\"/><line x1=\"", Px(left - 4), "\" y1=\"", py, "\" x2=\"", Px(left),
                    "\" y2=\"", py, "\" stroke=\"#444444\"/><text x=\"", Px(left - 7), "\" y=\"", py,
                    "\" text-anchor=\"end\" dominant-baseline=\"middle\">", TickLabel(t, y_step), "</text>\n");
  }

  double legend_y = top + 8;
  for (const ChartSeries& s : series) {
    const std::string color = EscapeHtml(s.color);
    const std::string dash = s.dashed ? " stroke-dasharray=\"6 4\"" : "";
    std::string points;
    int drawn = 0;
    for (const ChartPoint& p : s.points) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
      absl::StrAppend(&points, drawn++ == 0 ? "" : " ", Px(sx(p.x)), ",", Px(sy(p.y)));
    }
    if (drawn > 1) {
      absl::StrAppend(&svg, "<polyline fill=\"none\" stroke=\"", color, "\" stroke-width=\"1.6\"", dash,
                      " points=\"", points, "\"/>\n");
    }
    if (s.markers || drawn == 1) {
      for (const ChartPoint& p : s.points) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
        absl::StrAppend(&svg, "<circle cx=\"", Px(sx(p.x)), "\" cy=\"", Px(sy(p.y)), "\" r=\"3\" fill=\"", color,
                        "\"/>");
      }
      absl::StrAppend(&svg, "\n");
    }
    const double lx = left + plot_w + 12;
    absl::StrAppend(&svg, "<line x1=\"", Px(lx), "\" y1=\"", Px(legend_y), "\" x2=\"", Px(lx + 22), "\" y2=\"",
                    Px(legend_y), "\" stroke=\"", color, "\" stroke-width=\"2\"", dash, "/><text x=\"",
                    Px(lx + 28), "\" y=\"", Px(legend_y), "\" dominant-baseline=\"middle\">", EscapeHtml(s.label),
                    "</text>\n");
    legend_y += 16;
  }
  absl::StrAppend(&svg, "</svg>\n");
  return svg;
}

}  // namespace altpilot::eval::internal

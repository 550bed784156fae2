#ifndef ALTPILOT_CLIENTS_EVAL_INTERNAL_SVG_CHART_H_
#define ALTPILOT_CLIENTS_EVAL_INTERNAL_SVG_CHART_H_

#include <string>
#include <string_view>
#include <vector>

// Self-contained inline SVG line charts for report.html: no scripts, fonts or external references.
namespace altpilot::eval::internal {

// `text` with & < > " ' replaced by entities: safe inside HTML/SVG text and quoted attributes.
std::string EscapeHtml(std::string_view text);

struct ChartPoint {
  double x = 0;
  double y = 0;
};

struct ChartSeries {
  std::string label{};            // legend text (escaped when drawn)
  std::string color = "#000000";  // a CSS colour; must come from code, never from data
  std::vector<ChartPoint> points{};  // drawn in order; non-finite points are skipped
  bool markers = false;           // a dot at each point (for sparse curves)
  bool dashed = false;
};

struct ChartOptions {
  std::string title{};
  std::string x_label{};
  std::string y_label{};
  // One data unit is as long on x as on y (maps and trajectories).
  bool equal_aspect = false;
  // Lower ends of the axes include 0 (errors, distances, recall).
  bool x_from_zero = false;
  bool y_from_zero = false;
  int width_px = 640;
  int height_px = 400;
};

// Tick positions covering [lo, hi] at a 1/2/5·10^k step, about `target` of them. Precondition:
// lo <= hi, both finite.
std::vector<double> NiceTicks(double lo, double hi, int target);

// One <svg> element: frame, grid, ticks with labels, axis labels, title, one polyline per series
// and a legend to the right of the plot. With no drawable point the chart says "no data".
std::string LineChart(const std::vector<ChartSeries>& series, const ChartOptions& options);

}  // namespace altpilot::eval::internal

#endif  // ALTPILOT_CLIENTS_EVAL_INTERNAL_SVG_CHART_H_

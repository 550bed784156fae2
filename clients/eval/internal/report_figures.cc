#include "clients/eval/internal/report_figures.h"

#include <algorithm>
#include <tuple>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "clients/eval/internal/report_tables.h"
#include "clients/eval/internal/svg_chart.h"
#include "clients/eval/report.h"
#include "clients/eval/statistics.h"

namespace altpilot::eval::internal {
namespace {

constexpr const char* kTruthColor = "#000000";

// Completed open-loop runs at map noise 0 with error-free landmarks, optionally of one map/method.
RunFilter CleanOpenLoop(std::optional<std::string> map, std::optional<std::string> method) {
  return RunFilter{kModeOpenLoop, std::move(map), std::move(method), CleanCondition(0), std::nullopt};
}

// The runs (one per method, in the paper's order) of the first scenario/seed on `map` that has a trace.
std::vector<const RunRecord*> FirstTracedRuns(const std::vector<RunRecord>& records, const std::string& map) {
  std::vector<const RunRecord*> traced;
  for (const RunRecord* r : SelectRuns(records, CleanOpenLoop(map, std::nullopt))) {
    if (!r->trace.empty()) traced.push_back(r);
  }
  if (traced.empty()) return {};
  const auto key = [](const RunRecord* r) { return std::make_tuple(r->spec.scenario, r->spec.seed); };
  const auto first = key(*std::min_element(traced.begin(), traced.end(),
                                           [&](const RunRecord* a, const RunRecord* b) { return key(a) < key(b); }));
  std::vector<std::string> methods;
  for (const RunRecord* r : traced) methods.push_back(r->spec.method);
  std::vector<const RunRecord*> runs;
  for (const std::string& m : OrderMethods(methods)) {
    for (const RunRecord* r : traced) {
      if (key(r) == first && r->spec.method == m) {
        runs.push_back(r);
        break;
      }
    }
  }
  return runs;
}

// One series per run: `y` against `x` of each trace point.
template <typename X, typename Y>
std::vector<ChartSeries> TraceSeries(const std::vector<const RunRecord*>& runs, X x, Y y) {
  std::vector<ChartSeries> series;
  for (const RunRecord* r : runs) {
    ChartSeries s{MethodLabel(r->spec.method), MethodColor(r->spec.method), {}};
    for (const TracePoint& p : r->trace) s.points.push_back({x(p), y(p)});
    series.push_back(std::move(s));
  }
  return series;
}

FigureGroup MapFigures(const std::vector<RunRecord>& records, const std::string& map) {
  FigureGroup group{map, "", {}};
  const std::vector<const RunRecord*> runs = FirstTracedRuns(records, map);
  if (runs.empty()) {
    group.note = "No open-loop run at 0 % map noise with a trace.";
    return group;
  }
  const RunRecord& first = *runs.front();
  group.note = absl::StrFormat("Open loop, 0 %% map noise, scenario %d, seed %d; map frame.", first.spec.scenario,
                               first.spec.seed);
  ChartSeries truth{"truth", kTruthColor, {}};
  for (const TracePoint& p : first.trace) truth.points.push_back({p.true_x, p.true_y});
  std::vector<ChartSeries> paths = {truth};
  for (ChartSeries& s : TraceSeries(runs, [](const TracePoint& p) { return p.est_x; },
                                    [](const TracePoint& p) { return p.est_y; })) {
    paths.push_back(std::move(s));
  }
  group.svgs.push_back(LineChart(paths, {.title = absl::StrCat(map, ": estimated vs true trajectory"),
                                         .x_label = "x (m)",
                                         .y_label = "y (m)",
                                         .equal_aspect = true,
                                         .height_px = 480}));
  const auto distance = [](const TracePoint& p) { return p.distance_m; };
  group.svgs.push_back(LineChart(TraceSeries(runs, distance, [](const TracePoint& p) { return p.sigma_m; }),
                                 {.title = absl::StrCat(map, ": uncertainty along the route"),
                                  .x_label = "distance driven (m)",
                                  .y_label = "σ (m)",
                                  .x_from_zero = true,
                                  .y_from_zero = true}));
  group.svgs.push_back(LineChart(TraceSeries(runs, distance, [](const TracePoint& p) { return p.error_m; }),
                                 {.title = absl::StrCat(map, ": position error along the route"),
                                  .x_label = "distance driven (m)",
                                  .y_label = "error (m)",
                                  .x_from_zero = true,
                                  .y_from_zero = true}));
  return group;
}

// Per method, the median of `metric` over the runs of `filter_at(x)` for each x (as in the tables);
// empty when nothing was measured.
template <typename FilterAt>
std::vector<ChartSeries> CurveSeries(const std::vector<RunRecord>& records, const std::vector<double>& xs,
                                     FilterAt filter_at, Metric metric) {
  std::vector<std::string> all;
  for (const RunRecord& r : records) all.push_back(r.spec.method);
  std::vector<ChartSeries> series;
  for (const std::string& m : OrderMethods(all)) {
    ChartSeries s{MethodLabel(m), MethodColor(m), {}, true};
    for (const double x : xs) {
      RunFilter f = filter_at(x);
      f.method = m;
      const std::optional<double> median = Median(Values(SelectRuns(records, f), metric));
      if (median) s.points.push_back({x, *median});
    }
    if (!s.points.empty()) series.push_back(std::move(s));
  }
  return series;
}

// Per method, the median of metrics[i] at x = xs[i] (K for Recall@K, r for DCLR(r)) over clean open-loop runs.
std::vector<ChartSeries> ParameterSeries(const std::vector<RunRecord>& records, const std::vector<double>& xs,
                                         const std::vector<Metric>& metrics) {
  std::vector<std::string> all;
  for (const RunRecord& r : records) all.push_back(r.spec.method);
  std::vector<ChartSeries> series;
  for (const std::string& m : OrderMethods(all)) {
    ChartSeries s{MethodLabel(m), MethodColor(m), {}, true};
    for (size_t i = 0; i < xs.size(); ++i) {
      const std::optional<double> median = Median(Values(SelectRuns(records, CleanOpenLoop(std::nullopt, m)), metrics[i]));
      if (median) s.points.push_back({xs[i], *median});
    }
    if (!s.points.empty()) series.push_back(std::move(s));
  }
  return series;
}

}  // namespace

std::string MethodColor(const std::string& method) {
  if (method == "deadreck") return "#d62728";
  if (method == "maplite") return "#ff7f0e";
  if (method == "altpilot-l") return "#2ca02c";
  if (method == "altpilot") return "#1f77b4";
  static const char* const kOthers[] = {"#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22"};
  size_t h = 0;
  for (const char c : method) h = h * 31 + static_cast<unsigned char>(c);
  return kOthers[h % std::size(kOthers)];
}

std::vector<FigureGroup> BuildFigures(const std::vector<RunRecord>& records) {
  std::vector<FigureGroup> groups;
  for (const std::string& map : MapsIn(records)) {
    if (!SelectRuns(records, RunFilter{kModeOpenLoop, map}).empty()) groups.push_back(MapFigures(records, map));
  }

  const std::vector<double> noises = DistinctValues(records, kModeOpenLoop, &Condition::noise_pct);
  std::vector<ChartSeries> by_noise = CurveSeries(
      records, noises, [](double noise) { return RunFilter{kModeOpenLoop, {}, {}, CleanCondition(noise), {}}; },
      &RunRecord::ape_m);
  if (!by_noise.empty()) {
    groups.push_back({"APE vs map noise", "Open loop, error-free landmarks; median over maps, scenarios and seeds.",
                      {LineChart(by_noise, {.title = "APE vs map noise",
                                            .x_label = "map noise (%)",
                                            .y_label = "APE (m)",
                                            .x_from_zero = true,
                                            .y_from_zero = true})}});
  }

  const std::vector<double> warps = DistinctValues(records, kModeOpenLoop, &Condition::warp_m);
  if (!warps.empty() && warps.back() > 0) {
    std::vector<ChartSeries> by_warp = CurveSeries(
        records, warps,
        [](double warp) {
          Condition c = CleanCondition(0);
          c.warp_m = warp;
          return RunFilter{kModeOpenLoop, {}, {}, c, {}};
        },
        &RunRecord::ape_m);
    if (!by_warp.empty()) {
      groups.push_back({"APE vs map warp", "Open loop, error-free landmarks; median over maps, scenarios and seeds.",
                        {LineChart(by_warp, {.title = "APE vs map warp",
                                             .x_label = "warp amplitude (m)",
                                             .y_label = "APE (m)",
                                             .x_from_zero = true,
                                             .y_from_zero = true})}});
    }
  }

  const std::vector<ChartSeries> recall = ParameterSeries(
      records, {1, 3, 5}, {&RunRecord::recall_at_1, &RunRecord::recall_at_3, &RunRecord::recall_at_5});
  const std::vector<ChartSeries> dclr =
      ParameterSeries(records, {5, 10, 20}, {&RunRecord::dclr_5_m, &RunRecord::dclr_10_m, &RunRecord::dclr_20_m});
  if (!recall.empty() || !dclr.empty()) {
    groups.push_back({"Topological accuracy", "Open loop, 0 % map noise, error-free landmarks; medians over runs.",
                      {LineChart(recall, {.title = "Recall@K",
                                          .x_label = "K (nearest landmarks)",
                                          .y_label = "Recall@K",
                                          .x_from_zero = true,
                                          .y_from_zero = true}),
                       LineChart(dclr, {.title = "DCLR(r)",
                                        .x_label = "r (m)",
                                        .y_label = "DCLR (m)",
                                        .x_from_zero = true,
                                        .y_from_zero = true})}});
  }

  FigureGroup sweeps{"Erroneous landmarks",
                     "Open loop, 0 % map noise. Paper: ALT-Pilot APE ≈ 3.7 m up to 40 % erroneous landmarks, "
                     "MapLite's level (10.3 m) only near 80 %.",
                     {}};
  const struct {
    double Condition::*field;
    const char* title;
    const char* x_label;
  } kSweeps[] = {{&Condition::fp_pct, "APE vs false-positive landmarks", "landmarks with a replaced tag (%)"},
                 {&Condition::fn_pct, "APE vs false-negative landmarks", "landmarks removed from the map (%)"}};
  for (const auto& sweep : kSweeps) {
    const std::vector<double> levels = SweepValues(records, sweep.field);
    if (levels.empty()) continue;
    const auto filter_at = [&](double level) {
      Condition c = CleanCondition(0);
      c.*sweep.field = level;
      return RunFilter{kModeOpenLoop, {}, {}, c, {}};
    };
    sweeps.svgs.push_back(LineChart(CurveSeries(records, levels, filter_at, &RunRecord::ape_m),
                                    {.title = sweep.title,
                                     .x_label = sweep.x_label,
                                     .y_label = "APE (m)",
                                     .x_from_zero = true,
                                     .y_from_zero = true}));
  }
  if (!sweeps.svgs.empty()) groups.push_back(std::move(sweeps));
  return groups;
}

}  // namespace altpilot::eval::internal

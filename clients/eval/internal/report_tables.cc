#include "clients/eval/internal/report_tables.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "clients/eval/report.h"
#include "clients/eval/statistics.h"

namespace altpilot::eval::internal {
namespace {

constexpr const char* kPaperLabel = "paper (CARLA)";
constexpr const char* kAllMaps = "all maps";
constexpr double kConvergeWithin[] = {50, 100, 200};

// The paper's ranges over its four CARLA scenes, one per method.
struct PaperNumbers {
  const char* deadreck;
  const char* maplite;
  const char* altpilot_l;
  const char* altpilot;
};
constexpr PaperNumbers kPaperApe0{"10.2–23.2", "6.4–15.1", "4.1–9.8", "2.3–4.5"};
constexpr PaperNumbers kPaperApe20{"20.4–66.9", "11.9–40.8", "7.1–39.2", "5.1–9.0"};
constexpr PaperNumbers kPaperConverge{kMissing, "46.9–120.5", "23.7–34.9", "23.3–32.2"};
constexpr PaperNumbers kPaperReachNear{kMissing, "3.2–3.9", kMissing, "1.49–1.53"};
constexpr PaperNumbers kPaperReachNotNear{kMissing, "11.2–14.4", kMissing, "1.57–1.76"};

std::string Paper(const PaperNumbers& p, const std::string& method) {
  if (method == "deadreck") return p.deadreck;
  if (method == "maplite") return p.maplite;
  if (method == "altpilot-l") return p.altpilot_l;
  if (method == "altpilot") return p.altpilot;
  return kMissing;
}

bool Same(double a, double b) { return std::abs(a - b) < 1e-9; }

std::string Ratio(const Tally& t) { return t.of == 0 ? kMissing : absl::StrCat(t.count, "/", t.of); }

RunFilter Filter(const char* mode, std::optional<std::string> map, std::optional<std::string> method,
                 std::optional<Condition> condition) {
  return RunFilter{mode, std::move(map), std::move(method), condition, std::nullopt};
}

// Maps (sorted) or methods (in the paper's order; ablations only where asked) of the completed
// runs of one mode.
std::vector<std::string> MapsOfMode(const std::vector<RunRecord>& records, const char* mode) {
  std::set<std::string> maps;
  for (const RunRecord* r : SelectRuns(records, RunFilter{mode})) maps.insert(r->spec.map);
  return {maps.begin(), maps.end()};
}
std::vector<std::string> MethodsOfMode(const std::vector<RunRecord>& records, const char* mode,
                                       bool ablations = false) {
  std::vector<std::string> methods;
  for (const RunRecord* r : SelectRuns(records, RunFilter{mode})) {
    if (ablations || !IsAblation(r->spec.method)) methods.push_back(r->spec.method);
  }
  return OrderMethods(std::move(methods));
}

std::string NotRun(const std::vector<RunRecord>& records, const char* mode, const char* what) {
  if (SelectRuns(records, RunFilter{mode}).empty()) return absl::StrCat("Not run: no completed ", mode, " runs.");
  return absl::StrCat("Not run: no completed ", mode, " runs ", what, ".");
}

// Maps (and "all maps" when there are several) as optional filters.
std::vector<std::pair<std::string, std::optional<std::string>>> MapRows(const std::vector<std::string>& maps) {
  std::vector<std::pair<std::string, std::optional<std::string>>> rows;
  for (const std::string& m : maps) rows.emplace_back(m, m);
  if (maps.size() > 1) rows.emplace_back(kAllMaps, std::nullopt);
  return rows;
}

Table ApeTable(const std::vector<RunRecord>& records) {
  const std::vector<std::string> methods = MethodsOfMode(records, kModeOpenLoop);
  Table t{.title = "Table I: APE (m) vs map noise and warp, open loop",
          .caption = "Landmarks without errors; per run the mean error over its ticks; cells: the median over "
                     "runs (CI: its 95 % bootstrap interval; n=runs; fail = APE > 10 m or went LOST).",
          .label_columns = 2};
  const std::vector<GeometryLevel> levels = GeometryLevels(records, kModeOpenLoop);
  if (levels.empty() || methods.empty()) {
    t.not_run = NotRun(records, kModeOpenLoop, "with error-free landmarks");
    return t;
  }
  t.header = {"map", "noise"};
  for (const std::string& m : methods) t.header.push_back(MethodLabel(m));
  const std::vector<std::string> maps = MapsOfMode(records, kModeOpenLoop);
  for (const GeometryLevel& level : levels) {
    for (const auto& [label, map] : MapRows(maps)) {
      TableRow row{{label, level.label}};
      for (const std::string& m : methods) {
        row.cells.push_back(
            MedianCell(SelectRuns(records, Filter(kModeOpenLoop, map, m, level.condition)), &RunRecord::ape_m, true));
      }
      t.rows.push_back(std::move(row));
    }
    const double noise = level.condition.noise_pct;
    if (level.condition.warp_m == 0 && (Same(noise, 0) || Same(noise, 20))) {
      TableRow row{{kPaperLabel, level.label}, true};
      for (const std::string& m : methods) row.cells.push_back(Paper(Same(noise, 0) ? kPaperApe0 : kPaperApe20, m));
      t.rows.push_back(std::move(row));
    }
  }
  return t;
}

std::vector<Censored> ConvergenceSamples(const std::vector<const RunRecord*>& runs) {
  std::vector<Censored> out;
  for (const RunRecord* r : runs) {
    if (r->converge_m) out.push_back({*r->converge_m, true});
    else out.push_back({r->distance_m, false});
  }
  return out;
}

Table ConvergeTable(const std::vector<RunRecord>& records) {
  const std::vector<std::string> methods = MethodsOfMode(records, kModeGlobal, true);
  Table t{.title = "Table II: convergence from a global start",
          .caption = "Converged: the particles' median within 5 m of the truth with position variance < 10 m², "
                     "after at least 5 updates and 10 m. Shares of all runs converged within 50 / 100 / 200 m "
                     "driven, and the Kaplan–Meier median distance to converge (runs that never converged are "
                     "censored at the distance they drove; — when fewer than half can be said to converge). "
                     "Landmarks without errors."};
  const std::vector<GeometryLevel> levels = GeometryLevels(records, kModeGlobal);
  if (levels.empty() || methods.empty()) {
    t.not_run = NotRun(records, kModeGlobal, "with error-free landmarks");
    return t;
  }
  t.header = {"map", "noise", "method"};
  t.label_columns = 3;
  t.header.insert(t.header.end(), {"runs", "≤ 50 m", "≤ 100 m", "≤ 200 m", "KM median (m)"});
  for (const GeometryLevel& level : levels) {
    for (const auto& [label, map] : MapRows(MapsOfMode(records, kModeGlobal))) {
      for (const std::string& m : methods) {
        const std::vector<const RunRecord*> runs = SelectRuns(records, Filter(kModeGlobal, map, m, level.condition));
        if (runs.empty()) continue;
        const std::vector<Censored> samples = ConvergenceSamples(runs);
        TableRow row{{label, level.label, MethodLabel(m), absl::StrCat(runs.size())}};
        for (const double within : kConvergeWithin) {
          const int n = static_cast<int>(std::lround(*ShareWithin(samples, within) * samples.size()));
          row.cells.push_back(Share(n, static_cast<int>(samples.size())));
        }
        const std::optional<double> km = KaplanMeierMedian(samples);
        row.cells.push_back(km ? absl::StrFormat("%.1f", *km) : std::string(kMissing));
        t.rows.push_back(std::move(row));
      }
    }
  }
  for (const std::string& m : methods) {
    if (Paper(kPaperConverge, m) == kMissing) continue;
    t.rows.push_back(TableRow{{kPaperLabel, "0 %", MethodLabel(m), kMissing, kMissing, kMissing, kMissing,
                               Paper(kPaperConverge, m)},
                              true});
  }
  return t;
}

Table ReachTable(const std::vector<RunRecord>& records) {
  const std::vector<std::string> methods = MethodsOfMode(records, kModeClosedLoop, true);
  Table t{.title = "Table III: closed-loop reachability (m)",
          .caption = "Distance from the final position to the goal, for goals near (within 30 m of) an "
                     "intersection and not near; median (95 % bootstrap CI; n=runs); arrived = state ARRIVED; "
                     "fail = APE > 10 m or went LOST."};
  const std::vector<double> noises = DistinctValues(records, kModeClosedLoop, &Condition::noise_pct);
  if (noises.empty()) {
    t.not_run = NotRun(records, kModeClosedLoop, "with error-free landmarks");
    return t;
  }
  const bool by_noise = noises.size() > 1;
  t.header = {"map"};
  if (by_noise) t.header.push_back("noise");
  t.header.push_back("method");
  t.label_columns = static_cast<int>(t.header.size());
  t.header.insert(t.header.end(), {"near", "not near", "arrived", "fail"});
  const auto labels = [&](const std::string& map, double noise, const std::string& method) {
    std::vector<std::string> cells{map};
    if (by_noise) cells.push_back(Percent(noise));
    cells.push_back(MethodLabel(method));
    return cells;
  };
  for (const double noise : noises) {
    for (const auto& [label, map] : MapRows(MapsOfMode(records, kModeClosedLoop))) {
      for (const std::string& m : methods) {
        RunFilter f = Filter(kModeClosedLoop, map, m, CleanCondition(noise));
        const std::vector<const RunRecord*> all = SelectRuns(records, f);
        if (all.empty()) continue;
        TableRow row{labels(label, noise, m)};
        const Tally arrived = ArrivedOf(records, f);
        f.goal_category = kNearIntersection;
        row.cells.push_back(MedianCell(SelectRuns(records, f), &RunRecord::reach_m, false));
        f.goal_category = kNotNearIntersection;
        row.cells.push_back(MedianCell(SelectRuns(records, f), &RunRecord::reach_m, false));
        row.cells.push_back(Ratio(arrived));
        const int failed = static_cast<int>(
            std::count_if(all.begin(), all.end(), [](const RunRecord* r) { return IsFailedRun(*r); }));
        row.cells.push_back(Share(failed, static_cast<int>(all.size())));
        t.rows.push_back(std::move(row));
      }
    }
  }
  for (const std::string& m : methods) {
    if (Paper(kPaperReachNear, m) == kMissing) continue;
    TableRow row{labels(kPaperLabel, 0, m), true};
    row.cells.insert(row.cells.end(), {Paper(kPaperReachNear, m), Paper(kPaperReachNotNear, m), kMissing, kMissing});
    t.rows.push_back(std::move(row));
  }
  return t;
}

Table ErroneousLandmarksTable(const std::vector<RunRecord>& records) {
  const std::vector<std::string> methods = MethodsOfMode(records, kModeOpenLoop);
  Table t{.title = "Table IV: erroneous landmarks, open loop at 0 % map noise",
          .caption = "FP: tags replaced, FN: tags removed from the map. APE median (95 % bootstrap CI; n=runs; fail %); "
                     "σ² = median over runs of the mean posterior position variance. Paper: ALT-Pilot APE ≈ "
                     "3.7 m up to 40 % erroneous landmarks, reaching MapLite's level (10.3 m) only near 80 %."};
  const std::vector<double> fps = SweepValues(records, &Condition::fp_pct);
  const std::vector<double> fns = SweepValues(records, &Condition::fn_pct);
  if (fps.empty() && fns.empty()) {
    t.not_run = "Not run: no completed open-loop runs with false-positive or false-negative landmarks.";
    return t;
  }
  struct Point {
    std::string label;
    Condition condition;
  };
  std::vector<Point> points;
  for (const double fp : fps) points.push_back({absl::StrCat("FP ", Percent(fp)), Condition{0, fp, 0, 0}});
  for (const double fn : fns) points.push_back({absl::StrCat("FN ", Percent(fn)), Condition{0, 0, fn, 0}});
  std::vector<std::string> with_variance;
  for (const std::string& m : methods) {
    for (const Point& p : points) {
      if (!Values(SelectRuns(records, Filter(kModeOpenLoop, std::nullopt, m, p.condition)), &RunRecord::variance_m2)
               .empty()) {
        with_variance.push_back(m);
        break;
      }
    }
  }
  t.header = {"erroneous"};
  for (const std::string& m : methods) t.header.push_back(absl::StrCat(MethodLabel(m), " APE (m)"));
  for (const std::string& m : with_variance) t.header.push_back(absl::StrCat(MethodLabel(m), " σ² (m²)"));
  for (const Point& p : points) {
    TableRow row{{p.label}};
    for (const std::string& m : methods) {
      row.cells.push_back(
          MedianCell(SelectRuns(records, Filter(kModeOpenLoop, std::nullopt, m, p.condition)), &RunRecord::ape_m, true));
    }
    for (const std::string& m : with_variance) {
      const std::optional<double> v =
          Median(Values(SelectRuns(records, Filter(kModeOpenLoop, std::nullopt, m, p.condition)), &RunRecord::variance_m2));
      row.cells.push_back(v ? absl::StrFormat("%.2f", *v) : std::string(kMissing));
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::string MedianOnly(const std::vector<const RunRecord*>& runs, Metric metric) {
  const std::optional<double> v = Median(Values(runs, metric));
  return v ? absl::StrFormat("%.2f", *v) : std::string(kMissing);
}

Table RecallTable(const std::vector<RunRecord>& records) {
  const std::vector<std::string> methods = MethodsOfMode(records, kModeOpenLoop, true);
  Table t{.title = "Recall@K and DCLR(r), open loop at 0 % map noise",
          .caption = "Medians over runs (error-free landmarks) of each run's mean, scored against every landmark "
                     "object of the world put through the map corruption. Recall@K: Jaccard similarity of the K "
                     "landmarks nearest the truth and the estimate; DCLR(r) = max(0, ‖p − l‖ − r) in m, l the "
                     "landmark nearest the truth; truth DCLR(10): what the truth itself scores (landmark spacing)."};
  if (SelectRuns(records, Filter(kModeOpenLoop, std::nullopt, std::nullopt, CleanCondition(0))).empty()) {
    t.not_run = NotRun(records, kModeOpenLoop, "at 0 % map noise with error-free landmarks");
    return t;
  }
  t.header = {"method", "runs", "Recall@1", "Recall@3", "Recall@5", "DCLR(5)", "DCLR(10)", "DCLR(20)",
              "truth DCLR(10)"};
  const Metric metrics[] = {&RunRecord::recall_at_1, &RunRecord::recall_at_3, &RunRecord::recall_at_5,
                            &RunRecord::dclr_5_m,    &RunRecord::dclr_10_m,   &RunRecord::dclr_20_m,
                            &RunRecord::truth_dclr_10_m};
  for (const std::string& m : methods) {
    const std::vector<const RunRecord*> runs =
        SelectRuns(records, Filter(kModeOpenLoop, std::nullopt, m, CleanCondition(0)));
    if (runs.empty()) continue;
    TableRow row{{MethodLabel(m), absl::StrCat(runs.size())}};
    for (const Metric metric : metrics) row.cells.push_back(MedianOnly(runs, metric));
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace

std::vector<double> Values(const std::vector<const RunRecord*>& runs, Metric metric) {
  std::vector<double> v;
  for (const RunRecord* r : runs) {
    const std::optional<double>& x = r->*metric;
    if (x && std::isfinite(*x)) v.push_back(*x);
  }
  return v;
}

std::string MedianCell(const std::vector<const RunRecord*>& runs, Metric metric, bool failures) {
  const std::vector<double> v = Values(runs, metric);
  if (v.empty()) return kMissing;
  std::string tail = absl::StrCat("n=", v.size());
  if (failures) {
    const auto failed = std::count_if(runs.begin(), runs.end(), [](const RunRecord* r) { return IsFailedRun(*r); });
    absl::StrAppend(&tail, absl::StrFormat("; fail %.0f %%", 100.0 * failed / runs.size()));
  }
  const double median = *Median(v);
  if (v.size() == 1) return absl::StrFormat("%.2f (%s)", median, tail);
  const Interval ci = *BootstrapMedianCi(v, kBootstrapResamples, kBootstrapSeed);
  return absl::StrFormat("%.2f (CI %.2f to %.2f; %s)", median, ci.lo, ci.hi, tail);
}

std::string Share(int count, int of) {
  return of == 0 ? kMissing : absl::StrFormat("%d/%d (%.0f %%)", count, of, 100.0 * count / of);
}

bool IsAblation(const std::string& method) {
  return method == "altpilot-noscale" || method == "altpilot-noneg" || method == "altpilot-plain";
}

std::vector<GeometryLevel> GeometryLevels(const std::vector<RunRecord>& records, const std::string& mode) {
  std::vector<GeometryLevel> out;
  for (const double noise : DistinctValues(records, mode, &Condition::noise_pct)) {
    out.push_back({Percent(noise), CleanCondition(noise)});
  }
  for (const double warp : DistinctValues(records, mode, &Condition::warp_m)) {
    if (warp <= 0) continue;
    Condition c;
    c.warp_m = warp;
    out.push_back({absl::StrFormat("warp %g m", warp), c});
  }
  return out;
}

std::string MethodLabel(const std::string& method) {
  if (method == "deadreck") return "DeadReck";
  if (method == "maplite") return "MapLite";
  if (method == "altpilot-l") return "ALT-Pilot(L)";
  if (method == "altpilot") return "ALT-Pilot";
  if (method == "altpilot-noscale") return "ALT-Pilot w/o scale state";
  if (method == "altpilot-noneg") return "ALT-Pilot w/o negative information";
  if (method == "altpilot-plain") return "ALT-Pilot, plain resampling";
  return method;
}

std::vector<std::string> OrderMethods(std::vector<std::string> methods) {
  static const std::vector<std::string> kPaperOrder = {"deadreck",         "maplite",        "altpilot-l", "altpilot",
                                                       "altpilot-noscale", "altpilot-noneg", "altpilot-plain"};
  const auto rank = [](const std::string& m) {
    return std::find(kPaperOrder.begin(), kPaperOrder.end(), m) - kPaperOrder.begin();
  };
  std::sort(methods.begin(), methods.end(), [&](const std::string& a, const std::string& b) {
    return rank(a) != rank(b) ? rank(a) < rank(b) : a < b;
  });
  methods.erase(std::unique(methods.begin(), methods.end()), methods.end());
  return methods;
}

std::vector<std::string> MapsIn(const std::vector<RunRecord>& records) {
  std::set<std::string> maps;
  for (const RunRecord& r : records) maps.insert(r.spec.map);
  return {maps.begin(), maps.end()};
}

std::string Percent(double pct) { return absl::StrFormat("%g %%", pct); }

Condition CleanCondition(double noise_pct) { return Condition{noise_pct, 0, 0, 0, 0}; }

std::vector<double> DistinctValues(const std::vector<RunRecord>& records, const std::string& mode,
                                   double Condition::*field) {
  std::vector<double> values;
  for (const RunRecord* r : SelectRuns(records, RunFilter{mode})) {
    Condition rest = r->spec.condition;
    rest.*field = 0;
    if (rest.noise_pct == 0 && rest.fp_pct == 0 && rest.fn_pct == 0 && rest.landmark_noise_m == 0 &&
        rest.warp_m == 0) {
      values.push_back(r->spec.condition.*field);
    }
  }
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end(), Same), values.end());
  return values;
}

std::vector<double> SweepValues(const std::vector<RunRecord>& records, double Condition::*field) {
  std::vector<double> values = DistinctValues(records, kModeOpenLoop, field);
  if (values.empty() || values.back() <= 0) return {};
  return values;
}

ReportTables BuildTables(const std::vector<RunRecord>& records) {
  ReportTables out;
  out.runs = static_cast<int>(records.size());
  out.maps = static_cast<int>(MapsIn(records).size());
  out.tables = {ApeTable(records),        ConvergeTable(records),    ReachTable(records),
                ErroneousLandmarksTable(records), RecallTable(records), ConsistencyTable(records),
                PairedTable(records),     AblationTable(records)};
  for (const RunRecord& r : records) {
    if (r.error.empty()) continue;
    out.failures.push_back(absl::StrFormat("%s, %s, %s, scenario %d, seed %d, %s: %s", r.spec.map,
                                           MethodLabel(r.spec.method), r.spec.mode, r.spec.scenario, r.spec.seed,
                                           Percent(r.spec.condition.noise_pct), r.error));
  }
  return out;
}

}  // namespace altpilot::eval::internal

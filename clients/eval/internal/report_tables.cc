#include "clients/eval/internal/report_tables.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "clients/eval/report.h"

namespace altpilot::eval::internal {
namespace {

constexpr const char* kMissing = "—";
constexpr const char* kPaperLabel = "paper (CARLA)";
constexpr const char* kAllMaps = "all maps";

// The paper's ranges over its four CARLA scenes (DESIGN.md §5), one per method.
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

std::string MeanStd(const Summary& s) {
  if (s.n == 0) return kMissing;
  if (s.n == 1) return absl::StrFormat("%.2f", s.mean);
  return absl::StrFormat("%.2f ± %.2f", s.mean, s.stddev);
}
std::string Cell(const Summary& s) { return s.n == 0 ? kMissing : absl::StrCat(MeanStd(s), " (n=", s.n, ")"); }
std::string MeanCell(const Summary& s) { return s.n == 0 ? kMissing : absl::StrFormat("%.2f", s.mean); }
std::string Ratio(const Tally& t) { return t.of == 0 ? kMissing : absl::StrCat(t.count, "/", t.of); }

RunFilter Filter(const char* mode, std::optional<std::string> map, std::optional<std::string> method,
                 std::optional<Condition> condition) {
  return RunFilter{mode, std::move(map), std::move(method), condition, std::nullopt};
}

// Maps (sorted) or methods (in the paper's order) of the completed runs of one mode.
std::vector<std::string> MapsOfMode(const std::vector<RunRecord>& records, const char* mode) {
  std::set<std::string> maps;
  for (const RunRecord* r : SelectRuns(records, RunFilter{mode})) maps.insert(r->spec.map);
  return {maps.begin(), maps.end()};
}
std::vector<std::string> MethodsOfMode(const std::vector<RunRecord>& records, const char* mode) {
  std::vector<std::string> methods;
  for (const RunRecord* r : SelectRuns(records, RunFilter{mode})) methods.push_back(r->spec.method);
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
  Table t{.title = "Table I: APE (m) vs map noise, open loop",
          .caption = "Landmarks without errors; mean ± sample std over runs (n=runs).",
          .label_columns = 2};
  const std::vector<double> noises = DistinctValues(records, kModeOpenLoop, &Condition::noise_pct);
  if (noises.empty()) {
    t.not_run = NotRun(records, kModeOpenLoop, "with error-free landmarks");
    return t;
  }
  t.header = {"map", "noise"};
  for (const std::string& m : methods) t.header.push_back(MethodLabel(m));
  const std::vector<std::string> maps = MapsOfMode(records, kModeOpenLoop);
  for (const double noise : noises) {
    for (const auto& [label, map] : MapRows(maps)) {
      TableRow row{{label, Percent(noise)}};
      for (const std::string& m : methods) {
        row.cells.push_back(Cell(MeanOf(records, Filter(kModeOpenLoop, map, m, CleanCondition(noise)),
                                        &RunRecord::ape_m)));
      }
      t.rows.push_back(std::move(row));
    }
    if (Same(noise, 0) || Same(noise, 20)) {
      TableRow row{{kPaperLabel, Percent(noise)}, true};
      for (const std::string& m : methods) row.cells.push_back(Paper(Same(noise, 0) ? kPaperApe0 : kPaperApe20, m));
      t.rows.push_back(std::move(row));
    }
  }
  return t;
}

Table ConvergeTable(const std::vector<RunRecord>& records) {
  const std::vector<std::string> methods = MethodsOfMode(records, kModeGlobal);
  Table t{.title = "Table II: distance to converge (m), global start",
          .caption = "Mean over the runs that converged ± sample std; \"converged k/n\" counts the runs "
                     "that converged at all (landmarks without errors)."};
  const std::vector<double> noises = DistinctValues(records, kModeGlobal, &Condition::noise_pct);
  if (noises.empty()) {
    t.not_run = NotRun(records, kModeGlobal, "with error-free landmarks");
    return t;
  }
  const bool by_noise = noises.size() > 1;
  t.header = {"map"};
  if (by_noise) t.header.push_back("noise");
  t.label_columns = static_cast<int>(t.header.size());
  for (const std::string& m : methods) t.header.push_back(MethodLabel(m));
  for (const double noise : noises) {
    for (const auto& [label, map] : MapRows(MapsOfMode(records, kModeGlobal))) {
      TableRow row{{label}};
      if (by_noise) row.cells.push_back(Percent(noise));
      for (const std::string& m : methods) {
        const RunFilter f = Filter(kModeGlobal, map, m, CleanCondition(noise));
        const Tally converged = ConvergedOf(records, f);
        row.cells.push_back(converged.of == 0 ? kMissing
                                              : absl::StrCat(MeanStd(MeanOf(records, f, &RunRecord::converge_m)),
                                                             ", converged ", Ratio(converged)));
      }
      t.rows.push_back(std::move(row));
    }
  }
  TableRow paper{{kPaperLabel}, true};
  if (by_noise) paper.cells.push_back(Percent(0));
  for (const std::string& m : methods) paper.cells.push_back(Paper(kPaperConverge, m));
  t.rows.push_back(std::move(paper));
  return t;
}

Table ReachTable(const std::vector<RunRecord>& records) {
  const std::vector<std::string> methods = MethodsOfMode(records, kModeClosedLoop);
  Table t{.title = "Table III: closed-loop reachability (m)",
          .caption = "Distance from the final position to the goal, for goals near (within 30 m of) an "
                     "intersection and not near; mean ± sample std (n=runs); arrived = state ARRIVED."};
  const std::vector<double> noises =
      DistinctValues(records, kModeClosedLoop, &Condition::noise_pct);
  if (noises.empty()) {
    t.not_run = NotRun(records, kModeClosedLoop, "with error-free landmarks");
    return t;
  }
  const bool by_noise = noises.size() > 1;
  t.header = {"map"};
  if (by_noise) t.header.push_back("noise");
  t.header.push_back("method");
  t.label_columns = static_cast<int>(t.header.size());
  t.header.insert(t.header.end(), {"near", "not near", "arrived"});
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
        if (SelectRuns(records, f).empty()) continue;
        TableRow row{labels(label, noise, m)};
        const Tally arrived = ArrivedOf(records, f);
        f.goal_category = kNearIntersection;
        row.cells.push_back(Cell(MeanOf(records, f, &RunRecord::reach_m)));
        f.goal_category = kNotNearIntersection;
        row.cells.push_back(Cell(MeanOf(records, f, &RunRecord::reach_m)));
        row.cells.push_back(Ratio(arrived));
        t.rows.push_back(std::move(row));
      }
    }
  }
  for (const std::string& m : methods) {
    if (Paper(kPaperReachNear, m) == kMissing) continue;
    TableRow row{labels(kPaperLabel, 0, m), true};
    row.cells.insert(row.cells.end(), {Paper(kPaperReachNear, m), Paper(kPaperReachNotNear, m), kMissing});
    t.rows.push_back(std::move(row));
  }
  return t;
}

Table ErroneousLandmarksTable(const std::vector<RunRecord>& records) {
  const std::vector<std::string> methods = MethodsOfMode(records, kModeOpenLoop);
  Table t{.title = "Table IV: erroneous landmarks, open loop at 0 % map noise",
          .caption = "FP: tags replaced, FN: tags removed from the map. APE mean ± sample std (n=runs); "
                     "σ² = mean posterior position variance. Paper: ALT-Pilot APE ≈ 3.7 m up to 40 % "
                     "erroneous landmarks, reaching MapLite's level (10.3 m) only near 80 %."};
  const std::vector<double> fps = SweepValues(records, &Condition::fp_pct);
  const std::vector<double> fns = SweepValues(records, &Condition::fn_pct);
  const bool fp_sweep = !fps.empty();
  const bool fn_sweep = !fns.empty();
  if (!fp_sweep && !fn_sweep) {
    t.not_run = "Not run: no completed open-loop runs with false-positive or false-negative landmarks.";
    return t;
  }
  struct Point {
    std::string label;
    Condition condition;
  };
  std::vector<Point> points;
  if (fp_sweep) {
    for (const double fp : fps) points.push_back({absl::StrCat("FP ", Percent(fp)), Condition{0, fp, 0, 0}});
  }
  if (fn_sweep) {
    for (const double fn : fns) points.push_back({absl::StrCat("FN ", Percent(fn)), Condition{0, 0, fn, 0}});
  }
  std::vector<std::string> with_variance;
  for (const std::string& m : methods) {
    for (const Point& p : points) {
      if (MeanOf(records, Filter(kModeOpenLoop, std::nullopt, m, p.condition), &RunRecord::variance_m2).n > 0) {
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
      row.cells.push_back(Cell(MeanOf(records, Filter(kModeOpenLoop, std::nullopt, m, p.condition), &RunRecord::ape_m)));
    }
    for (const std::string& m : with_variance) {
      row.cells.push_back(
          MeanCell(MeanOf(records, Filter(kModeOpenLoop, std::nullopt, m, p.condition), &RunRecord::variance_m2)));
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

Table RecallTable(const std::vector<RunRecord>& records) {
  const std::vector<std::string> methods = MethodsOfMode(records, kModeOpenLoop);
  Table t{.title = "Recall@K and DCLR(r), open loop at 0 % map noise",
          .caption = "Means over runs with error-free landmarks. Recall@K: Jaccard similarity of the K "
                     "landmarks nearest the truth and the estimate; DCLR(r) = max(0, ‖p − l‖ − r) in m."};
  if (SelectRuns(records, Filter(kModeOpenLoop, std::nullopt, std::nullopt, CleanCondition(0))).empty()) {
    t.not_run = NotRun(records, kModeOpenLoop, "at 0 % map noise with error-free landmarks");
    return t;
  }
  t.header = {"method", "runs", "Recall@1", "Recall@3", "Recall@5", "DCLR(5)", "DCLR(10)", "DCLR(20)"};
  const Metric metrics[] = {&RunRecord::recall_at_1, &RunRecord::recall_at_3, &RunRecord::recall_at_5,
                            &RunRecord::dclr_5_m,    &RunRecord::dclr_10_m,   &RunRecord::dclr_20_m};
  for (const std::string& m : methods) {
    const std::vector<const RunRecord*> runs =
        SelectRuns(records, Filter(kModeOpenLoop, std::nullopt, m, CleanCondition(0)));
    if (runs.empty()) continue;
    TableRow row{{MethodLabel(m), absl::StrCat(runs.size())}};
    for (const Metric metric : metrics) row.cells.push_back(MeanCell(Summarize(runs, metric)));
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace

std::string MethodLabel(const std::string& method) {
  if (method == "deadreck") return "DeadReck";
  if (method == "maplite") return "MapLite";
  if (method == "altpilot-l") return "ALT-Pilot(L)";
  if (method == "altpilot") return "ALT-Pilot";
  return method;
}

std::vector<std::string> OrderMethods(std::vector<std::string> methods) {
  static const std::vector<std::string> kPaperOrder = {"deadreck", "maplite", "altpilot-l", "altpilot"};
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

Condition CleanCondition(double noise_pct) { return Condition{noise_pct, 0, 0, 0}; }

std::vector<double> DistinctValues(const std::vector<RunRecord>& records, const std::string& mode,
                                   double Condition::*field) {
  std::vector<double> values;
  for (const RunRecord* r : SelectRuns(records, RunFilter{mode})) {
    Condition rest = r->spec.condition;
    rest.*field = 0;
    if (rest.noise_pct == 0 && rest.fp_pct == 0 && rest.fn_pct == 0 && rest.landmark_noise_m == 0) {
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
  out.tables = {ApeTable(records), ConvergeTable(records), ReachTable(records), ErroneousLandmarksTable(records),
                RecallTable(records)};
  for (const RunRecord& r : records) {
    if (r.error.empty()) continue;
    out.failures.push_back(absl::StrFormat("%s, %s, %s, scenario %d, seed %d, %s: %s", r.spec.map,
                                           MethodLabel(r.spec.method), r.spec.mode, r.spec.scenario, r.spec.seed,
                                           Percent(r.spec.condition.noise_pct), r.error));
  }
  return out;
}

}  // namespace altpilot::eval::internal

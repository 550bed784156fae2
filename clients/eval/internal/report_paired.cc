// The tables that say how far to trust the others: consistency, paired method comparisons
// (Wilcoxon signed-rank over runs that share map, scenario, seed and condition) and the ablation
// rows of ALT-Pilot's own additions.
#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "clients/eval/internal/report_tables.h"
#include "clients/eval/report.h"
#include "clients/eval/statistics.h"

namespace altpilot::eval::internal {
namespace {

constexpr const char* kReference = "altpilot";

// What makes two runs of different methods a pair: the same map, scenario, seed and condition.
using PairKey = std::tuple<std::string, int, uint64_t>;

std::map<PairKey, double> ApeByPair(const std::vector<RunRecord>& records, const std::string& method,
                                    const Condition& condition) {
  std::map<PairKey, double> out;
  for (const RunRecord* r : SelectRuns(records, RunFilter{kModeOpenLoop, std::nullopt, method, condition})) {
    if (r->ape_m && std::isfinite(*r->ape_m)) out[{r->spec.map, r->spec.scenario, r->spec.seed}] = *r->ape_m;
  }
  return out;
}

std::string PValue(const std::optional<WilcoxonResult>& w) {
  if (!w) return kMissing;
  const std::string p = w->p < 0.001 ? std::string("< 0.001") : absl::StrFormat("%.3f", w->p);
  return absl::StrCat(p, w->exact ? " (exact)" : "");
}

std::vector<std::string> MethodsOf(const std::vector<RunRecord>& records, const std::string& mode) {
  std::vector<std::string> methods;
  for (const RunRecord* r : SelectRuns(records, RunFilter{mode})) methods.push_back(r->spec.method);
  return OrderMethods(std::move(methods));
}
std::vector<std::string> OpenLoopMethods(const std::vector<RunRecord>& records) {
  return MethodsOf(records, kModeOpenLoop);
}

}  // namespace

Table ConsistencyTable(const std::vector<RunRecord>& records) {
  Table t{.title = "Consistency, open loop and global start at 0 % map noise",
          .caption = "Inside 95 %: share of ticks with the truth inside the estimate's 95 % position ellipse "
                     "(an honest filter is near 95 %); median over runs (95 % bootstrap CI). Confidently wrong: ticks "
                     "LOCALIZED while more than 10 m from the truth (total, and runs with any). Lost: runs that "
                     "went LOST. Fail: APE > 10 m or went LOST.",
          .label_columns = 2};
  t.header = {"mode", "method", "runs", "inside 95 % (%)", "confidently wrong ticks", "lost", "fail"};
  for (const char* mode : {kModeOpenLoop, kModeGlobal}) {
    for (const std::string& m : MethodsOf(records, mode)) {
      const std::vector<const RunRecord*> runs = SelectRuns(records, RunFilter{mode, std::nullopt, m, CleanCondition(0)});
      if (runs.empty()) continue;
      double wrong = 0;
      int with_wrong = 0, lost = 0, failed = 0;
      for (const RunRecord* r : runs) {
        wrong += r->confident_wrong_ticks.value_or(0);
        with_wrong += r->confident_wrong_ticks.value_or(0) > 0 ? 1 : 0;
        lost += r->went_lost ? 1 : 0;
        failed += IsFailedRun(*r) ? 1 : 0;
      }
      const int n = static_cast<int>(runs.size());
      t.rows.push_back(TableRow{{mode, MethodLabel(m), absl::StrCat(n), MedianCell(runs, &RunRecord::inside_95_pct, false),
                                 absl::StrFormat("%.0f (%d runs)", wrong, with_wrong), Share(lost, n), Share(failed, n)}});
    }
  }
  if (t.rows.empty()) t.not_run = "Not run: no completed open-loop or global runs at 0 % map noise with error-free landmarks.";
  return t;
}

Table PairedTable(const std::vector<RunRecord>& records) {
  Table t{.title = "Paired comparisons: ALT-Pilot against each method, open loop",
          .caption = "Pairs: runs of both methods on the same map, scenario, seed and condition. Δ = APE(ALT-Pilot) "
                     "− APE(other) in m: median (95 % bootstrap CI); negative favours ALT-Pilot. p: two-sided "
                     "Wilcoxon signed-rank test (exact without ties for n ≤ 25, else the normal approximation "
                     "with tie correction).",
          .label_columns = 2};
  const std::vector<std::string> methods = OpenLoopMethods(records);
  if (std::find(methods.begin(), methods.end(), kReference) == methods.end() || methods.size() < 2) {
    t.not_run = "Not run: needs completed open-loop runs of ALT-Pilot and of another method.";
    return t;
  }
  t.header = {"noise", "ALT-Pilot vs", "pairs", "median Δ (m)", "ALT-Pilot lower", "p"};
  for (const GeometryLevel& level : GeometryLevels(records, kModeOpenLoop)) {
    const std::map<PairKey, double> reference = ApeByPair(records, kReference, level.condition);
    for (const std::string& m : methods) {
      if (m == kReference) continue;
      std::vector<double> diffs;
      int lower = 0;
      for (const auto& [key, ape] : ApeByPair(records, m, level.condition)) {
        const auto it = reference.find(key);
        if (it == reference.end()) continue;
        diffs.push_back(it->second - ape);
        lower += it->second < ape ? 1 : 0;
      }
      if (diffs.empty()) continue;
      const double median = *Median(diffs);
      const Interval ci = *BootstrapMedianCi(diffs, kBootstrapResamples, kBootstrapSeed);
      const std::string delta = diffs.size() == 1 ? absl::StrFormat("%.2f", median)
                                                  : absl::StrFormat("%.2f (CI %.2f to %.2f)", median, ci.lo, ci.hi);
      t.rows.push_back(TableRow{{level.label, MethodLabel(m), absl::StrCat(diffs.size()), delta,
                                 absl::StrCat(lower, "/", diffs.size()), PValue(WilcoxonSignedRank(diffs))}});
    }
  }
  if (t.rows.empty()) t.not_run = "Not run: no open-loop runs of ALT-Pilot share a scenario and seed with another method.";
  return t;
}

Table AblationTable(const std::vector<RunRecord>& records) {
  Table t{.title = "Ablations: ALT-Pilot without one of its additions, open loop",
          .caption = "APE (m) over all maps: median (95 % bootstrap CI; n=runs; fail %), landmarks without errors; "
                     "the paired test against ALT-Pilot is in the table above. Inside 95 %: median share of ticks "
                     "with the truth inside the 95 % ellipse, at 0 % noise."};
  std::vector<std::string> rows;
  for (const std::string& m : OpenLoopMethods(records)) {
    if (m == kReference || IsAblation(m)) rows.push_back(m);
  }
  if (rows.size() < 2) {
    t.not_run = "Not run: no ablation (altpilot-noscale, altpilot-noneg, altpilot-plain) beside altpilot in open loop.";
    return t;
  }
  const std::vector<GeometryLevel> levels = GeometryLevels(records, kModeOpenLoop);
  t.header = {"method"};
  for (const GeometryLevel& level : levels) t.header.push_back(absl::StrCat("APE ", level.label));
  t.header.push_back("inside 95 % (%)");
  for (const std::string& m : rows) {
    TableRow row{{MethodLabel(m)}};
    for (const GeometryLevel& level : levels) {
      row.cells.push_back(MedianCell(SelectRuns(records, RunFilter{kModeOpenLoop, std::nullopt, m, level.condition}),
                                     &RunRecord::ape_m, true));
    }
    row.cells.push_back(MedianCell(SelectRuns(records, RunFilter{kModeOpenLoop, std::nullopt, m, CleanCondition(0)}),
                                   &RunRecord::inside_95_pct, false));
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace altpilot::eval::internal

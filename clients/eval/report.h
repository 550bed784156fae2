#ifndef ALTPILOT_CLIENTS_EVAL_REPORT_H_
#define ALTPILOT_CLIENTS_EVAL_REPORT_H_

#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "clients/eval/eval_types.h"

// The paper's tables and figures (docs/evaluation.md) computed from run records, with the
// paper's own numbers beside ours. Pure formatting: no I/O except WriteReports.
namespace altpilot::eval {

// Which runs enter one number. Unset fields match every run; only completed runs (empty `error`)
// are ever selected. Conditions compare every field (to 1e-9).
struct RunFilter {
  std::optional<std::string> mode = std::nullopt;  // kMode*
  std::optional<std::string> map = std::nullopt;
  std::optional<std::string> method = std::nullopt;
  std::optional<Condition> condition = std::nullopt;
  std::optional<std::string> goal_category = std::nullopt;  // kNearIntersection | kNotNearIntersection
};

std::vector<const RunRecord*> SelectRuns(const std::vector<RunRecord>& records, const RunFilter& filter);

// One metric of a RunRecord, e.g. &RunRecord::ape_m.
using Metric = std::optional<double> RunRecord::*;

// Mean and spread of a metric over runs; runs where the metric is empty (or not finite) are not
// counted.
struct Summary {
  int n = 0;
  double mean = 0;
  double stddev = 0;  // sample standard deviation; 0 when n < 2
};

Summary Summarize(const std::vector<const RunRecord*>& runs, Metric metric);
Summary MeanOf(const std::vector<RunRecord>& records, const RunFilter& filter, Metric metric);

// `count` of `of` selected runs have a property.
struct Tally {
  int count = 0;
  int of = 0;
};

// Runs with a converge_m (an empty one never converged). The mean distance to converge over the
// runs that did is MeanOf(records, filter, &RunRecord::converge_m).
Tally ConvergedOf(const std::vector<RunRecord>& records, const RunFilter& filter);
// A failed run: it went LOST at some tick, or its APE exceeds kFailureApeM (a global-start run
// that never converged has no APE: it fails).
inline constexpr double kFailureApeM = 10;
bool IsFailedRun(const RunRecord& run);

// Runs whose final state is "ARRIVED".
Tally ArrivedOf(const std::vector<RunRecord>& records, const RunFilter& filter);

// Methods present, in the paper's order (deadreck, maplite, altpilot-l, altpilot), then any other
// in name order.
std::vector<std::string> MethodsIn(const std::vector<RunRecord>& records);

// tables.md: Table I (APE vs map noise and warp), II (convergence from a global start, censored:
// shares converged within 50/100/200 m and the Kaplan–Meier median), III (closed-loop
// reachability), IV (erroneous landmarks), Recall@K/DCLR with the truth's own DCLR, consistency,
// paired comparisons (Wilcoxon signed-rank), ablations, and the failed runs. Cells read
// "median (CI lo to hi; n=runs; fail F %)" with two decimals; "—" where nothing was
// measured; sections of a mode that was not run say so. Map names are escaped for Markdown.
std::string TablesMarkdown(const std::vector<RunRecord>& records);

// report.html: one self-contained page (inline CSS and SVG; no script, font or network reference)
// with the same tables and the figures: per map the trajectories, σ and error along the route of
// the first open-loop run at 0 % noise; APE vs map noise (and warp); Recall@K; DCLR(r); APE vs FP
// and FN % (medians over runs).
std::string ReportHtml(const std::vector<RunRecord>& records);

// Writes dir/tables.md and dir/report.html (creating `dir` if needed). Each file is replaced
// atomically: written to a temporary file in `dir`, then renamed over the old one. The error
// names the path that could not be written.
absl::Status WriteReports(const std::vector<RunRecord>& records, const std::string& dir);

}  // namespace altpilot::eval

#endif  // ALTPILOT_CLIENTS_EVAL_REPORT_H_

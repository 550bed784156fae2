#ifndef ALTPILOT_CLIENTS_EVAL_INTERNAL_REPORT_TABLES_H_
#define ALTPILOT_CLIENTS_EVAL_INTERNAL_REPORT_TABLES_H_

#include <cstdint>
#include <string>
#include <vector>

#include "clients/eval/eval_types.h"
#include "clients/eval/report.h"

// The content of the report's tables, computed once and rendered both as Markdown and as HTML.
// Cells are plain text; each renderer escapes them.
namespace altpilot::eval::internal {

struct TableRow {
  std::vector<std::string> cells{};
  bool paper = false;  // the paper's numbers, not ours
};

struct Table {
  std::string title{};
  std::string caption{};   // what the cells are and what the paper reports
  std::string not_run{};   // non-empty: nothing to tabulate, and why (rows are then empty)
  int label_columns = 1;   // leading text columns; the rest are numbers
  std::vector<std::string> header{};
  std::vector<TableRow> rows{};
};

struct ReportTables {
  int runs = 0;
  int maps = 0;
  std::vector<Table> tables;
  std::vector<std::string> failures;  // one line per failed run: which run, and its error
};

ReportTables BuildTables(const std::vector<RunRecord>& records);

// The cells of the tables (shared by report_tables.cc and report_paired.cc).
inline constexpr const char* kMissing = "—";
inline constexpr int kBootstrapResamples = 2000;
inline constexpr uint64_t kBootstrapSeed = 1;
// Finite values of a metric over runs.
std::vector<double> Values(const std::vector<const RunRecord*>& runs, Metric metric);
// "median (CI lo to hi; n=N)" with the seeded bootstrap 95 % CI of the median ("median (n=1)" for one
// value; "—" for none); with `failures`, "; fail F %" inside the parentheses: the share of the
// runs (all of them, with or without the metric) that IsFailedRun.
std::string MedianCell(const std::vector<const RunRecord*>& runs, Metric metric, bool failures);
// "k/n (p %)"; "—" for n = 0.
std::string Share(int count, int of);
// ALT-Pilot without one of its additions (altpilot-noscale, -noneg, -plain).
bool IsAblation(const std::string& method);
// The map-geometry conditions run in `mode` with error-free landmarks: each map noise level
// ("10 %") and each warp level above 0 ("warp 5 m"), in that order.
struct GeometryLevel {
  std::string label;
  Condition condition;
};
std::vector<GeometryLevel> GeometryLevels(const std::vector<RunRecord>& records, const std::string& mode);
// Consistency, paired comparisons and ablations (report_paired.cc); empty tables say why.
Table ConsistencyTable(const std::vector<RunRecord>& records);
Table PairedTable(const std::vector<RunRecord>& records);
Table AblationTable(const std::vector<RunRecord>& records);

// Shared by tables and figures.
std::string MethodLabel(const std::string& method);  // "altpilot-l" → "ALT-Pilot(L)"
// Deduplicated, in the paper's order (deadreck, maplite, altpilot-l, altpilot), then by name.
std::vector<std::string> OrderMethods(std::vector<std::string> methods);
std::vector<std::string> MapsIn(const std::vector<RunRecord>& records);  // sorted
std::string Percent(double pct);                     // "15 %"
// Landmarks without errors at a given map noise.
Condition CleanCondition(double noise_pct);
// Sorted distinct values (to 1e-9) of one condition field over the completed runs of `mode` whose
// other condition fields are all 0: the levels of a one-factor sweep.
std::vector<double> DistinctValues(const std::vector<RunRecord>& records, const std::string& mode,
                                   double Condition::*field);
// The open-loop sweep of `field` (fp_pct or fn_pct), or empty when no level above 0 was run.
std::vector<double> SweepValues(const std::vector<RunRecord>& records, double Condition::*field);

}  // namespace altpilot::eval::internal

#endif  // ALTPILOT_CLIENTS_EVAL_INTERNAL_REPORT_TABLES_H_

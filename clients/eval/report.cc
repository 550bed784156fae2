#include "clients/eval/report.h"


#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string_view>
#include <system_error>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "clients/eval/internal/report_figures.h"
#include "clients/eval/internal/report_tables.h"
#include "clients/eval/internal/svg_chart.h"
#include "common/atomic_file.h"

namespace altpilot::eval {
namespace {

using internal::EscapeHtml;
using internal::ReportTables;
using internal::Table;
using internal::TableRow;

constexpr const char* kArrived = "ARRIVED";
constexpr const char* kTitle = "altpilot evaluation";
constexpr const char* kLegend =
    "Cells: median over runs (CI lo to hi: the 95 % bootstrap interval of the median, 2,000 seeded resamples; "
    "n=runs; fail: share of runs with APE > 10 m or that went LOST); — where nothing was measured.";
// Failed runs are listed, not dumped: a sweep where everything failed should still read as a report.
constexpr size_t kMaxFailuresListed = 50;
constexpr size_t kMaxErrorChars = 200;

bool SameCondition(const Condition& a, const Condition& b) {
  const auto same = [](double x, double y) { return std::abs(x - y) < 1e-9; };
  return same(a.noise_pct, b.noise_pct) && same(a.fp_pct, b.fp_pct) && same(a.fn_pct, b.fn_pct) &&
         same(a.landmark_noise_m, b.landmark_noise_m) && same(a.warp_m, b.warp_m);
}

std::string OneLine(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  return text;
}

// One line, at most kMaxErrorChars bytes, cut on a UTF-8 character boundary.
std::string Brief(const std::string& error) {
  std::string text = OneLine(error);
  if (text.size() <= kMaxErrorChars) return text;
  size_t cut = kMaxErrorChars;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return absl::StrCat(text.substr(0, cut), "…");
}

std::string FailureSummary(const ReportTables& t) {
  return absl::StrCat("Failed runs: ", t.failures.size(), " of ", t.runs, ".");
}

// Backslash-escapes what Markdown would read as table structure, emphasis, code, links or HTML.
// '_' is left alone: GitHub-flavoured Markdown does not emphasize inside words, and map file names
// are full of them.
std::string EscapeMarkdown(std::string_view text) {
  std::string out;
  for (const char c : OneLine(std::string(text))) {
    if (std::strchr("\\|*`<>[]", c) != nullptr) out += '\\';
    out += c;
  }
  return out;
}

std::string MarkdownTable(const Table& t) {
  std::string md = absl::StrCat("## ", EscapeMarkdown(t.title), "\n\n");
  if (!t.not_run.empty()) return absl::StrCat(md, EscapeMarkdown(t.not_run), "\n\n");
  absl::StrAppend(&md, EscapeMarkdown(t.caption), "\n\n|");
  for (const std::string& h : t.header) absl::StrAppend(&md, " ", EscapeMarkdown(h), " |");
  absl::StrAppend(&md, "\n|");
  for (size_t i = 0; i < t.header.size(); ++i) {
    absl::StrAppend(&md, static_cast<int>(i) < t.label_columns ? ":---|" : "---:|");
  }
  absl::StrAppend(&md, "\n");
  for (const TableRow& row : t.rows) {
    absl::StrAppend(&md, "|");
    for (const std::string& cell : row.cells) absl::StrAppend(&md, " ", EscapeMarkdown(cell), " |");
    absl::StrAppend(&md, "\n");
  }
  return absl::StrCat(md, "\n");
}

std::string Markdown(const ReportTables& t) {
  std::string md = absl::StrCat("# ", kTitle, "\n\n");
  if (t.runs == 0) return absl::StrCat(md, "No runs: nothing to report.\n");
  absl::StrAppend(&md, t.runs, " runs on ", t.maps, " maps. ", kLegend, "\n\n");
  for (const Table& table : t.tables) absl::StrAppend(&md, MarkdownTable(table));
  absl::StrAppend(&md, "## Failed runs\n\n", FailureSummary(t), "\n");
  for (size_t i = 0; i < t.failures.size() && i < kMaxFailuresListed; ++i) {
    absl::StrAppend(&md, i == 0 ? "\n" : "", "- ", EscapeMarkdown(Brief(t.failures[i])), "\n");
  }
  if (t.failures.size() > kMaxFailuresListed) {
    absl::StrAppend(&md, "- … and ", t.failures.size() - kMaxFailuresListed, " more\n");
  }
  return md;
}

std::string HtmlTable(const Table& t) {
  std::string html = absl::StrCat("<h3>", EscapeHtml(t.title), "</h3>\n");
  if (!t.not_run.empty()) return absl::StrCat(html, "<p class=\"note\">", EscapeHtml(t.not_run), "</p>\n");
  absl::StrAppend(&html, "<p class=\"note\">", EscapeHtml(t.caption), "</p>\n<table>\n<thead><tr>");
  for (size_t i = 0; i < t.header.size(); ++i) {
    absl::StrAppend(&html, static_cast<int>(i) < t.label_columns ? "<th class=\"label\">" : "<th>",
                    EscapeHtml(t.header[i]), "</th>");
  }
  absl::StrAppend(&html, "</tr></thead>\n<tbody>\n");
  for (const TableRow& row : t.rows) {
    absl::StrAppend(&html, row.paper ? "<tr class=\"paper\">" : "<tr>");
    for (size_t i = 0; i < row.cells.size(); ++i) {
      absl::StrAppend(&html, static_cast<int>(i) < t.label_columns ? "<td class=\"label\">" : "<td>",
                      EscapeHtml(row.cells[i]), "</td>");
    }
    absl::StrAppend(&html, "</tr>\n");
  }
  return absl::StrCat(html, "</tbody>\n</table>\n");
}

constexpr const char* kStyle = R"(body { font-family: sans-serif; color: #222; margin: 24px auto; max-width: 1180px; }
h1 { font-size: 22px; } h2 { font-size: 18px; margin-top: 32px; border-bottom: 1px solid #ccc; }
h3 { font-size: 15px; margin-bottom: 4px; }
.note { color: #555; font-size: 13px; margin: 4px 0 8px; }
table { border-collapse: collapse; font-size: 13px; margin-bottom: 12px; }
th, td { border: 1px solid #ccc; padding: 3px 8px; text-align: right; white-space: nowrap; }
th { background: #f2f2f2; } .label { text-align: left; }
tr.paper td { font-style: italic; color: #555; background: #fafafa; }
.figures { display: flex; flex-wrap: wrap; gap: 12px; }
svg.chart { border: 1px solid #eee; background: #fff; }
li { font-size: 13px; }
)";

std::string Html(const ReportTables& t, const std::vector<internal::FigureGroup>& figures) {
  std::string html = absl::StrCat("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>",
                                  kTitle, "</title>\n<style>\n", kStyle, "</style>\n</head>\n<body>\n<h1>", kTitle,
                                  "</h1>\n");
  if (t.runs == 0) return absl::StrCat(html, "<p>No runs: nothing to report.</p>\n</body>\n</html>\n");
  absl::StrAppend(&html, "<p>", t.runs, " runs on ", t.maps, " maps. ", EscapeHtml(kLegend), "</p>\n");
  absl::StrAppend(&html, "<h2>Tables</h2>\n");
  for (const Table& table : t.tables) absl::StrAppend(&html, HtmlTable(table));
  absl::StrAppend(&html, "<h2>Figures</h2>\n");
  if (figures.empty()) absl::StrAppend(&html, "<p class=\"note\">No open-loop runs to plot.</p>\n");
  for (const internal::FigureGroup& group : figures) {
    absl::StrAppend(&html, "<h3>", EscapeHtml(group.heading), "</h3>\n<p class=\"note\">", EscapeHtml(group.note),
                    "</p>\n<div class=\"figures\">\n");
    for (const std::string& svg : group.svgs) absl::StrAppend(&html, svg);
    absl::StrAppend(&html, "</div>\n");
  }
  absl::StrAppend(&html, "<h2>Failed runs</h2>\n<p>", FailureSummary(t), "</p>\n");
  if (!t.failures.empty()) {
    absl::StrAppend(&html, "<ul>\n");
    for (size_t i = 0; i < t.failures.size() && i < kMaxFailuresListed; ++i) {
      absl::StrAppend(&html, "<li>", EscapeHtml(Brief(t.failures[i])), "</li>\n");
    }
    if (t.failures.size() > kMaxFailuresListed) {
      absl::StrAppend(&html, "<li>… and ", t.failures.size() - kMaxFailuresListed, " more</li>\n");
    }
    absl::StrAppend(&html, "</ul>\n");
  }
  return absl::StrCat(html, "</body>\n</html>\n");
}

}  // namespace

std::vector<const RunRecord*> SelectRuns(const std::vector<RunRecord>& records, const RunFilter& filter) {
  std::vector<const RunRecord*> runs;
  for (const RunRecord& r : records) {
    if (!r.error.empty()) continue;
    if (filter.mode && r.spec.mode != *filter.mode) continue;
    if (filter.map && r.spec.map != *filter.map) continue;
    if (filter.method && r.spec.method != *filter.method) continue;
    if (filter.condition && !SameCondition(r.spec.condition, *filter.condition)) continue;
    if (filter.goal_category && r.goal_category != *filter.goal_category) continue;
    runs.push_back(&r);
  }
  return runs;
}

Summary Summarize(const std::vector<const RunRecord*>& runs, Metric metric) {
  Summary s;
  double sum = 0;
  for (const RunRecord* r : runs) {
    const std::optional<double>& v = r->*metric;
    if (!v || !std::isfinite(*v)) continue;
    ++s.n;
    sum += *v;
  }
  if (s.n == 0) return s;
  s.mean = sum / s.n;
  if (s.n < 2) return s;
  double squares = 0;
  for (const RunRecord* r : runs) {
    const std::optional<double>& v = r->*metric;
    if (v && std::isfinite(*v)) squares += (*v - s.mean) * (*v - s.mean);
  }
  s.stddev = std::sqrt(squares / (s.n - 1));
  return s;
}

Summary MeanOf(const std::vector<RunRecord>& records, const RunFilter& filter, Metric metric) {
  return Summarize(SelectRuns(records, filter), metric);
}

Tally ConvergedOf(const std::vector<RunRecord>& records, const RunFilter& filter) {
  Tally t;
  for (const RunRecord* r : SelectRuns(records, filter)) {
    ++t.of;
    if (r->converge_m) ++t.count;
  }
  return t;
}

bool IsFailedRun(const RunRecord& run) {
  if (run.went_lost || (run.ape_m && *run.ape_m > kFailureApeM)) return true;
  return run.spec.mode == kModeGlobal && run.converged == std::optional<bool>(false);
}

Tally ArrivedOf(const std::vector<RunRecord>& records, const RunFilter& filter) {
  Tally t;
  for (const RunRecord* r : SelectRuns(records, filter)) {
    ++t.of;
    if (r->state == kArrived) ++t.count;
  }
  return t;
}

std::vector<std::string> MethodsIn(const std::vector<RunRecord>& records) {
  std::vector<std::string> methods;
  for (const RunRecord& r : records) methods.push_back(r.spec.method);
  return internal::OrderMethods(std::move(methods));
}

std::string TablesMarkdown(const std::vector<RunRecord>& records) { return Markdown(internal::BuildTables(records)); }

std::string ReportHtml(const std::vector<RunRecord>& records) {
  return Html(internal::BuildTables(records), internal::BuildFigures(records));
}

absl::Status WriteReports(const std::vector<RunRecord>& records, const std::string& dir) {
  if (dir.empty()) return absl::InvalidArgumentError("no output directory given for the reports");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    return absl::Status(absl::ErrnoToStatusCode(ec.value()),
                        absl::StrCat("cannot create report directory '", dir, "': ", ec.message()));
  }
  const ReportTables tables = internal::BuildTables(records);
  const std::filesystem::path base(dir);
  if (absl::Status s = WriteFileAtomically((base / "tables.md").string(), Markdown(tables)); !s.ok()) return s;
  return WriteFileAtomically((base / "report.html").string(), Html(tables, internal::BuildFigures(records)));
}

}  // namespace altpilot::eval

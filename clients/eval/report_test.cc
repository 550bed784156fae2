#include "clients/eval/report.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "clients/eval/internal/svg_chart.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace altpilot::eval {
namespace {

using ::testing::DoubleNear;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::Pointwise;

RunRecord MakeRun(const std::string& map, const std::string& method, const std::string& mode, Condition condition = {},
              int scenario = 0, uint64_t seed = 1) {
  RunRecord r;
  r.spec.map = map;
  r.spec.map_path = "/maps/" + map;
  r.spec.method = method;
  r.spec.mode = mode;
  r.spec.condition = condition;
  r.spec.scenario = scenario;
  r.spec.seed = seed;
  return r;
}

RunRecord OpenLoop(const std::string& map, const std::string& method, double ape_m, Condition condition = {}) {
  RunRecord r = MakeRun(map, method, kModeOpenLoop, condition);
  r.ape_m = ape_m;
  return r;
}

// A straight 100 m drive with the estimate `offset_m` to the side.
std::vector<TracePoint> StraightTrace(double offset_m) {
  std::vector<TracePoint> trace;
  for (int i = 0; i <= 10; ++i) {
    const double d = 10.0 * i;
    trace.push_back({d, d, 0, d, offset_m, offset_m, 0.5 + 0.1 * i});
  }
  return trace;
}

size_t Count(const std::string& text, const std::string& needle) {
  size_t n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(ReportTest, ApeTableAveragesRunsIntoTheirMapNoiseAndMethodCell) {
  const std::vector<RunRecord> records = {
      OpenLoop("town.osm", "altpilot", 2.0), OpenLoop("town.osm", "altpilot", 4.0),
      OpenLoop("town.osm", "deadreck", 10.0),
      // Erroneous landmarks belong to Table IV, not Table I.
      OpenLoop("town.osm", "altpilot", 100.0, Condition{0, 40, 0, 0})};
  const Summary s = MeanOf(records, {kModeOpenLoop, "town.osm", "altpilot", Condition{}}, &RunRecord::ape_m);
  EXPECT_EQ(s.n, 2);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_NEAR(s.stddev, std::sqrt(2.0), 1e-12);

  const std::string md = TablesMarkdown(records);
  EXPECT_THAT(md, HasSubstr("| map | noise | DeadReck | ALT-Pilot |\n"));
  EXPECT_THAT(md, HasSubstr("| town.osm | 0 % | 10.00 (n=1; fail 0 %) | 3.00 (CI 2.00 to 4.00; n=2; fail 0 %) |\n"));
  EXPECT_THAT(md, HasSubstr("| paper (CARLA) | 0 % | 10.2–23.2 | 2.3–4.5 |\n"));
}

TEST(ReportTest, ApeTableHasAnAllMapsRowPerNoiseLevelAndThePaperAtTwentyPercent) {
  const std::vector<RunRecord> records = {
      OpenLoop("a.osm", "maplite", 6.0), OpenLoop("b.osm", "maplite", 8.0),
      OpenLoop("a.osm", "maplite", 12.0, Condition{20, 0, 0, 0}), OpenLoop("b.osm", "maplite", 16.0, Condition{20, 0, 0, 0})};
  const std::string md = TablesMarkdown(records);
  EXPECT_THAT(md, HasSubstr("| all maps | 0 % | 7.00 (CI 6.00 to 8.00; n=2; fail 0 %) |\n"));
  EXPECT_THAT(md, HasSubstr("| b.osm | 20 % | 16.00 (n=1; fail 100 %) |\n"));
  EXPECT_THAT(md, HasSubstr("| all maps | 20 % | 14.00 (CI 12.00 to 16.00; n=2; fail 100 %) |\n"));
  EXPECT_THAT(md, HasSubstr("| paper (CARLA) | 20 % | 11.9–40.8 |\n"));
}

TEST(ReportTest, ConvergenceIsReportedCensoredNotAveragedOverTheRunsThatConverged) {
  std::vector<RunRecord> records;
  for (const std::optional<double> converge : {std::optional<double>(30.0), std::optional<double>(150.0),
                                               std::optional<double>()}) {
    records.push_back(MakeRun("town.osm", "altpilot", kModeGlobal));
    records.back().converge_m = converge;
    records.back().distance_m = 400;
  }
  records.push_back(MakeRun("town.osm", "altpilot", kModeGlobal));
  records.back().error = "simulator crashed";  // a failed run is neither converged nor not

  const RunFilter f{kModeGlobal, "town.osm", "altpilot", Condition{}};
  const Tally converged = ConvergedOf(records, f);
  EXPECT_EQ(converged.count, 2);
  EXPECT_EQ(converged.of, 3);
  // Kaplan–Meier: S(30) = 2/3, S(150) = 1/3 ≤ 0.5: the median is 150 m (the third run is censored
  // at the 400 m it drove).
  const std::string md = TablesMarkdown(records);
  EXPECT_THAT(md, HasSubstr("| town.osm | 0 % | ALT-Pilot | 3 | 1/3 (33 %) | 1/3 (33 %) | 2/3 (67 %) | 150.0 |\n"));
  EXPECT_THAT(md, HasSubstr("| paper (CARLA) | 0 % | ALT-Pilot | — | — | — | — | 23.3–32.2 |\n"));
  // One of three converging early is not a good convergence distance: no median at all.
  records[1].converge_m.reset();
  EXPECT_THAT(TablesMarkdown(records), HasSubstr("| town.osm | 0 % | ALT-Pilot | 3 | 1/3 (33 %) | 1/3 (33 %) | 1/3 (33 %) | — |\n"));
}

TEST(ReportTest, ReachabilityIsSplitNearAndNotNearWithArrivals) {
  const struct {
    const char* category;
    double reach_m;
    const char* state;
  } kRuns[] = {{kNearIntersection, 1.0, "ARRIVED"}, {kNearIntersection, 3.0, "ARRIVED"},
               {kNotNearIntersection, 10.0, "FAILED"}};
  std::vector<RunRecord> records;
  for (const auto& k : kRuns) {
    records.push_back(MakeRun("town.osm", "altpilot", kModeClosedLoop));
    records.back().goal_category = k.category;
    records.back().reach_m = k.reach_m;
    records.back().state = k.state;
  }
  const Tally arrived = ArrivedOf(records, {kModeClosedLoop});
  EXPECT_EQ(arrived.count, 2);
  EXPECT_EQ(arrived.of, 3);
  const std::string md = TablesMarkdown(records);
  EXPECT_THAT(md, HasSubstr("| map | method | near | not near | arrived | fail |\n"));
  EXPECT_THAT(md, HasSubstr("| town.osm | ALT-Pilot | 2.00 (CI 1.00 to 3.00; n=2) | 10.00 (n=1) | 2/3 | 0/3 (0 %) |\n"));
  EXPECT_THAT(md, HasSubstr("| paper (CARLA) | ALT-Pilot | 1.49–1.53 | 1.57–1.76 | — | — |\n"));
}

TEST(ReportTest, ErroneousLandmarkTableSweepsFpAndFnWithVariance) {
  std::vector<RunRecord> records = {OpenLoop("town.osm", "altpilot", 3.5), OpenLoop("town.osm", "maplite", 6.0),
                                    OpenLoop("town.osm", "altpilot", 3.7, Condition{0, 40, 0, 0}),
                                    OpenLoop("town.osm", "altpilot", 9.0, Condition{0, 0, 80, 0})};
  records[0].variance_m2 = 0.25;
  records[2].variance_m2 = 0.5;
  const std::string md = TablesMarkdown(records);
  EXPECT_THAT(md, HasSubstr("| erroneous | MapLite APE (m) | ALT-Pilot APE (m) | ALT-Pilot σ² (m²) |\n"));
  EXPECT_THAT(md, HasSubstr("| FP 0 % | 6.00 (n=1; fail 0 %) | 3.50 (n=1; fail 0 %) | 0.25 |\n"));
  EXPECT_THAT(md, HasSubstr("| FP 40 % | — | 3.70 (n=1; fail 0 %) | 0.50 |\n"));
  EXPECT_THAT(md, HasSubstr("| FN 80 % | — | 9.00 (n=1; fail 0 %) | — |\n"));
  EXPECT_THAT(md, HasSubstr("ALT-Pilot APE ≈ 3.7 m up to 40 %"));
}

TEST(ReportTest, RecallAndDclrAreMediansPerMethodWithTheTruthsOwnDclr) {
  std::vector<RunRecord> records = {OpenLoop("a.osm", "altpilot", 3), OpenLoop("b.osm", "altpilot", 3)};
  records[0].recall_at_1 = 0.5;
  records[1].recall_at_1 = 1.0;
  records[0].dclr_20_m = 0.0;
  records[1].dclr_20_m = 2.0;
  records[0].truth_dclr_10_m = 4.0;
  records[1].truth_dclr_10_m = 6.0;
  const std::string md = TablesMarkdown(records);
  EXPECT_THAT(md, HasSubstr("| ALT-Pilot | 2 | 0.75 | — | — | — | — | 1.00 | 5.00 |\n"));
}

TEST(ReportTest, FailedRunsAreCountedListedAndLeftOutOfTheNumbers) {
  std::vector<RunRecord> records = {OpenLoop("town.osm", "altpilot", 2.0), OpenLoop("town.osm", "altpilot", 50.0)};
  records[1].error = "localization service\nunavailable";
  const std::string md = TablesMarkdown(records);
  EXPECT_THAT(md, HasSubstr("Failed runs: 1 of 2."));
  EXPECT_THAT(md, HasSubstr("open-loop, scenario 0, seed 1, 0 %: localization service unavailable\n"));
  EXPECT_THAT(md, HasSubstr("| town.osm | 0 % | 2.00 (n=1; fail 0 %) |"));
  EXPECT_THAT(ReportHtml(records), HasSubstr("localization service unavailable"));
}

TEST(ReportTest, PairedComparisonsUseTheWilcoxonSignedRankTest) {
  std::vector<RunRecord> records;
  for (int k = 0; k < 10; ++k) {
    RunRecord a = OpenLoop("town.osm", "altpilot", 2.0), b = OpenLoop("town.osm", "maplite", 2.0 + (k + 1));
    a.spec.seed = b.spec.seed = 1000 + k;
    if (k == 0) b.ape_m = 1.0;  // one pair where MapLite is better, by the smallest difference
    records.push_back(a);
    records.push_back(b);
  }
  records.push_back(OpenLoop("other.osm", "maplite", 50.0));  // no partner: not a pair
  const std::string md = TablesMarkdown(records);
  // Differences −2 … −10 and +1: W+ = 1, exact p = 2 · 2/1024 = 0.0039.
  EXPECT_THAT(md, HasSubstr("| 0 % | MapLite | 10 | -5.50 (CI "));
  EXPECT_THAT(md, HasSubstr("| 9/10 | 0.004 (exact) |\n"));
}

TEST(ReportTest, AblationsAreRowsOfTheirOwnTableAndConsistencyIsReported) {
  std::vector<RunRecord> records = {OpenLoop("town.osm", "altpilot", 2.0), OpenLoop("town.osm", "altpilot-noscale", 4.0),
                                    OpenLoop("town.osm", "altpilot", 12.0, Condition{0, 0, 0, 0, 5})};
  records[0].inside_95_pct = 90;
  records[1].inside_95_pct = 40;
  records[1].confident_wrong_ticks = 7;
  records[1].went_lost = true;
  const std::string md = TablesMarkdown(records);
  EXPECT_THAT(md, HasSubstr("| map | noise | ALT-Pilot |\n")) << "ablations are not columns of Table I";
  EXPECT_THAT(md, HasSubstr("| town.osm | warp 5 m | 12.00 (n=1; fail 100 %) |\n"));
  EXPECT_THAT(md, HasSubstr("| method | APE 0 % | APE warp 5 m | inside 95 % (%) |\n"));
  EXPECT_THAT(md, HasSubstr("| ALT-Pilot w/o scale state | 4.00 (n=1; fail 100 %) | — | 40.00 (n=1) |\n"));
  EXPECT_THAT(md, HasSubstr("| open-loop | ALT-Pilot w/o scale state | 1 | 40.00 (n=1) | 7 (1 runs) | 1/1 (100 %) | 1/1 (100 %) |\n"));
  EXPECT_THAT(ReportHtml(records), HasSubstr("APE vs map warp"));
}

TEST(ReportTest, ModesThatWereNotRunSaySo) {
  const std::string md = TablesMarkdown({OpenLoop("town.osm", "altpilot", 2.0)});
  EXPECT_THAT(md, HasSubstr("Not run: no completed global runs."));
  EXPECT_THAT(md, HasSubstr("Not run: no completed closed-loop runs."));
  EXPECT_THAT(md, HasSubstr("Not run: no completed open-loop runs with false-positive or false-negative"));
  EXPECT_THAT(md, HasSubstr("Failed runs: 0 of 1."));
}

TEST(ReportTest, EmptyInputGivesValidReportsSayingNoRuns) {
  const std::string md = TablesMarkdown({});
  EXPECT_THAT(md, HasSubstr("No runs"));
  const std::string html = ReportHtml({});
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_THAT(html, HasSubstr("No runs"));
  EXPECT_THAT(html, HasSubstr("</body>\n</html>\n"));
  EXPECT_EQ(Count(html, "<svg"), 0u);
}

TEST(ReportTest, HtmlHasOneSvgPerPlotAndNoExternalReferences) {
  std::vector<RunRecord> records;
  for (const std::string method : {"maplite", "altpilot"}) {
    RunRecord r = OpenLoop("town.osm", method, method == "altpilot" ? 2.0 : 6.0);
    r.trace = StraightTrace(method == "altpilot" ? 1.0 : 4.0);
    r.recall_at_1 = r.recall_at_3 = r.recall_at_5 = 0.8;
    r.dclr_5_m = r.dclr_10_m = r.dclr_20_m = 1.0;
    records.push_back(r);
    records.push_back(OpenLoop("town.osm", method, 9.0, Condition{20, 0, 0, 0}));
    records.push_back(OpenLoop("town.osm", method, 4.0, Condition{0, 40, 0, 0}));
  }
  const std::string html = ReportHtml(records);
  // Trajectory, σ and error for the one map; APE vs noise; Recall@K; DCLR; the FP sweep (no FN sweep).
  EXPECT_EQ(Count(html, "<svg"), 7u);
  EXPECT_EQ(Count(html, "</svg>"), 7u);
  EXPECT_THAT(html, HasSubstr("APE vs false-positive landmarks"));
  EXPECT_THAT(html, Not(HasSubstr("APE vs false-negative landmarks")));
  EXPECT_THAT(html, HasSubstr("<polyline"));
  for (const char* external : {"http", "<script", "<link", "@import", "url("}) {
    EXPECT_THAT(html, Not(HasSubstr(external))) << external;
  }
}

TEST(ReportTest, TrajectoryFiguresUseTheFirstScenarioAndSeed) {
  RunRecord later = OpenLoop("town.osm", "altpilot", 2.0);
  later.spec.scenario = 1;
  later.trace = StraightTrace(1.0);
  RunRecord first = later;
  first.spec.scenario = 0;
  first.spec.seed = 7;
  const std::string html = ReportHtml({later, first});
  EXPECT_THAT(html, HasSubstr("scenario 0, seed 7"));
  EXPECT_THAT(html, Not(HasSubstr("scenario 1, seed")));
}

TEST(ReportTest, MapNamesAreEscapedInHtmlAndMarkdown) {
  RunRecord r = OpenLoop("<b>&\"x'|.osm", "altpilot", 2.0);
  r.trace = StraightTrace(1.0);
  const std::string html = ReportHtml({r});
  EXPECT_THAT(html, Not(HasSubstr("<b>")));
  EXPECT_THAT(html, HasSubstr("&lt;b&gt;&amp;&quot;x&#39;|.osm"));
  const std::string md = TablesMarkdown({r});
  EXPECT_THAT(md, HasSubstr("| \\<b\\>&\"x'\\|.osm | 0 % | 2.00 (n=1; fail 0 %) |\n"));
}

TEST(ReportTest, MethodsComeInThePapersOrder) {
  const std::vector<RunRecord> records = {OpenLoop("m", "altpilot", 1), OpenLoop("m", "custom", 1),
                                          OpenLoop("m", "deadreck", 1), OpenLoop("m", "maplite", 1),
                                          OpenLoop("m", "altpilot", 1)};
  EXPECT_THAT(MethodsIn(records), ElementsAre("deadreck", "maplite", "altpilot", "custom"));
}

TEST(ReportTest, WriteReportsWritesBothFilesAndNothingElse) {
  std::string dir = (std::filesystem::temp_directory_path() / "eval_report_test_XXXXXX").string();
  ASSERT_NE(::mkdtemp(dir.data()), nullptr);
  const std::vector<RunRecord> records = {OpenLoop("town.osm", "altpilot", 2.0)};
  ASSERT_TRUE(WriteReports(records, dir).ok());
  EXPECT_EQ(ReadFile(std::filesystem::path(dir) / "tables.md"), TablesMarkdown(records));
  EXPECT_EQ(ReadFile(std::filesystem::path(dir) / "report.html"), ReportHtml(records));
  const std::vector<RunRecord> rerun = {OpenLoop("town.osm", "altpilot", 8.0)};
  ASSERT_TRUE(WriteReports(rerun, dir).ok());  // replaces the previous reports
  EXPECT_THAT(ReadFile(std::filesystem::path(dir) / "tables.md"), HasSubstr("| town.osm | 0 % | 8.00 (n=1; fail 0 %) |"));
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 2);  // no temporary file left behind
  std::filesystem::remove_all(dir);
}

TEST(ReportTest, WriteReportsToAnUnwritableDirectoryFailsNamingIt) {
  const absl::Status status = WriteReports({OpenLoop("town.osm", "altpilot", 2.0)}, "/proc/nonexistent");
  EXPECT_FALSE(status.ok());
  EXPECT_THAT(std::string(status.message()), HasSubstr("/proc/nonexistent"));
  EXPECT_FALSE(WriteReports({}, "").ok());
}

TEST(SvgChartTest, TicksAreRoundAndCoverTheRange) {
  EXPECT_THAT(internal::NiceTicks(0, 10, 5), ElementsAre(0, 2, 4, 6, 8, 10));
  EXPECT_THAT(internal::NiceTicks(-0.3, 0.3, 6),
              Pointwise(DoubleNear(1e-12), std::vector<double>{-0.3, -0.2, -0.1, 0, 0.1, 0.2, 0.3}));
  EXPECT_EQ(internal::EscapeHtml("a<b & 'c'"), "a&lt;b &amp; &#39;c&#39;");
}

TEST(SvgChartTest, ChartWithoutPointsSaysNoData) {
  const std::string svg = internal::LineChart({{"empty", "#123456", {}}}, {.title = "t"});
  EXPECT_EQ(Count(svg, "<svg"), 1u);
  EXPECT_THAT(svg, HasSubstr("no data"));
  const std::string drawn = internal::LineChart({{"one", "#123456", {{0, 0}, {1, 1}}}}, {.title = "t"});
  EXPECT_THAT(drawn, HasSubstr("<polyline"));
  EXPECT_THAT(drawn, HasSubstr("one</text>"));
}

}  // namespace
}  // namespace altpilot::eval

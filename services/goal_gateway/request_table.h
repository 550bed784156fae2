#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_REQUEST_TABLE_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_REQUEST_TABLE_H_

#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "services/goal_gateway/goal_types.h"

// A table of riders' requests with the kinds of place that count as a right answer, and the
// judge of a resolution against it: the language accuracy test and `altpilot bench goals`.
namespace altpilot::goal_gateway {

// One row: "request<TAB>class<TAB>key=value;key=value" (the OSM kinds that are right).
struct TableRequest {
  int line = 0;
  std::string text;
  std::string request_class;  // need, place, road, misspelled, polite, terse, nonnative, offroad, thing
  std::vector<std::pair<std::string, std::string>> kinds;  // OSM key, value
  // The landmark tags those kinds import as (map::LandmarkTagForOsm); a kind that imports as
  // nothing is listed in `unmapped_kinds`.
  std::set<std::string> accepted_tags;
  std::vector<std::string> unmapped_kinds;
};

inline constexpr size_t kMaxRequestTableBytes = 1 << 20;

// INVALID_ARGUMENT naming the line for a malformed row (not three fields, an empty request, a
// kind that is not key=value, invalid UTF-8); blank lines and lines starting with '#' are skipped.
absl::StatusOr<std::vector<TableRequest>> ParseRequestTable(std::string_view tsv);
// The file (at most kMaxRequestTableBytes).
absl::StatusOr<std::vector<TableRequest>> LoadRequestTable(const std::string& path);

// A resolution judged: right at the top, right among the first three candidates.
struct Judgement {
  bool top1 = false, top3 = false, not_found = false, ambiguous = false;
  std::string chosen_tag, description, rule, error;
  double off_road_m = -1;
};
Judgement Judge(const TableRequest& request, const absl::StatusOr<Resolution>& resolution);

// Counts per request class and in all.
struct AccuracyCount {
  int n = 0, top1 = 0, top3 = 0, not_found = 0, ambiguous = 0;
  void Add(const Judgement& j);
};
struct AccuracyReport {
  AccuracyCount all;
  std::map<std::string, AccuracyCount> by_class;
  void Add(const TableRequest& request, const Judgement& j);
};

}  // namespace altpilot::goal_gateway

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_REQUEST_TABLE_H_

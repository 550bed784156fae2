#include "services/goal_gateway/request_table.h"

#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "common/text/utf8.h"
#include "services/map/osm_tag_mapping.h"

namespace altpilot::goal_gateway {
namespace {

const std::set<std::string_view>& Classes() {
  static const std::set<std::string_view> classes = {"need",  "place",     "road",    "misspelled", "polite",
                                                     "terse", "nonnative", "offroad", "thing"};
  return classes;
}

// (Debian's abseil has its own string_view: std::string_view is split here.)
std::vector<std::string_view> Split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  for (size_t start = 0;;) {
    const size_t end = s.find(sep, start);
    out.push_back(s.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    if (end == std::string_view::npos) return out;
    start = end + 1;
  }
}

std::string_view Strip(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

}  // namespace

absl::StatusOr<std::vector<TableRequest>> ParseRequestTable(std::string_view tsv) {
  if (tsv.size() > kMaxRequestTableBytes) {
    return absl::InvalidArgumentError(absl::StrCat("the request table is ", tsv.size(), " bytes; at most ",
                                                   kMaxRequestTableBytes, " are read"));
  }
  std::vector<TableRequest> out;
  int line_no = 0;
  for (std::string_view line : Split(tsv, '\n')) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (Strip(line).empty() || line.front() == '#') continue;
    const auto bad = [&](const std::string& why) {
      return absl::InvalidArgumentError(absl::StrCat("request table line ", line_no, ": ", why));
    };
    if (!text::IsValidUtf8(line)) return bad("not valid UTF-8");
    const std::vector<std::string_view> fields = Split(line, '\t');
    if (fields.size() != 3) return bad(absl::StrCat("expected 3 tab-separated fields, found ", fields.size()));
    TableRequest r;
    r.line = line_no;
    r.text = std::string(Strip(fields[0]));
    r.request_class = std::string(Strip(fields[1]));
    if (r.text.empty()) return bad("the request is empty");
    if (!Classes().count(r.request_class)) return bad(absl::StrCat("unknown class '", r.request_class, "'"));
    for (std::string_view kind : Split(fields[2], ';')) {
      kind = Strip(kind);
      if (kind.empty()) continue;
      const auto eq = kind.find('=');
      if (eq == std::string_view::npos || eq == 0 || eq + 1 == kind.size()) {
        return bad(absl::StrCat("'", std::string(kind), "' is not an OSM key=value"));
      }
      r.kinds.emplace_back(std::string(kind.substr(0, eq)), std::string(kind.substr(eq + 1)));
      const map::OsmTag tag{r.kinds.back().first, r.kinds.back().second};
      if (auto t = map::LandmarkTagForOsm({&tag, 1})) {
        r.accepted_tags.insert(*t);
      } else {
        r.unmapped_kinds.push_back(std::string(kind));
      }
    }
    if (r.kinds.empty()) return bad("no kind of place is given as right");
    out.push_back(std::move(r));
  }
  return out;
}

absl::StatusOr<std::vector<TableRequest>> LoadRequestTable(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot open the request table ", path));
  std::string data(kMaxRequestTableBytes + 1, '\0');
  in.read(data.data(), static_cast<std::streamsize>(data.size()));
  data.resize(static_cast<size_t>(in.gcount()));
  auto table = ParseRequestTable(data);
  if (!table.ok()) return absl::Status(table.status().code(), absl::StrCat(path, ": ", table.status().message()));
  return table;
}

Judgement Judge(const TableRequest& request, const absl::StatusOr<Resolution>& resolution) {
  Judgement j;
  if (!resolution.ok()) {
    j.not_found = absl::IsNotFound(resolution.status());
    j.error = std::string(resolution.status().message());
    return j;
  }
  j.description = resolution->description;
  j.rule = resolution->rule;
  j.ambiguous = resolution->ambiguous;
  if (resolution->landmark) {
    j.chosen_tag = resolution->landmark->landmark.tag;
    j.off_road_m = resolution->landmark->off_road_m;
    j.top1 = request.accepted_tags.count(j.chosen_tag) > 0;
  }
  j.top3 = j.top1;
  for (size_t i = 0; i < resolution->candidates.size() && i < 3; ++i) {
    if (request.accepted_tags.count(resolution->candidates[i].landmark.tag)) j.top3 = true;
  }
  return j;
}

void AccuracyCount::Add(const Judgement& j) {
  ++n;
  top1 += j.top1;
  top3 += j.top3;
  not_found += j.not_found;
  ambiguous += j.ambiguous;
}

void AccuracyReport::Add(const TableRequest& request, const Judgement& j) {
  all.Add(j);
  by_class[request.request_class].Add(j);
}

}  // namespace altpilot::goal_gateway

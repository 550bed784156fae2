#include "services/map/landmark.h"

#include <cctype>
#include <optional>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "common/text/utf8.h"

namespace altpilot::map {
namespace {

// Well-formed UTF-8 (no overlong forms, surrogates or code points past U+10FFFF: protobuf and
// JSON refuse those, so a store holding one could no longer be listed) without control
// characters (C0, DEL, C1).
bool IsPrintableUtf8(std::string_view s) {
  for (size_t pos = 0; pos < s.size();) {
    const std::optional<char32_t> cp = text::NextCodePoint(s, &pos);
    if (!cp || *cp < 0x20 || (*cp >= 0x7f && *cp < 0xa0)) return false;
  }
  return true;
}

}  // namespace

std::string_view LandmarkSourceName(LandmarkSource source) {
  switch (source) {
    case LandmarkSource::kOsm: return "osm";
    case LandmarkSource::kUser: return "user";
    case LandmarkSource::kFleet: return "fleet";
    case LandmarkSource::kAudit: return "audit";
  }
  return "user";
}

absl::StatusOr<LandmarkSource> ParseLandmarkSource(std::string_view name) {
  if (name == "osm") return LandmarkSource::kOsm;
  if (name == "user") return LandmarkSource::kUser;
  if (name == "fleet") return LandmarkSource::kFleet;
  if (name == "audit") return LandmarkSource::kAudit;
  return absl::InvalidArgumentError(absl::StrCat("landmark source '", std::string(name), "' is not one of osm, user, fleet, audit"));
}

std::string NormalizeTag(std::string_view tag) {
  std::string out;
  bool space = false;
  for (char c : tag) {
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      space = !out.empty();
      continue;
    }
    if (space) out.push_back(' ');
    space = false;
    out.push_back(c);
  }
  return out;
}

absl::Status ValidateTag(std::string_view tag) {
  if (NormalizeTag(tag).empty()) return absl::InvalidArgumentError("landmark tag is empty");
  if (tag.size() > kMaxTagChars) {
    return absl::InvalidArgumentError(
        absl::StrCat("landmark tag is ", tag.size(), " bytes long; at most ", kMaxTagChars, " are allowed"));
  }
  if (!IsPrintableUtf8(tag)) {
    return absl::InvalidArgumentError("landmark tag must be printable UTF-8 text (no control characters)");
  }
  const std::string normalized = NormalizeTag(tag);
  const std::vector<std::string> words = absl::StrSplit(normalized, ' ');
  if (static_cast<int>(words.size()) > kMaxTagWords) {
    return absl::InvalidArgumentError(absl::StrCat("landmark tag '", normalized, "' has ", words.size(),
                                                   " words; a tag is 1 to ", kMaxTagWords, " words"));
  }
  return absl::OkStatus();
}

absl::Status ValidateBox(const LatLonBox& box) {
  if (auto s = geo::ValidateLatLon(box.min, "box min"); !s.ok()) return s;
  if (auto s = geo::ValidateLatLon(box.max, "box max"); !s.ok()) return s;
  if (box.min.lat > box.max.lat || box.min.lon > box.max.lon) {
    return absl::InvalidArgumentError("box min must be <= box max in both latitude and longitude");
  }
  return absl::OkStatus();
}

absl::Status ValidateLandmark(const Landmark& lm) {
  if (auto s = ValidateTag(lm.tag); !s.ok()) return s;
  if (auto s = geo::ValidateLatLon(lm.position, "landmark position"); !s.ok()) return s;
  if (!lm.osm_ref.empty()) {
    const std::vector<std::string> parts = absl::StrSplit(lm.osm_ref, '/');
    int64_t id = 0;
    if (parts.size() != 2 || (parts[0] != "node" && parts[0] != "way") || !absl::SimpleAtoi(parts[1], &id)) {
      return absl::InvalidArgumentError(absl::StrCat("osm_ref '", lm.osm_ref, "' is not node/<id> or way/<id>"));
    }
  }
  if (lm.id.size() > 64) return absl::InvalidArgumentError("landmark id is longer than 64 characters");
  // A NUL would be stored and read back cut short (two ids collapsing into one that cannot be
  // deleted); a control character cannot be typed back by anyone.
  if (!IsPrintableUtf8(lm.id)) {
    return absl::InvalidArgumentError("landmark id must be printable UTF-8 text (no NUL or control characters)");
  }
  return absl::OkStatus();
}

}  // namespace altpilot::map

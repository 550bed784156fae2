#ifndef ALTPILOT_SERVICES_MAP_LANDMARK_H_
#define ALTPILOT_SERVICES_MAP_LANDMARK_H_

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "common/geo/geodesy.h"

namespace altpilot::map {

// kAudit: applied from an accepted audit finding (landmark_audit.h).
enum class LandmarkSource { kOsm = 1, kUser = 2, kFleet = 3, kAudit = 4 };

std::string_view LandmarkSourceName(LandmarkSource source);  // "osm", "user", "fleet", "audit"
absl::StatusOr<LandmarkSource> ParseLandmarkSource(std::string_view name);

// A language-only landmark: a position and a short text tag ("bench", "stop sign").
struct Landmark {
  std::string id;  // assigned by the store ("lm_" + 16 hex digits) unless given
  geo::LatLon position;
  std::string tag;
  LandmarkSource source = LandmarkSource::kUser;
  std::string osm_ref;  // "node/123" when imported from OSM, else empty
  int64_t created_ms = 0;  // unix time, milliseconds
  int64_t updated_ms = 0;
  uint64_t revision = 0;  // store revision of the landmark's last change
};

inline constexpr size_t kMaxTagChars = 64;
inline constexpr int kMaxTagWords = 3;

// Trims and collapses whitespace.
std::string NormalizeTag(std::string_view tag);
// A tag is 1–3 words, at most 64 bytes, valid UTF-8, no control characters.
absl::Status ValidateTag(std::string_view tag);
// Tag, position (finite, in range) and osm_ref shape ("node/<id>", "way/<id>").
absl::Status ValidateLandmark(const Landmark& landmark);

// Optional map-frame box in WGS84 degrees for listings; min <= max on both axes.
struct LatLonBox {
  geo::LatLon min, max;
  bool Contains(const geo::LatLon& p) const {
    return p.lat >= min.lat && p.lat <= max.lat && p.lon >= min.lon && p.lon <= max.lon;
  }
};
absl::Status ValidateBox(const LatLonBox& box);

struct LandmarkChange {
  enum class Kind { kCreated = 1, kUpdated = 2, kDeleted = 3 };
  Kind kind = Kind::kCreated;
  uint64_t revision = 0;
  Landmark landmark;  // after the change; for kDeleted, as it was
  int64_t time_ms = 0;
};

}  // namespace altpilot::map

#endif  // ALTPILOT_SERVICES_MAP_LANDMARK_H_

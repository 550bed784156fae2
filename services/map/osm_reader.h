#ifndef ALTPILOT_SERVICES_MAP_OSM_READER_H_
#define ALTPILOT_SERVICES_MAP_OSM_READER_H_

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "common/geo/geodesy.h"

namespace altpilot::map {

// The parts of an OSM file that altpilot uses, still in WGS84. This is the only code that
// touches libosmium; everything downstream works on these plain structs.
struct OsmWay {
  int64_t id = 0;
  std::vector<int64_t> node_ids;
  std::vector<geo::LatLon> coords;  // same length as node_ids
  // Tags that matter for driving (empty when absent).
  std::string highway, name, oneway, junction, width, lanes, area;
};

struct OsmLandmark {
  int64_t node_id = 0;
  geo::LatLon position;
  std::string tag;  // short English tag from LandmarkTagForOsm()
};

struct OsmBuilding {
  int64_t way_id = 0;
  std::vector<geo::LatLon> ring;  // closed: front() == back()
  // From `height`, else `building:levels` × 3 m; NaN when the file says neither.
  double height_m = 0.0;
};

struct OsmExtract {
  std::vector<OsmWay> highway_ways;  // every way with a highway tag
  std::vector<OsmLandmark> landmarks;
  std::vector<OsmBuilding> buildings;
  // Way node references that had no (valid) location in the file: dropped from their ways.
  int64_t missing_locations = 0;
  int64_t nodes_read = 0;
  // Nodes with a key that names a place or a street object (kPlaceKeys: amenity, shop, highway,
  // ...), those of them imported as a landmark, and the "key=value" of the others by count (the
  // tag table's gaps; at most kMaxUnmappedKinds distinct, the rest under "(other)").
  int64_t place_nodes = 0;
  int64_t place_nodes_imported = 0;
  std::map<std::string, int64_t> unmapped_place_kinds;
};

inline constexpr std::string_view kPlaceKeys[] = {
    "amenity",  "shop",      "tourism", "leisure",   "historic",         "memorial", "man_made",
    "natural",  "emergency", "healthcare", "office", "craft",            "barrier",  "highway",
    "railway",  "public_transport", "aeroway", "waterway", "artwork_type"};
inline constexpr size_t kMaxUnmappedKinds = 10000;

// Reads .osm, .osm.gz, .osm.bz2 or .osm.pbf. Errors: NOT_FOUND (no such file), PERMISSION_DENIED
// (unreadable), INVALID_ARGUMENT (unknown format, malformed or truncated data; the message says
// what the parser found).
absl::StatusOr<OsmExtract> ReadOsmFile(const std::string& path);

}  // namespace altpilot::map

#endif  // ALTPILOT_SERVICES_MAP_OSM_READER_H_

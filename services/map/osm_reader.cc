#include "services/map/osm_reader.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <osmium/handler.hpp>
#include <osmium/handler/node_locations_for_ways.hpp>
#include <osmium/index/map/sparse_mem_array.hpp>
#include <osmium/io/any_input.hpp>
#include <osmium/visitor.hpp>

#include "absl/strings/str_cat.h"
#include "services/map/osm_tag_mapping.h"

namespace altpilot::map {
namespace {

constexpr double kMetersPerLevel = 3.0;

std::string TagOr(const osmium::TagList& tags, const char* key) {
  const char* v = tags[key];
  return v ? std::string(v) : std::string();
}

// Parses "12", "12 m", "12.5m"; NaN otherwise.
double ParseMeters(const char* text) {
  if (!text) return std::nan("");
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || !std::isfinite(v) || v <= 0) return std::nan("");
  return v;
}

class ExtractHandler : public osmium::handler::Handler {
 public:
  explicit ExtractHandler(OsmExtract* out) : out_(out) {}

  void node(const osmium::Node& node) {
    ++out_->nodes_read;
    if (node.tags().empty() || !node.location().valid()) return;
    tags_.clear();
    for (const auto& t : node.tags()) tags_.push_back({t.key(), t.value()});
    const OsmTag* place = nullptr;
    for (const OsmTag& t : tags_) {
      for (std::string_view key : kPlaceKeys) {
        if (t.key == key && (place == nullptr || KeyRank(key) < KeyRank(place->key))) place = &t;
      }
    }
    if (place != nullptr) ++out_->place_nodes;
    if (auto tag = LandmarkTagForOsm(tags_)) {
      out_->landmarks.push_back({node.id(), {node.location().lat(), node.location().lon()}, std::move(*tag)});
      if (place != nullptr) ++out_->place_nodes_imported;
    } else if (place != nullptr) {
      auto& kinds = out_->unmapped_place_kinds;
      std::string kind = std::string(place->key) + "=" + std::string(place->value).substr(0, 64);
      if (kinds.size() >= kMaxUnmappedKinds && !kinds.count(kind)) kind = "(other)";
      ++kinds[kind];
    }
  }

  static size_t KeyRank(std::string_view key) {
    for (size_t i = 0; i < std::size(kPlaceKeys); ++i) {
      if (kPlaceKeys[i] == key) return i;
    }
    return std::size(kPlaceKeys);
  }

  void way(const osmium::Way& way) {
    const auto& tags = way.tags();
    if (tags["highway"]) {
      OsmWay w;
      w.id = way.id();
      w.highway = TagOr(tags, "highway");
      w.name = TagOr(tags, "name");
      w.oneway = TagOr(tags, "oneway");
      w.junction = TagOr(tags, "junction");
      w.width = TagOr(tags, "width");
      w.lanes = TagOr(tags, "lanes");
      w.area = TagOr(tags, "area");
      for (const auto& nr : way.nodes()) {
        if (!nr.location().valid()) {
          ++out_->missing_locations;
          continue;
        }
        w.node_ids.push_back(nr.ref());
        w.coords.push_back({nr.location().lat(), nr.location().lon()});
      }
      out_->highway_ways.push_back(std::move(w));
    } else if (tags["building"] && way.nodes().size() >= 4 && way.is_closed()) {
      OsmBuilding b;
      b.way_id = way.id();
      for (const auto& nr : way.nodes()) {
        if (!nr.location().valid()) return;  // an incomplete footprint is no footprint
        b.ring.push_back({nr.location().lat(), nr.location().lon()});
      }
      b.height_m = ParseMeters(tags["height"]);
      if (std::isnan(b.height_m)) {
        const double levels = ParseMeters(tags["building:levels"]);
        if (!std::isnan(levels)) b.height_m = levels * kMetersPerLevel;
      }
      out_->buildings.push_back(std::move(b));
    }
  }

 private:
  OsmExtract* out_;
  std::vector<OsmTag> tags_;
};

}  // namespace

absl::StatusOr<OsmExtract> ReadOsmFile(const std::string& path) {
  std::error_code ec;
  if (path.empty()) return absl::InvalidArgumentError("no map file given");
  if (!std::filesystem::exists(path, ec)) return absl::NotFoundError(absl::StrCat("map file '", path, "' does not exist"));
  if (std::filesystem::is_directory(path, ec)) {
    return absl::InvalidArgumentError(absl::StrCat("map path '", path, "' is a directory, not an OSM file"));
  }
  // Before anything opens it: opening a FIFO blocks until someone writes to it.
  if (!std::filesystem::is_regular_file(path, ec)) {
    return absl::InvalidArgumentError(
        absl::StrCat("map path '", path, "' is not a regular file (a FIFO, device or socket?)"));
  }
  if (!std::ifstream(path).good()) {
    return absl::PermissionDeniedError(absl::StrCat("map file '", path, "' cannot be read (permissions?)"));
  }
  if (std::filesystem::file_size(path, ec) == 0) {
    return absl::InvalidArgumentError(absl::StrCat("map file '", path, "' is empty"));
  }
  OsmExtract out;
  try {
    osmium::io::File file(path);
    osmium::io::Reader reader(file, osmium::osm_entity_bits::node | osmium::osm_entity_bits::way);
    // Two indexes: OSM files edited by hand (JOSM) use negative ids for new objects.
    using Index = osmium::index::map::SparseMemArray<osmium::unsigned_object_id_type, osmium::Location>;
    Index positive, negative;
    osmium::handler::NodeLocationsForWays<Index, Index> locations(positive, negative);
    locations.ignore_errors();  // extracts reference nodes outside their box; those are counted
    ExtractHandler handler(&out);
    osmium::apply(reader, locations, handler);
    reader.close();
  } catch (const std::exception& e) {
    return absl::InvalidArgumentError(
        absl::StrCat("map file '", path, "' is not valid OSM (.osm, .osm.gz, .osm.bz2, .osm.pbf): ", e.what()));
  }
  if (out.nodes_read == 0) {
    return absl::InvalidArgumentError(absl::StrCat("map file '", path, "' contains no OSM nodes"));
  }
  return out;
}

}  // namespace altpilot::map

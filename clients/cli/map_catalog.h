#ifndef ALTPILOT_CLIENTS_CLI_MAP_CATALOG_H_
#define ALTPILOT_CLIENTS_CLI_MAP_CATALOG_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "services/map/landmark_catalog.h"
#include "services/map/road_map.h"

namespace altpilot::cli {

// An in-memory catalog for searching, offline, what a map service would serve: the map's OSM
// landmarks (ids "node/<id>") plus, when `store_path` is set, every landmark of that store.
// Nothing is written.
absl::StatusOr<std::unique_ptr<map::LandmarkCatalog>> OpenSearchCatalog(const map::RoadMap& m,
                                                                        const std::string& store_path,
                                                                        const std::string& encoder_kind);

// A catalog over a SQLite store (created if missing).
absl::StatusOr<std::unique_ptr<map::LandmarkCatalog>> OpenCatalog(const std::string& store_path,
                                                                  const std::string& encoder_kind);

}  // namespace altpilot::cli

#endif  // ALTPILOT_CLIENTS_CLI_MAP_CATALOG_H_

#ifndef ALTPILOT_SERVICES_MAP_INTERNAL_STORE_RULES_H_
#define ALTPILOT_SERVICES_MAP_INTERNAL_STORE_RULES_H_

#include <cstdint>
#include <optional>
#include <string>

#include "services/map/landmark.h"

// What every LandmarkStore implementation (SQLite, PostgreSQL) decides the same way.
namespace altpilot::map::internal {

// Unix time in milliseconds.
int64_t NowMs();

// A new landmark id: "lm_" + 16 hex digits.
std::string NewLandmarkId();

// Upsert of `incoming` against the stored landmark with its id (or else its osm_ref), if any:
// nullopt when nothing would change (same tag and position); otherwise the landmark to write and
// in `*kind` whether it is created or updated. An update keeps the stored id, source, osm_ref and
// times and takes the tag and position; a created landmark without an id gets a new one.
std::optional<Landmark> UpsertResult(const std::optional<Landmark>& existing, const Landmark& incoming,
                                     LandmarkChange::Kind* kind);

}  // namespace altpilot::map::internal

#endif  // ALTPILOT_SERVICES_MAP_INTERNAL_STORE_RULES_H_

#ifndef ALTPILOT_SERVICES_MAP_LANDMARK_STORE_FACTORY_H_
#define ALTPILOT_SERVICES_MAP_LANDMARK_STORE_FACTORY_H_

#include <memory>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "services/map/landmark_store.h"

namespace altpilot::map {

// True for a PostgreSQL connection URI: "postgresql://..." or "postgres://...".
bool IsPostgresStoreSpec(std::string_view spec);

// Opens the landmark store named by `spec` (config key landmarks.store): a PostgreSQL URI
// (libpq syntax, e.g. postgresql://altpilot@db.local:5432/landmarks?sslmode=require) opens
// PostgresLandmarkStore; anything else is a SQLite file path, or ":memory:" for a throwaway store.
// Errors are those of the chosen backend's Open.
absl::StatusOr<std::unique_ptr<LandmarkStore>> OpenLandmarkStore(const std::string& spec);

}  // namespace altpilot::map

#endif  // ALTPILOT_SERVICES_MAP_LANDMARK_STORE_FACTORY_H_

#include "services/map/landmark_store_factory.h"

#include "services/map/postgres_landmark_store.h"
#include "services/map/sqlite_landmark_store.h"

namespace altpilot::map {

bool IsPostgresStoreSpec(std::string_view spec) {
  return spec.rfind("postgresql://", 0) == 0 || spec.rfind("postgres://", 0) == 0;
}

absl::StatusOr<std::unique_ptr<LandmarkStore>> OpenLandmarkStore(const std::string& spec) {
  if (IsPostgresStoreSpec(spec)) {
    auto store = PostgresLandmarkStore::Open(spec);
    if (!store.ok()) return store.status();
    return std::unique_ptr<LandmarkStore>(std::move(*store));
  }
  auto store = SqliteLandmarkStore::Open(spec);
  if (!store.ok()) return store.status();
  return std::unique_ptr<LandmarkStore>(std::move(*store));
}

}  // namespace altpilot::map

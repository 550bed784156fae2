#include "services/map/testing/search_catalog.h"

#include "services/map/sqlite_landmark_store.h"

namespace altpilot::map::testing {

absl::StatusOr<std::unique_ptr<LandmarkCatalog>> InMemoryCatalog(const std::vector<Landmark>& landmarks) {
  auto store = SqliteLandmarkStore::Open(":memory:");
  if (!store.ok()) return store.status();
  auto encoder = text::MakeTextEncoder(text::TextEncoderOptions{});
  if (!encoder.ok()) return encoder.status();
  auto catalog =
      LandmarkCatalog::Create(std::move(*store), std::shared_ptr<const text::TextEncoder>(std::move(*encoder)));
  if (!catalog.ok()) return catalog.status();
  if (auto imported = (*catalog)->Import(landmarks); !imported.ok()) return imported.status();
  return catalog;
}

}  // namespace altpilot::map::testing

#include "clients/cli/map_catalog.h"

#include "services/map/landmark_store_factory.h"

namespace altpilot::cli {

absl::StatusOr<std::unique_ptr<map::LandmarkCatalog>> OpenCatalog(const std::string& store_path,
                                                                  const std::string& encoder_kind) {
  auto store = map::OpenLandmarkStore(store_path);  // SQLite, or a postgresql:// URI
  if (!store.ok()) return store.status();
  text::TextEncoderOptions o;
  o.kind = encoder_kind;
  auto enc = text::MakeTextEncoder(o);
  if (!enc.ok()) return enc.status();
  return map::LandmarkCatalog::Create(std::move(*store), std::shared_ptr<const text::TextEncoder>(std::move(*enc)));
}

absl::StatusOr<std::unique_ptr<map::LandmarkCatalog>> OpenSearchCatalog(const map::RoadMap& m,
                                                                        const std::string& store_path,
                                                                        const std::string& encoder_kind) {
  auto catalog = OpenCatalog(":memory:", encoder_kind);
  if (!catalog.ok()) return catalog.status();
  std::vector<map::Landmark> all = m.osm_landmarks();
  for (auto& l : all) l.id = l.osm_ref;  // stable, meaningful ids for OSM nodes
  if (!store_path.empty()) {
    auto store = map::OpenLandmarkStore(store_path);
    if (!store.ok()) return store.status();
    auto stored = (*store)->List(std::nullopt, 0);
    if (!stored.ok()) return stored.status();
    for (auto& l : *stored) {
      l.osm_ref.clear();  // the store's copy of an OSM node is its own entry
      all.push_back(l);
    }
  }
  if (auto s = (*catalog)->Import(all); !s.ok()) return s.status();
  return catalog;
}

}  // namespace altpilot::cli

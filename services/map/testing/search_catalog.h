#ifndef ALTPILOT_SERVICES_MAP_TESTING_SEARCH_CATALOG_H_
#define ALTPILOT_SERVICES_MAP_TESTING_SEARCH_CATALOG_H_

#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "services/map/landmark_catalog.h"

namespace altpilot::map::testing {

// A searchable catalog of `landmarks` in an in-memory SQLite store, with the default (WordNet)
// text encoder: what the language tests search.
absl::StatusOr<std::unique_ptr<LandmarkCatalog>> InMemoryCatalog(const std::vector<Landmark>& landmarks);

}  // namespace altpilot::map::testing

#endif  // ALTPILOT_SERVICES_MAP_TESTING_SEARCH_CATALOG_H_

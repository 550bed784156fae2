#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_GOAL_WORLD_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_GOAL_WORLD_H_

#include <algorithm>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "services/map/landmark_catalog.h"
#include "services/map/road_map.h"

namespace altpilot::goal_gateway {

// What resolving a goal needs from the map side: the road map (frame, roads, routing) and the
// landmarks by meaning. In process (InProcessGoalWorld: `altpilot goal`, tests) or through the
// map service (server/map_service_goal_world.h: the gateway service).
class GoalWorld {
 public:
  virtual ~GoalWorld() = default;
  // FAILED_PRECONDITION when no map is loaded; UNAVAILABLE when the map side does not answer.
  virtual absl::StatusOr<std::shared_ptr<const map::RoadMap>> Map() = 0;
  // The `k` landmarks whose tags best match `description`, best first.
  virtual absl::StatusOr<std::vector<map::ScoredLandmark>> Search(std::string_view description, int k) = 0;
  // NOT_FOUND for an unknown id.
  virtual absl::StatusOr<map::Landmark> Get(const std::string& id) = 0;
  // How alike two kinds of place (tags) are in the landmarks' text space: 1 for the same tag, else
  // the best score a landmark of kind `b` gets when searching for `a` (0 when none is among the
  // best `k`). "atm" and "cash machine" are one kind (0.97 with the WordNet encoder); "cafe" and
  // "restaurant" are two (0.47).
  virtual absl::StatusOr<float> KindSimilarity(std::string_view a, std::string_view b, int k) {
    if (a == b) return 1.0f;
    auto hits = Search(a, k);
    if (!hits.ok()) return hits.status();
    float best = 0.0f;
    for (const auto& h : *hits) {
      if (h.landmark.tag == b) best = std::max(best, h.score);
    }
    return best;
  }
};

// Over a loaded road map and a catalog held by the caller.
class InProcessGoalWorld final : public GoalWorld {
 public:
  InProcessGoalWorld(std::shared_ptr<const map::RoadMap> map, const map::LandmarkCatalog* catalog)
      : map_(std::move(map)), catalog_(catalog) {}
  absl::StatusOr<std::shared_ptr<const map::RoadMap>> Map() override { return map_; }
  absl::StatusOr<std::vector<map::ScoredLandmark>> Search(std::string_view description, int k) override {
    return catalog_->Search(description, k);
  }
  absl::StatusOr<map::Landmark> Get(const std::string& id) override { return catalog_->Get(id); }

 private:
  std::shared_ptr<const map::RoadMap> map_;
  const map::LandmarkCatalog* catalog_;
};

}  // namespace altpilot::goal_gateway

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_GOAL_WORLD_H_

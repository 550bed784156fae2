#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_MAP_SERVICE_GOAL_WORLD_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_MAP_SERVICE_GOAL_WORLD_H_

#include <chrono>
#include <memory>
#include <string>

#include "altpilot/v1/map.grpc.pb.h"
#include "services/goal_gateway/goal_world.h"
#include "services/map/client/map_source.h"

namespace altpilot::goal_gateway::server {

// The goal world of the gateway service: landmarks searched by the map service (its encoder, its
// store), the road map loaded through MapSource from the file the map service serves (cached;
// reloaded when the map service loads another).
class MapServiceGoalWorld final : public GoalWorld {
 public:
  MapServiceGoalWorld(const std::string& map_service, std::chrono::milliseconds deadline);
  absl::StatusOr<std::shared_ptr<const map::RoadMap>> Map() override;
  absl::StatusOr<std::vector<map::ScoredLandmark>> Search(std::string_view description, int k) override;
  absl::StatusOr<map::Landmark> Get(const std::string& id) override;

 private:
  const std::string address_;
  const std::chrono::milliseconds deadline_;
  std::unique_ptr<v1::MapService::Stub> map_rpc_;
  map::client::MapSource source_;
};

}  // namespace altpilot::goal_gateway::server

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_MAP_SERVICE_GOAL_WORLD_H_

#include "services/goal_gateway/server/map_service_goal_world.h"

#include "common/rpc/client.h"
#include "common/rpc/status.h"
#include "services/goal_gateway/server/serialization.h"

namespace altpilot::goal_gateway::server {
namespace {

map::client::MapSourceOptions SourceOptions(const std::string& address, std::chrono::milliseconds deadline) {
  map::client::MapSourceOptions o;
  o.map_service = address;
  o.deadline = deadline;
  o.mirror_landmarks = false;  // landmarks are searched on the map service; only the road map is needed here
  return o;
}

}  // namespace

MapServiceGoalWorld::MapServiceGoalWorld(const std::string& map_service, std::chrono::milliseconds deadline)
    : address_(map_service),
      deadline_(deadline),
      map_rpc_(v1::MapService::NewStub(rpc::MakeChannel(map_service))),  // generated gRPC client
      source_(SourceOptions(map_service, deadline)) {}

absl::StatusOr<std::shared_ptr<const map::RoadMap>> MapServiceGoalWorld::Map() {
  auto m = source_.Map();
  if (!m.ok()) return m.status();
  return m->first;
}

absl::StatusOr<std::vector<map::ScoredLandmark>> MapServiceGoalWorld::Search(std::string_view description, int k) {
  v1::SearchLandmarksRequest req;
  req.set_query(std::string(description));
  req.set_k(static_cast<uint32_t>(k));
  v1::SearchLandmarksResponse resp;
  auto ctx = rpc::MakeClientContext(deadline_);
  if (auto s = rpc::FromGrpcStatus(map_rpc_->SearchLandmarks(ctx.get(), req, &resp), "map service " + address_);
      !s.ok()) {
    return s;
  }
  std::vector<map::ScoredLandmark> out;
  for (const auto& r : resp.results()) out.push_back(map::ScoredLandmark{FromProto(r.landmark()), r.score()});
  return out;
}

absl::StatusOr<map::Landmark> MapServiceGoalWorld::Get(const std::string& id) {
  v1::GetLandmarkRequest req;
  req.set_id(id);
  v1::Landmark resp;
  auto ctx = rpc::MakeClientContext(deadline_);
  if (auto s = rpc::FromGrpcStatus(map_rpc_->GetLandmark(ctx.get(), req, &resp), "map service " + address_); !s.ok()) {
    return s;
  }
  return FromProto(resp);
}

}  // namespace altpilot::goal_gateway::server

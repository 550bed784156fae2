#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_GOAL_GATEWAY_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_GOAL_GATEWAY_H_

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "altpilot/v1/goal.pb.h"
#include "altpilot/v1/map.grpc.pb.h"
#include "altpilot/v1/pilot.grpc.pb.h"
#include "common/auth/token_auth.h"
#include "services/goal_gateway/goal_resolver.h"
#include "services/goal_gateway/goal_store.h"
#include "services/goal_gateway/goal_text_parser.h"
#include "services/goal_gateway/server/map_service_goal_world.h"
#include "services/goal_gateway/server/vehicle_history.h"
#include "services/goal_gateway/server/vehicle_watch.h"

namespace altpilot::goal_gateway::server {

// What the gateway reads from the goal_gateway config section (deploy/config/goal_gateway.yaml).
struct GatewayOptions {
  std::string map_service = "127.0.0.1:50051";
  // vehicle id -> its pilot service.
  std::map<std::string, std::string> vehicles = {{"car-1", "127.0.0.1:50057"}};
  std::string default_vehicle = "car-1";
  // YAML with tokens and roles (common/auth/token_auth.h); empty: a rider and an operator token
  // are made for this run and printed.
  std::string tokens_file;
  auth::TokenAuthOptions auth;
  std::string store_path = "altpilot-goals.db";
  ResolverOptions resolver;
  OfflineParserOptions offline;
  std::optional<LlmOptions> llm;
  // Mission options for riders' goals (operators may send their own).
  v1::MissionOptions mission;
  std::chrono::milliseconds deadline{5000};  // per call to the map service or a pilot
};

// The gateway's operations, shared by the gRPC service and the REST server: each authorizes the
// caller's "Bearer <token>" for its role, then does the work. Thread-safe.
class GoalGateway {
 public:
  static absl::StatusOr<std::unique_ptr<GoalGateway>> Create(const GatewayOptions& options);

  absl::StatusOr<v1::GoalResolution> Resolve(std::string_view authorization, const v1::GoalRequest& request);
  absl::StatusOr<v1::GoalRecord> Submit(std::string_view authorization, const v1::GoalRequest& request);
  absl::StatusOr<v1::GoalRecord> Get(std::string_view authorization, const v1::GetGoalRequest& request);
  absl::StatusOr<v1::ListLandmarksResponse> ListLandmarks(std::string_view authorization,
                                                          const v1::ListLandmarksRequest& request);
  absl::StatusOr<v1::SearchLandmarksResponse> SearchLandmarks(std::string_view authorization,
                                                              const v1::SearchLandmarksRequest& request);
  absl::StatusOr<v1::Landmark> CreateLandmark(std::string_view authorization, const v1::CreateLandmarkRequest& request);
  absl::StatusOr<v1::Landmark> UpdateLandmark(std::string_view authorization, const v1::UpdateLandmarkRequest& request);
  absl::StatusOr<v1::DeleteLandmarkResponse> DeleteLandmark(std::string_view authorization,
                                                            const v1::DeleteLandmarkRequest& request);
  // The landmark audit's findings (operators only: a rider sees nothing of them), and an
  // operator's decision about one (recorded under the operator's name).
  absl::StatusOr<v1::ListFindingsResponse> ListFindings(std::string_view authorization,
                                                        const v1::ListFindingsRequest& request);
  absl::StatusOr<v1::Finding> ResolveFinding(std::string_view authorization, v1::ResolveFindingRequest request);
  absl::StatusOr<v1::MapInfo> GetMapInfo(std::string_view authorization, const v1::GetMapInfoRequest& request);
  absl::StatusOr<v1::RoadNetwork> GetRoads(std::string_view authorization, const v1::GetRoadsRequest& request);
  absl::StatusOr<v1::ListVehiclesResponse> ListVehicles(std::string_view authorization,
                                                        const v1::ListVehiclesRequest& request);
  // A live relay of the vehicle's mission status stream (NOT_FOUND for an unknown vehicle).
  absl::StatusOr<std::unique_ptr<VehicleWatch>> WatchVehicle(std::string_view authorization,
                                                             const std::string& vehicle_id,
                                                             std::function<void(const v1::MissionStatus&)> on_status);

  // What the gateway kept of the vehicle's missions (VehicleHistoryStore; NOT_FOUND for an unknown
  // vehicle or a mission no longer kept).
  absl::StatusOr<v1::VehicleHistory> GetVehicleHistory(std::string_view authorization,
                                                       const v1::GetVehicleHistoryRequest& request);

  // The options of the missions riders start from now on (operators may give their own): what
  // `goal_gateway.mission` configured until this is called (`demo --wait-for-goal` passes the
  // start it prepared, so a dashboard's goal drives from the known start it was asked for).
  void SetMissionOptions(const v1::MissionOptions& options);

  // The tokens made for this run when no tokens file is configured (else empty).
  const std::string& run_rider_token() const { return run_rider_token_; }
  const std::string& run_operator_token() const { return run_operator_token_; }

 private:
  GoalGateway() = default;
  absl::StatusOr<v1::GoalResolution> ResolveAuthorized(const v1::GoalRequest& request);
  absl::StatusOr<v1::PilotService::Stub*> PilotOf(const std::string& vehicle_id);
  // Where the vehicle's pilot says the car is, when its localization is LOCALIZED.
  std::optional<geo::LatLon> CarPosition(const std::string& vehicle_id);

  GatewayOptions options_;
  absl::Mutex mission_mu_;
  v1::MissionOptions mission_options_ ABSL_GUARDED_BY(mission_mu_);
  std::unique_ptr<auth::TokenAuthenticator> auth_;
  std::string run_rider_token_, run_operator_token_;
  std::unique_ptr<MapServiceGoalWorld> world_;
  std::unique_ptr<GoalTextParser> parser_;
  std::unique_ptr<GoalResolver> resolver_;
  std::unique_ptr<GoalStore> store_;
  std::unique_ptr<v1::MapService::Stub> map_rpc_;
  std::map<std::string, std::unique_ptr<v1::PilotService::Stub>> pilots_;
  // Every vehicle's status stream, always on, into the history (declared last: the watches stop
  // before the store and the stubs they use go away).
  std::unique_ptr<VehicleHistoryStore> history_ = std::make_unique<VehicleHistoryStore>();
  std::vector<std::unique_ptr<VehicleWatch>> history_watches_;
};

}  // namespace altpilot::goal_gateway::server

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_GOAL_GATEWAY_H_

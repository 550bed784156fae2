#ifndef ALTPILOT_SERVICES_MAP_SERVER_MAP_GRPC_SERVICE_H_
#define ALTPILOT_SERVICES_MAP_SERVER_MAP_GRPC_SERVICE_H_

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <prometheus/counter.h>
#include <prometheus/gauge.h>

#include "altpilot/v1/map.grpc.pb.h"
#include "common/rpc/bounded_executor.h"
#include "services/map/map_state.h"

namespace altpilot::map::server {

// Per-request bounds: larger requests are refused with INVALID_ARGUMENT / RESOURCE_EXHAUSTED
// instead of being served slowly.
struct MapServiceLimits {
  int max_sample_poses = 100000;
  int max_closest_points = 10000;
  int max_search_k = 1000;
  int max_list = 100000;
  int default_list = 1000;
  // Directories LoadMap may read from (a path resolves, symlinks and "..", inside one of them);
  // empty: any regular file the service can read. Set it on a service others can reach: a path
  // outside is refused with the same PERMISSION_DENIED whether or not it exists.
  std::vector<std::string> load_dirs;
  // Changes WatchLandmarks reads from the store at a time (and holds per stream).
  int watch_page = 512;
  // Worker pool for loads and durable writes.
  int worker_threads = 2;
  int max_queued = 64;
  // ReportLandmarkEvidence: batches per request; the audit.auto_apply policy and its confidence.
  int max_evidence_batches = 64;
  bool audit_auto_apply = false;
  double audit_auto_apply_confidence = 0.95;
};

// The thin gRPC adapter of the map service (callback API): validates, converts, calls the domain,
// maps errors with rpc::ToGrpcStatus. Microsecond reads (nearest road point, intersections, one
// landmark) answer on the callback thread; loads, fsync'ed writes, semantic search (a new phrase
// goes through WordNet), GeoJSON and road-network exports run on a bounded worker pool
// (RESOURCE_EXHAUSTED when it is full).
// The audit's Prometheus series (null members: not exported).
struct AuditMetrics {
  prometheus::Counter* batches = nullptr;     // evidence batches stored
  prometheus::Counter* duplicates = nullptr;  // batches received again (changed nothing)
  prometheus::Counter* applied = nullptr;     // findings accepted (by an operator or the policy)
  std::map<FindingKind, prometheus::Gauge*> open_findings;  // by kind, after each change
};

class MapGrpcService final : public v1::MapService::CallbackService {
 public:
  MapGrpcService(MapState* state, MapServiceLimits limits = {}, AuditMetrics metrics = {});
  ~MapGrpcService() override;

  grpc::ServerUnaryReactor* LoadMap(grpc::CallbackServerContext*, const v1::LoadMapRequest*, v1::MapInfo*) override;
  grpc::ServerUnaryReactor* GetMapInfo(grpc::CallbackServerContext*, const v1::GetMapInfoRequest*,
                                       v1::MapInfo*) override;
  grpc::ServerUnaryReactor* GetRoads(grpc::CallbackServerContext*, const v1::GetRoadsRequest*,
                                     v1::RoadNetwork*) override;
  grpc::ServerUnaryReactor* NearestRoadPoint(grpc::CallbackServerContext*, const v1::NearestRoadPointRequest*,
                                             v1::RoadPoint*) override;
  grpc::ServerUnaryReactor* ClosestRoadPoints(grpc::CallbackServerContext*, const v1::ClosestRoadPointsRequest*,
                                              v1::ClosestRoadPointsResponse*) override;
  grpc::ServerUnaryReactor* NearestIntersection(grpc::CallbackServerContext*, const v1::NearestIntersectionRequest*,
                                                v1::Intersection*) override;
  grpc::ServerUnaryReactor* ListIntersections(grpc::CallbackServerContext*, const v1::ListIntersectionsRequest*,
                                              v1::ListIntersectionsResponse*) override;
  grpc::ServerUnaryReactor* SampleRoadPoses(grpc::CallbackServerContext*, const v1::SampleRoadPosesRequest*,
                                            v1::SampleRoadPosesResponse*) override;
  grpc::ServerUnaryReactor* ReportLandmarkEvidence(grpc::CallbackServerContext*,
                                                   const v1::ReportLandmarkEvidenceRequest*,
                                                   v1::ReportLandmarkEvidenceResponse*) override;
  grpc::ServerUnaryReactor* ListFindings(grpc::CallbackServerContext*, const v1::ListFindingsRequest*,
                                         v1::ListFindingsResponse*) override;
  grpc::ServerUnaryReactor* ResolveFinding(grpc::CallbackServerContext*, const v1::ResolveFindingRequest*,
                                           v1::Finding*) override;
  grpc::ServerUnaryReactor* CreateLandmark(grpc::CallbackServerContext*, const v1::CreateLandmarkRequest*,
                                           v1::Landmark*) override;
  grpc::ServerUnaryReactor* GetLandmark(grpc::CallbackServerContext*, const v1::GetLandmarkRequest*,
                                        v1::Landmark*) override;
  grpc::ServerUnaryReactor* UpdateLandmark(grpc::CallbackServerContext*, const v1::UpdateLandmarkRequest*,
                                           v1::Landmark*) override;
  grpc::ServerUnaryReactor* DeleteLandmark(grpc::CallbackServerContext*, const v1::DeleteLandmarkRequest*,
                                           v1::DeleteLandmarkResponse*) override;
  grpc::ServerUnaryReactor* ListLandmarks(grpc::CallbackServerContext*, const v1::ListLandmarksRequest*,
                                          v1::ListLandmarksResponse*) override;
  grpc::ServerUnaryReactor* SearchLandmarks(grpc::CallbackServerContext*, const v1::SearchLandmarksRequest*,
                                            v1::SearchLandmarksResponse*) override;
  grpc::ServerUnaryReactor* ImportGeoJson(grpc::CallbackServerContext*, const v1::ImportGeoJsonRequest*,
                                          v1::ImportGeoJsonResponse*) override;
  grpc::ServerUnaryReactor* ExportGeoJson(grpc::CallbackServerContext*, const v1::ExportGeoJsonRequest*,
                                          v1::ExportGeoJsonResponse*) override;
  grpc::ServerWriteReactor<v1::LandmarkChange>* WatchLandmarks(grpc::CallbackServerContext*,
                                                               const v1::WatchLandmarksRequest*) override;

 private:
  // Runs `work` on the worker pool and finishes the reactor with its status.
  grpc::ServerUnaryReactor* Offload(grpc::CallbackServerContext* ctx, std::function<absl::Status()> work);
  // Resolves the position of a landmark request: lat/lon if set, else map x/y through the current map.
  absl::StatusOr<geo::LatLon> ResolvePosition(const v1::LatLon* ll, const v1::Point2* xy, const char* field) const;

  MapState* state_;
  const MapServiceLimits limits_;
  const AuditMetrics metrics_;
  // Sets the open-findings gauges from the catalog (after evidence or a decision).
  void UpdateFindingGauges();
  std::unique_ptr<rpc::BoundedExecutor> executor_;
};

}  // namespace altpilot::map::server

#endif  // ALTPILOT_SERVICES_MAP_SERVER_MAP_GRPC_SERVICE_H_

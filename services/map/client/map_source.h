#ifndef ALTPILOT_SERVICES_MAP_CLIENT_MAP_SOURCE_H_
#define ALTPILOT_SERVICES_MAP_CLIENT_MAP_SOURCE_H_

#include <chrono>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include <grpcpp/grpcpp.h>

#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "altpilot/v1/map.grpc.pb.h"
#include "services/map/landmark.h"
#include "services/map/road_map.h"

// Where the car's services (localization, planner) get their map and landmarks: the map service. The road map is loaded from the
// file the map service reports (or a configured local path) and cached; the landmarks are mirrored
// by a background WatchLandmarks stream (replayed from revision 0, or from the revision of the
// landmark cache file, then live), which reconnects with backoff when the map service goes away,
// so sessions keep their last landmarks meanwhile. A map service whose store is older than the
// mirror (a new or restored store) is mirrored again from 0.
namespace altpilot::map::client {

struct MapSourceOptions {
  std::string map_service = "127.0.0.1:50051";
  // A local OSM file to localize on instead of the map service's current map (landmarks still come
  // from the map service unless the session gives its own).
  std::string map_path;
  std::chrono::milliseconds deadline{5000};
  // How long Landmarks() waits for the landmark mirror to catch up with the map service.
  std::chrono::milliseconds catch_up{5000};
  // A file the mirrored landmarks are kept in (JSON, replaced atomically at most every
  // cache_interval while they change, and at shutdown), so a car that starts without its edge
  // has the landmarks it last saw; the change stream then resumes after the cached revision.
  // Empty: memory only.
  std::string landmarks_cache;
  std::chrono::milliseconds cache_interval{2000};
  // Mirror the landmarks at all (the planner and the goal gateway need only the road map: across
  // a car/edge link every mirror is its own replay of the fleet's landmarks).
  bool mirror_landmarks = true;
};

// The mirrored landmarks at one revision (immutable; replaced on every change).
struct LandmarkSnapshot {
  uint64_t revision = 0;
  std::shared_ptr<const std::map<std::string, Landmark>> landmarks;
};

class MapSource {
 public:
  explicit MapSource(MapSourceOptions options);
  ~MapSource();
  MapSource(const MapSource&) = delete;
  MapSource& operator=(const MapSource&) = delete;

  // The map to localize on and the map service's landmark revision at the time of asking (0 when
  // only a local map is configured and the map service does not answer or times out). UNAVAILABLE naming the
  // address when the map service does not answer and no local map is configured.
  absl::StatusOr<std::pair<std::shared_ptr<const RoadMap>, uint64_t>> Map();

  // The landmarks once the mirror has seen `revision` (waits up to catch_up; UNAVAILABLE after;
  // FAILED_PRECONDITION without mirror_landmarks).
  absl::StatusOr<LandmarkSnapshot> Landmarks(uint64_t revision);
  // The latest snapshot without waiting.
  LandmarkSnapshot Latest() const;

 private:
  void Feed();
  void Apply(const v1::LandmarkChange& change) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  void LoadCache() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  void PersistLoop();
  void WriteCache(const LandmarkSnapshot& snapshot) const;

  const MapSourceOptions options_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::MapService::Stub> map_rpc_;

  absl::Mutex map_mu_;
  std::string map_key_ ABSL_GUARDED_BY(map_mu_);
  std::shared_ptr<const RoadMap> map_ ABSL_GUARDED_BY(map_mu_);

  mutable absl::Mutex mu_;
  LandmarkSnapshot snapshot_ ABSL_GUARDED_BY(mu_);
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;
  grpc::ClientContext* watch_ctx_ ABSL_GUARDED_BY(mu_) = nullptr;
  bool dirty_ ABSL_GUARDED_BY(mu_) = false;  // changed since the cache was written
  std::thread feed_, persist_;
};

}  // namespace altpilot::map::client

#endif  // ALTPILOT_SERVICES_MAP_CLIENT_MAP_SOURCE_H_

#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_VEHICLE_WATCH_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_VEHICLE_WATCH_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <thread>

#include <grpcpp/client_context.h>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "altpilot/v1/pilot.grpc.pb.h"

namespace altpilot::goal_gateway::server {

// One vehicle's mission status stream, relayed from its pilot's Watch on a thread of its own; it
// reconnects (every second) while the pilot is away, so a watcher survives a pilot restart.
// `on_status` runs on that thread. Destruction cancels the stream and joins.
class VehicleWatch {
 public:
  // Particles per status relayed to displays (the pilot sends an evenly spaced subset).
  static constexpr uint32_t kDisplayParticles = 100;

  VehicleWatch(v1::PilotService::Stub* pilot, std::function<void(const v1::MissionStatus&)> on_status,
               uint32_t max_particles = kDisplayParticles);
  ~VehicleWatch();
  VehicleWatch(const VehicleWatch&) = delete;
  VehicleWatch& operator=(const VehicleWatch&) = delete;

 private:
  void Run();

  v1::PilotService::Stub* pilot_;
  const uint32_t max_particles_;
  std::function<void(const v1::MissionStatus&)> on_status_;
  absl::Mutex mu_;
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;
  grpc::ClientContext* ctx_ ABSL_GUARDED_BY(mu_) = nullptr;
  std::thread thread_;
};

// The newest status of a watch, for a consumer that polls (the REST server's event stream).
class LatestStatus {
 public:
  void Offer(const v1::MissionStatus& status);
  // The status offered since the last Take, waiting up to `timeout`; false on timeout.
  bool Take(absl::Duration timeout, v1::MissionStatus* out);

 private:
  absl::Mutex mu_;
  bool fresh_ ABSL_GUARDED_BY(mu_) = false;
  v1::MissionStatus latest_ ABSL_GUARDED_BY(mu_);
};

}  // namespace altpilot::goal_gateway::server

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_VEHICLE_WATCH_H_

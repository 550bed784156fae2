#include "services/goal_gateway/server/vehicle_watch.h"

#include "absl/time/clock.h"

namespace altpilot::goal_gateway::server {

VehicleWatch::VehicleWatch(v1::PilotService::Stub* pilot, std::function<void(const v1::MissionStatus&)> on_status,
                           uint32_t max_particles)
    : pilot_(pilot), max_particles_(max_particles), on_status_(std::move(on_status)) {
  thread_ = std::thread([this] { Run(); });
}

VehicleWatch::~VehicleWatch() {
  {
    absl::MutexLock lock(&mu_);
    stopping_ = true;
    if (ctx_ != nullptr) ctx_->TryCancel();
  }
  thread_.join();
}

void VehicleWatch::Run() {
  for (;;) {
    // No deadline: a watch lasts as long as its watcher; cancellation ends it.
    grpc::ClientContext ctx;
    {
      absl::MutexLock lock(&mu_);
      if (stopping_) return;
      ctx_ = &ctx;
    }
    // The pilot may be across a car/edge link: ask only for what a display draws (a full status
    // is ~23 kB, most of it the landmark queries' features, the particles and the route), and
    // put the route back in when the pilot says it is the one it sent last.
    v1::WatchMissionRequest request;
    request.set_max_particles(max_particles_);
    request.set_omit_landmark_queries(true);
    request.set_route_on_change(true);
    auto reader = pilot_->Watch(&ctx, request);
    v1::MissionStatus status;
    google::protobuf::RepeatedPtrField<v1::Point2> route;
    while (reader->Read(&status)) {
      if (status.route_unchanged()) {
        *status.mutable_route() = route;
        status.set_route_unchanged(false);
      } else {
        route = status.route();
      }
      on_status_(status);
    }
    (void)reader->Finish();
    absl::MutexLock lock(&mu_);
    ctx_ = nullptr;
    const auto stop = [this]() ABSL_SHARED_LOCKS_REQUIRED(mu_) { return stopping_; };
    if (mu_.AwaitWithTimeout(absl::Condition(&stop), absl::Seconds(1))) return;
  }
}

void LatestStatus::Offer(const v1::MissionStatus& status) {
  absl::MutexLock lock(&mu_);
  latest_ = status;
  fresh_ = true;
}

bool LatestStatus::Take(absl::Duration timeout, v1::MissionStatus* out) {
  absl::MutexLock lock(&mu_);
  if (!mu_.AwaitWithTimeout(absl::Condition(&fresh_), timeout)) return false;
  *out = latest_;
  fresh_ = false;
  return true;
}

}  // namespace altpilot::goal_gateway::server

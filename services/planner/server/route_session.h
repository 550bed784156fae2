#ifndef ALTPILOT_SERVICES_PLANNER_SERVER_ROUTE_SESSION_H_
#define ALTPILOT_SERVICES_PLANNER_SERVER_ROUTE_SESSION_H_

#include <chrono>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "altpilot/v1/planner.pb.h"
#include "services/map/road_map.h"
#include "services/planner/controllers.h"
#include "services/planner/frenet_planner.h"
#include "services/planner/route_window.h"
#include "services/planner/server/serialization.h"

namespace altpilot::planner::server {

// One planned route in the service and the tracking state that follows the car along it: the
// RouteTracker (progress), the previous trajectory (Frenet replanning starts from it) and the
// speed PID. Thread-safe; ticks are serialized.
class RouteSession {
 public:
  // `map` is the map the route was planned on; the session keeps it alive. INVALID_ARGUMENT for
  // invalid tracker options or a route the tracker refuses.
  static absl::StatusOr<std::shared_ptr<RouteSession>> Create(std::string id, std::shared_ptr<const map::RoadMap> map,
                                                              Route route, const RouteTrackerOptions& tracker,
                                                              const PidGains& speed_pid);

  const std::string& id() const { return id_; }

  // One tick (see PlannerService.Plan). `frenet` and `tracking` are the service's, shared by all
  // sessions. The car's tangential acceleration is estimated from the speed change since the last
  // tick (0 on a first tick or dt = 0).
  absl::StatusOr<v1::PlanResponse> Plan(const PlanTick& tick, const FrenetPlanner& frenet,
                                        const TrackingOptions& tracking);

  std::chrono::steady_clock::time_point last_used();

 private:
  RouteSession(std::string id, std::shared_ptr<const map::RoadMap> map, RouteTracker tracker, const PidGains& gains)
      : id_(std::move(id)),
        map_(std::move(map)),
        tracker_(std::move(tracker)),
        pid_(gains),
        last_used_(std::chrono::steady_clock::now()) {}

  const std::string id_;
  const std::shared_ptr<const map::RoadMap> map_;
  absl::Mutex mu_;
  RouteTracker tracker_ ABSL_GUARDED_BY(mu_);
  Trajectory previous_ ABSL_GUARDED_BY(mu_);
  bool has_previous_ ABSL_GUARDED_BY(mu_) = false;
  Pid pid_ ABSL_GUARDED_BY(mu_);
  double last_speed_m_s_ ABSL_GUARDED_BY(mu_) = 0.0;
  bool has_last_speed_ ABSL_GUARDED_BY(mu_) = false;
  std::chrono::steady_clock::time_point last_used_ ABSL_GUARDED_BY(mu_);
};

}  // namespace altpilot::planner::server

#endif  // ALTPILOT_SERVICES_PLANNER_SERVER_ROUTE_SESSION_H_

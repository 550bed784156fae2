#include "services/planner/server/planner_server.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"

namespace altpilot::planner::server {
namespace {

absl::Status IntInRange(const Config& c, const char* key, int64_t lo, int64_t hi, int64_t* v) {
  ALTPILOT_ASSIGN_OR_RETURN(*v, c.GetInt(key, *v));
  if (*v < lo || *v > hi) {
    return absl::InvalidArgumentError(absl::StrCat(key, " = ", *v, " must be in [", lo, ", ", hi, "]"));
  }
  return absl::OkStatus();
}

// Reads `key` into `*v` (kept when absent) and checks lo < v <= hi, or lo <= v <= hi when
// `lo_inclusive`.
absl::Status DoubleInRange(const Config& c, const char* key, double lo, double hi, bool lo_inclusive, double* v) {
  ALTPILOT_ASSIGN_OR_RETURN(*v, c.GetDouble(key, *v));
  if (!std::isfinite(*v) || (lo_inclusive ? *v < lo : *v <= lo) || *v > hi) {
    return absl::InvalidArgumentError(
        absl::StrCat(key, " = ", *v, " must be in ", lo_inclusive ? "[" : "(", lo, ", ", hi, "]"));
  }
  return absl::OkStatus();
}

absl::Status Positive(const Config& c, const char* key, double hi, double* v) {
  return DoubleInRange(c, key, 0.0, hi, false, v);
}
absl::Status NonNegative(const Config& c, const char* key, double hi, double* v) {
  return DoubleInRange(c, key, 0.0, hi, true, v);
}

absl::Status ReadVehicle(const Config& c, VehicleLimits* l) {
  if (auto s = Positive(c, "vehicle.wheelbase_m", 20.0, &l->wheelbase_m); !s.ok()) return s;
  if (auto s = Positive(c, "vehicle.max_steer_rad", 1.5, &l->max_steer_rad); !s.ok()) return s;
  if (auto s = Positive(c, "vehicle.max_accel_m_s2", 20.0, &l->max_accel_m_s2); !s.ok()) return s;
  if (auto s = Positive(c, "vehicle.max_brake_m_s2", 20.0, &l->max_brake_m_s2); !s.ok()) return s;
  if (auto s = Positive(c, "vehicle.max_speed_m_s", 100.0, &l->max_speed_m_s); !s.ok()) return s;
  return Positive(c, "vehicle.width_m", 10.0, &l->width_m);
}

absl::Status ReadPlanner(const Config& c, PlannerOptions* p) {
  VehicleLimits limits;
  if (auto s = ReadVehicle(c, &limits); !s.ok()) return s;
  p->frenet.limits = limits;
  p->tracking.limits = limits;
  // The speed loop's output is an acceleration demand: it spans exactly what the car can do.
  p->tracking.speed_pid.output_min = -limits.max_brake_m_s2;
  p->tracking.speed_pid.output_max = limits.max_accel_m_s2;

  if (auto s = Positive(c, "cruise_speed_m_s", limits.max_speed_m_s, &p->frenet.cruise_speed_m_s); !s.ok()) return s;
  if (auto s = Positive(c, "lookahead_m", 1000.0, &p->tracker.lookahead_m); !s.ok()) return s;
  if (auto s = Positive(c, "route.max_goal_snap_m", 1000.0, &p->route.max_goal_snap_m); !s.ok()) return s;
  if (auto s = Positive(c, "route.max_start_snap_m", 1000.0, &p->route.max_start_snap_m); !s.ok()) return s;
  // The local planner drives forward only, so the service plans no U-turns unless told to.
  auto uturn = c.GetBool("route.uturn_at_dead_ends", false);
  if (!uturn.ok()) return uturn.status();
  p->route.uturn_at_dead_ends = *uturn;

  FrenetOptions& f = p->frenet;
  if (auto s = NonNegative(c, "frenet.clearance_margin_m", 10.0, &f.clearance_margin_m); !s.ok()) return s;
  if (auto s = Positive(c, "frenet.comfort_accel_m_s2", 20.0, &f.comfort_accel_m_s2); !s.ok()) return s;
  if (auto s = Positive(c, "frenet.comfort_decel_m_s2", 20.0, &f.comfort_decel_m_s2); !s.ok()) return s;
  if (auto s = Positive(c, "frenet.comfort_lateral_accel_m_s2", 20.0, &f.comfort_lateral_accel_m_s2); !s.ok()) {
    return s;
  }
  if (auto s = Positive(c, "frenet.max_lateral_accel_m_s2", 20.0, &f.max_lateral_accel_m_s2); !s.ok()) return s;

  TrackingOptions& t = p->tracking;
  if (auto s = NonNegative(c, "tracking.stanley_gain", 100.0, &t.stanley.gain); !s.ok()) return s;
  if (auto s = NonNegative(c, "tracking.speed_kp", 100.0, &t.speed_pid.kp); !s.ok()) return s;
  if (auto s = NonNegative(c, "tracking.speed_ki", 100.0, &t.speed_pid.ki); !s.ok()) return s;
  if (auto s = NonNegative(c, "tracking.speed_kd", 100.0, &t.speed_pid.kd); !s.ok()) return s;
  return ValidatePlannerOptions(*p);
}

}  // namespace

absl::StatusOr<PlannerServerConfig> PlannerServerConfigFrom(const Config& c) {
  PlannerServerConfig p;
  ALTPILOT_ASSIGN_OR_RETURN(p.server.address,
                            c.GetString("server.address", absl::StrCat("127.0.0.1:", kDefaultPlannerPort)));
  ALTPILOT_ASSIGN_OR_RETURN(
      p.server.metrics_address,
      c.GetString("server.metrics_address", absl::StrCat("127.0.0.1:", kDefaultPlannerMetricsPort)));
  int64_t v = p.server.max_message_bytes;
  if (auto s = IntInRange(c, "server.max_message_bytes", 1024, 1LL << 30, &v); !s.ok()) return s;
  p.server.max_message_bytes = static_cast<int>(v);
  v = p.limits.workers;
  if (auto s = IntInRange(c, "server.workers", 1, 64, &v); !s.ok()) return s;
  p.limits.workers = static_cast<int>(v);
  ALTPILOT_ASSIGN_OR_RETURN(p.source.map_service, c.GetString("map_service", p.source.map_service));
  ALTPILOT_ASSIGN_OR_RETURN(p.source.map_path, c.GetString("map_path", p.source.map_path));
  v = p.limits.max_routes;
  if (auto s = IntInRange(c, "max_routes", 1, 100000, &v); !s.ok()) return s;
  p.limits.max_routes = static_cast<int>(v);
  v = p.limits.idle_timeout.count();
  if (auto s = IntInRange(c, "idle_timeout_s", 0, 86400 * 30, &v); !s.ok()) return s;
  p.limits.idle_timeout = std::chrono::seconds(v);
  if (auto s = ReadPlanner(c, &p.planner); !s.ok()) return s;
  return p;
}

absl::StatusOr<std::unique_ptr<PlannerServer>> PlannerServer::Start(const PlannerServerConfig& config) {
  std::unique_ptr<PlannerServer> s(new PlannerServer());
  map::client::MapSourceOptions source = config.source;
  source.mirror_landmarks = false;  // routes and trajectories need only the road map
  s->source_ = std::make_shared<map::client::MapSource>(source);
  auto service = PlannerGrpcService::Create(s->source_, config.planner, config.limits);
  if (!service.ok()) return service.status();
  s->service_ = std::move(*service);
  rpc::ServerOptions named = config.server;
  named.name = "planner service";
  named.health_names = {v1::PlannerService::service_full_name()};
  auto runner = rpc::ServerRunner::Start(named, {s->service_.get()});
  if (!runner.ok()) return runner.status();
  s->runner_ = std::move(*runner);
  return s;
}

PlannerServer::~PlannerServer() {
  if (runner_) {
    runner_->Shutdown();
    runner_->Wait();
  }
  service_.reset();
}

}  // namespace altpilot::planner::server

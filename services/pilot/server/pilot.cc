#include "services/pilot/server/pilot.h"

#include <cmath>
#include <map>
#include <random>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "common/logging.h"
#include "common/rpc/client.h"
#include "common/rpc/status.h"
#include "services/localization/server/serialization.h"
#include "services/perception/server/serialization.h"
#include "services/pilot/creep_controller.h"
#include "services/pilot/mission_machine.h"
#include "services/pilot/obstacle_memory.h"

namespace altpilot::pilot::server {
namespace {

using Clock = std::chrono::steady_clock;

// Perception's obstacle samples are asked for this far from the LiDAR (m): a parked car's side is
// seen from behind it, before the car is beside it.
constexpr float kObstacleRangeM = 12.0f;

double MsSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

v1::MissionState ToProto(MissionState s) {
  switch (s) {
    case MissionState::kIdle:
      return v1::MISSION_STATE_IDLE;
    case MissionState::kLocalizing:
      return v1::MISSION_STATE_LOCALIZING;
    case MissionState::kDriving:
      return v1::MISSION_STATE_DRIVING;
    case MissionState::kArrived:
      return v1::MISSION_STATE_ARRIVED;
    case MissionState::kFailed:
      return v1::MISSION_STATE_FAILED;
    case MissionState::kCancelled:
      return v1::MISSION_STATE_CANCELLED;
  }
  return v1::MISSION_STATE_UNSPECIFIED;
}

localization::Health FromProto(v1::LocalizationHealth h) {
  switch (h) {
    case v1::LOCALIZED:
      return localization::Health::kLocalized;
    case v1::LOST:
      return localization::Health::kLost;
    default:
      return localization::Health::kLocalizing;
  }
}

bool Finite(double v) { return std::isfinite(v); }

// a ⊕ b: the pose b (in a's frame) composed onto a; odometry increments compose this way.
v1::Pose2 Compose(const v1::Pose2& a, const v1::Pose2& b) {
  const double c = std::cos(a.theta()), s = std::sin(a.theta());
  v1::Pose2 out;
  out.set_x(a.x() + c * b.x() - s * b.y());
  out.set_y(a.y() + s * b.x() + c * b.y());
  out.set_theta(std::remainder(a.theta() + b.theta(), 2 * M_PI));
  return out;
}

// A new session for a localization service that no longer knows the mission's (it restarted):
// about the last estimate moved on by the odometry it missed, its spread widened by what dead
// reckoning over that distance may have drifted; from a global start again when the estimate was
// LOST, or not yet localized after a global start.
// `updated`: whether any update of this mission went through (else nothing was learned since the
// first start, and that start is the one to repeat).
v1::InitializeRequest Resume(const v1::InitializeRequest& first, const v1::PoseEstimate& last,
                             const v1::Pose2& missed_odometry, bool updated) {
  v1::InitializeRequest init = first;
  if (!updated) return init;
  if (last.health() == v1::LOST || (first.global() && last.health() != v1::LOCALIZED)) {
    init.set_global(true);
    return init;
  }
  v1::PoseWithCovariance* around = init.mutable_around();
  *around = last.pose();
  *around->mutable_pose() = Compose(last.pose().pose(), missed_odometry);
  const double d = std::hypot(missed_odometry.x(), missed_odometry.y());
  const double drift_m = 0.5 + 0.05 * d, drift_rad = 0.05 + 0.01 * d;
  if (around->covariance_size() != 9) {
    around->clear_covariance();
    for (int i = 0; i < 9; ++i) around->add_covariance(0.0);
  }
  around->set_covariance(0, around->covariance(0) + drift_m * drift_m);
  around->set_covariance(4, around->covariance(4) + drift_m * drift_m);
  around->set_covariance(8, around->covariance(8) + drift_rad * drift_rad);
  return init;
}

// A service's failure this tick. "did not answer" is reserved for the transport's failures (the
// link down, a deadline, the service gone); a service that answered with an error refused the
// request, which a link cannot explain.
std::string Failure(const char* service, const std::string& address, const grpc::Status& st) {
  const absl::StatusCode code = rpc::FromGrpcStatus(st).code();
  const bool no_answer = code == absl::StatusCode::kUnavailable || code == absl::StatusCode::kDeadlineExceeded ||
                         code == absl::StatusCode::kCancelled || code == absl::StatusCode::kUnknown;
  if (!no_answer) {
    return absl::StrCat(service, " at ", address, " refused the request: ", st.error_message(), " (",
                        absl::StatusCodeToString(code), ")");
  }
  return absl::StrCat(service, " at ", address, " did not answer: ", st.error_message(), " (",
                      code == absl::StatusCode::kDeadlineExceeded ? "deadline" : "error", ")");
}

// The mission's options with defaults filled in; INVALID_ARGUMENT naming the field.
absl::StatusOr<v1::MissionOptions> Normalize(const v1::MissionOptions& in, MissionConfig* mc) {
  v1::MissionOptions o = in;
  if (o.method().empty()) o.set_method("altpilot");
  if (o.dt_s() == 0) o.set_dt_s(0.1);
  if (!(o.dt_s() > 0 && o.dt_s() <= 1)) {
    return absl::InvalidArgumentError(absl::StrCat("options.dt_s ", o.dt_s(), " is not in (0, 1]"));
  }
  mc->arrival_radius_m = o.arrival_radius_m() > 0 ? o.arrival_radius_m() : mc->arrival_radius_m;
  mc->creep_speed_m_s = o.creep_speed_m_s() > 0 ? o.creep_speed_m_s() : mc->creep_speed_m_s;
  mc->max_sim_s = o.max_sim_s() > 0 ? o.max_sim_s() : mc->max_sim_s;
  mc->wait_while_localizing = o.wait_while_localizing();
  if (auto s = ValidateMissionConfig(*mc); !s.ok()) return s;
  if (!o.global_start()) {
    if (!o.has_start()) {
      return absl::InvalidArgumentError("options: give start (pose with covariance) or set global_start");
    }
    const auto& p = o.start().pose();
    if (!Finite(p.x()) || !Finite(p.y()) || !Finite(p.theta())) {
      return absl::InvalidArgumentError("options.start: the pose has NaN/Inf");
    }
  }
  return o;
}

}  // namespace

struct Pilot::Clients {
  std::unique_ptr<v1::SimService::Stub> sim;
  std::unique_ptr<v1::PerceptionService::Stub> perception;
  std::unique_ptr<v1::LocalizationService::Stub> localization;
  std::unique_ptr<v1::PlannerService::Stub> planner;
};

Pilot::Pilot(PilotConfig config, std::shared_ptr<map::client::EvidenceSpool> evidence)
    : config_(std::move(config)),
      evidence_(std::move(evidence)),
      clients_(std::make_unique<Clients>()),
      run_id_(absl::StrFormat("%06x", std::random_device{}() & 0xffffffu)) {
  clients_->sim = v1::SimService::NewStub(rpc::MakeChannel(config_.sim));
  clients_->perception = v1::PerceptionService::NewStub(rpc::MakeChannel(config_.perception));
  clients_->localization = v1::LocalizationService::NewStub(rpc::MakeChannel(config_.localization));
  clients_->planner = v1::PlannerService::NewStub(rpc::MakeChannel(config_.planner));
  absl::MutexLock lock(&mu_);
  current_.set_state(v1::MISSION_STATE_IDLE);
}

Pilot::~Pilot() {
  {
    absl::MutexLock lock(&mu_);
    shutdown_ = true;
    cancel_ = true;
  }
  if (thread_.joinable()) thread_.join();
}

absl::StatusOr<v1::MissionStatus> Pilot::Start(const v1::StartMissionRequest& req) {
  const v1::Goal& g = req.goal();
  if (g.target_case() == v1::Goal::TARGET_NOT_SET) return absl::InvalidArgumentError("goal: give xy or latlon");
  if (g.has_xy() && (!Finite(g.xy().x()) || !Finite(g.xy().y()))) {
    return absl::InvalidArgumentError("goal.xy has NaN/Inf");
  }
  if (g.has_latlon() && !(std::abs(g.latlon().lat()) <= 90 && std::abs(g.latlon().lon()) <= 180)) {
    return absl::InvalidArgumentError("goal.latlon is not a WGS84 position");
  }
  MissionConfig mc = config_.mission;
  auto options = Normalize(req.options(), &mc);
  if (!options.ok()) return options.status();
  absl::MutexLock start_lock(&start_mu_);
  {
    absl::MutexLock lock(&mu_);
    if (running_) {
      return absl::FailedPreconditionError(
          absl::StrCat("mission ", current_.mission_id(), " is running; cancel it first"));
    }
    if (shutdown_) return absl::UnavailableError("the pilot is shutting down");
  }
  if (thread_.joinable()) thread_.join();  // the previous mission's thread has finished
  absl::MutexLock lock(&mu_);
  const std::string id = absl::StrCat("mission-", run_id_, "-", next_mission_++);
  current_.Clear();
  current_.set_mission_id(id);
  current_.set_state(v1::MISSION_STATE_LOCALIZING);
  current_.set_reason("starting");
  *current_.mutable_goal() = g;
  current_.set_localized_after_m(-1);
  running_ = true;
  cancel_ = false;
  v1::StartMissionRequest normalized = req;
  *normalized.mutable_options() = *options;
  thread_ = std::thread([this, normalized, id] { Run(normalized, id); });
  return current_;
}

absl::StatusOr<v1::MissionStatus> Pilot::Cancel(const std::string& id) {
  absl::MutexLock lock(&mu_);
  if (id.empty() || id == current_.mission_id()) {
    if (running_) cancel_ = true;
    return current_;
  }
  if (finished_.count(id)) return finished_[id];
  return absl::NotFoundError(absl::StrCat("unknown mission '", id, "'"));
}

absl::StatusOr<v1::MissionStatus> Pilot::Get(const std::string& id) {
  absl::MutexLock lock(&mu_);
  if (id.empty() || id == current_.mission_id()) return current_;
  if (finished_.count(id)) return finished_[id];
  return absl::NotFoundError(absl::StrCat("unknown mission '", id, "'"));
}

absl::StatusOr<v1::MissionStatus> Pilot::Wait(std::chrono::milliseconds timeout) {
  absl::MutexLock lock(&mu_);
  const auto done = [this]() ABSL_SHARED_LOCKS_REQUIRED(mu_) { return !running_; };
  if (!mu_.AwaitWithTimeout(absl::Condition(&done), absl::FromChrono(timeout))) {
    return absl::DeadlineExceededError(absl::StrCat("mission ", current_.mission_id(), " still running after ",
                                                    timeout.count(), " ms"));
  }
  return current_;
}

int Pilot::Subscribe(Listener listener) {
  absl::MutexLock lock(&mu_);
  listener(current_);
  const int token = next_token_++;
  listeners_[token] = std::move(listener);
  return token;
}

void Pilot::Unsubscribe(int token) {
  absl::MutexLock lock(&mu_);
  listeners_.erase(token);
}

void Pilot::SetTickObserver(TickObserver observer) {
  absl::MutexLock lock(&mu_);
  tick_observer_ = std::move(observer);
}

void Pilot::Publish(const v1::MissionStatus& status) {
  absl::MutexLock lock(&mu_);
  current_ = status;
  for (auto& [token, l] : listeners_) l(status);
}

void Pilot::Run(v1::StartMissionRequest req, std::string id) {
  const v1::MissionOptions& o = req.options();
  MissionConfig mc = config_.mission;
  (void)Normalize(o, &mc);  // validated by Start
  MissionMachine machine(mc);
  machine.Start();
  v1::MissionStatus status;
  {
    absl::MutexLock lock(&mu_);
    status = current_;
  }
  status.set_collisions(0);
  const auto finish = [&](MissionState state, const std::string& reason) {
    status.set_state(ToProto(state));
    status.set_reason(reason);
    Publish(status);
  };

  // The localization session of this mission.
  v1::InitializeRequest init;
  init.set_session_id(id);
  init.mutable_config()->set_method(o.method());
  if (o.seed() != 0) init.mutable_config()->mutable_filter()->set_seed(o.seed());
  if (o.particles() != 0) init.mutable_config()->mutable_filter()->set_particles(o.particles());
  init.mutable_config()->set_audit_landmarks(evidence_ != nullptr);
  // The audit's evidence of this mission: batches numbered in order, spooled for the map service.
  uint64_t evidence_sequence = 0;
  const auto spool = [&](const v1::PoseEstimate& e) {
    if (evidence_ == nullptr || !e.has_landmark_evidence()) return;
    v1::EvidenceBatch batch = e.landmark_evidence();
    batch.set_vehicle_id(config_.vehicle_id);
    batch.set_drive_id(id);
    batch.set_sequence(++evidence_sequence);
    if (auto s = evidence_->Enqueue(batch); !s.ok()) {
      ALTPILOT_LOG(WARNING) << "pilot: audit evidence lost: " << s;
    }
  };
  if (o.global_start()) {
    init.set_global(true);
  } else {
    *init.mutable_around() = o.start();
  }
  v1::PoseEstimate estimate;
  {
    auto ctx = rpc::MakeClientContext(config_.initialize_deadline);
    const grpc::Status st = clients_->localization->Initialize(ctx.get(), init, &estimate);
    if (!st.ok()) {
      finish(MissionState::kFailed, Failure("localization", config_.localization, st));
      absl::MutexLock lock(&mu_);
      finished_[id] = current_;
      running_ = false;
      return;
    }
  }

  TickObserver observer;
  {
    absl::MutexLock lock(&mu_);
    observer = tick_observer_;
  }
  v1::InitializeRequest opened = init;  // the session's last (re)initialization, for the observer
  bool reopened = true;
  // Odometry the localization service has not received (its updates failed), sent with the next.
  v1::Pose2 missed_odometry;
  bool updated = false;  // an update of this mission went through
  v1::ControlCommand command;
  command.set_brake(1.0);
  std::string route_id, route_error;
  double remaining_m = -1;  // the planner's last remaining distance on the current route
  v1::Point2 goal_on_road;
  double distance = 0, t0 = -1;
  uint32_t collisions0 = 0;  // the vehicle's collision count when the mission started
  int vehicle_failures = 0;
  bool vehicle_gone = false;  // the mission failed because the vehicle stopped answering
  bool first_plan = true;
  bool planner_blocked = false;  // the planner's last answer was an emergency stop
  ObstacleMemory obstacles;      // what the LiDAR saw around the car, for the blind circle
  auto next_tick = Clock::now();
  while (true) {
    {
      absl::MutexLock lock(&mu_);
      if (cancel_) machine.Cancel();
    }
    if (IsTerminal(machine.state())) break;
    const auto tick_start = Clock::now();
    v1::StageLatency latency;

    // 1. The vehicle applies the last command and reports what its sensors saw.
    v1::StepRequest step;
    *step.mutable_command() = command;
    step.set_dt_s(o.dt_s());
    v1::SensorFrame frame;
    {
      auto ctx = rpc::MakeClientContext(config_.vehicle_deadline);
      const grpc::Status st = clients_->sim->Step(ctx.get(), step, &frame);
      latency.set_vehicle_ms(MsSince(tick_start));
      if (!st.ok()) {
        status.set_safe_stop(true);
        status.set_reason(Failure("vehicle", config_.sim, st));
        if (++vehicle_failures > config_.max_vehicle_failures) {
          finish(MissionState::kFailed, status.reason());
          vehicle_gone = true;
          break;
        }
        Publish(status);
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        continue;
      }
      vehicle_failures = 0;
    }
    if (t0 < 0) {
      t0 = frame.time_s();
      collisions0 = frame.collisions();
    }
    if (frame.collisions() - collisions0 > status.collisions()) {
      ALTPILOT_LOG(WARNING) << "pilot: " << id << ": collision with " << frame.collision() << " after " << distance
                            << " m (" << frame.collisions() - collisions0 << " in this mission)";
      status.set_collisions(frame.collisions() - collisions0);
    }
    distance += std::hypot(frame.odometry_delta().x(), frame.odometry_delta().y());
    if (o.report_truth()) {
      v1::Truth truth;
      auto ctx = rpc::MakeClientContext(config_.stage_deadline);
      if (clients_->sim->GetTruth(ctx.get(), v1::GetTruthRequest(), &truth).ok()) {
        status.set_has_truth(true);
        *status.mutable_truth_pose() = truth.pose_given();
        status.set_truth_distance_m(truth.distance_m());
      }
    }

    std::string failure;
    // 2. Perception, asked for what localization wants matched.
    v1::ProcessRequest preq;
    *preq.mutable_frame() = frame;
    *preq.mutable_landmarks() = estimate.landmark_queries();
    preq.set_ground_samples(estimate.ground_samples());
    preq.set_obstacle_range_m(kObstacleRangeM);
    v1::PerceptionResult perception;
    bool have_perception = false;
    {
      const auto t = Clock::now();
      auto ctx = rpc::MakeClientContext(config_.stage_deadline);
      const grpc::Status st = clients_->perception->Process(ctx.get(), preq, &perception);
      latency.set_perception_ms(MsSince(t));
      have_perception = st.ok();
      if (!st.ok()) failure = Failure("perception", config_.perception, st);
    }
    obstacles.Move(geo::Pose2(frame.odometry_delta().x(), frame.odometry_delta().y(), frame.odometry_delta().theta()));
    // The ESDF the car is driven by: the frame's, with the remembered obstacles put in (`fused`
    // when they changed it: only then is it sent to the planner in place of perception's).
    std::optional<perception::Grid> driving_grid;
    bool fused = false;
    if (have_perception) {
      std::vector<Eigen::Vector2f> seen;
      for (int i = 0; i + 1 < perception.obstacle_samples_xy_size(); i += 2) {
        seen.emplace_back(perception.obstacle_samples_xy(i), perception.obstacle_samples_xy(i + 1));
      }
      obstacles.Add(seen, frame.time_s());
      if (perception.has_esdf()) {
        auto grid = localization::server::GridFromProto(perception.esdf());
        if (grid.ok()) {
          driving_grid = obstacles.Apply(*grid);
          fused = driving_grid.has_value();
          if (!fused) driving_grid = std::move(*grid);
        }
      }
    }
    // 3. Localization: motion-only without perception's result.
    v1::UpdateRequest up;
    up.set_session_id(id);
    missed_odometry = Compose(missed_odometry, frame.odometry_delta());
    *up.mutable_odometry_delta() = missed_odometry;
    if (have_perception) *up.mutable_perception() = perception;
    up.set_time_s(frame.time_s());
    up.set_wheel_speed_m_s(frame.speed_m_s());
    bool have_estimate = false;
    {
      const auto t = Clock::now();
      // The first update after a global start scores tens of thousands of particles and builds the
      // map's road-point tiles: it gets the initialization's deadline.
      auto ctx = rpc::MakeClientContext(estimate.updates() == 0 ? config_.initialize_deadline : config_.stage_deadline);
      v1::PoseEstimate next;
      const grpc::Status st = clients_->localization->Update(ctx.get(), up, &next);
      latency.set_localization_ms(MsSince(t));
      if (st.ok()) {
        spool(next);
        estimate = std::move(next);
        have_estimate = true;
        updated = true;
      } else if (failure.empty()) {
        failure = Failure("localization", config_.localization, st);
      }
      // An update that timed out may still have been applied: its odometry is not sent again.
      if (st.ok() || st.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED) missed_odometry = v1::Pose2();
      if (st.error_code() == grpc::StatusCode::NOT_FOUND) {
        // The service restarted without the session: open it again where the car is.
        const v1::InitializeRequest again = Resume(init, estimate, missed_odometry, updated);
        auto ictx = rpc::MakeClientContext(config_.initialize_deadline);
        v1::PoseEstimate resumed;
        const grpc::Status ist = clients_->localization->Initialize(ictx.get(), again, &resumed);
        if (ist.ok()) {
          ALTPILOT_LOG(INFO) << "pilot: " << id << ": localization lost the session; resumed "
                             << (again.global() ? "from a global start" : "about the last estimate");
          estimate = std::move(resumed);
          missed_odometry = v1::Pose2();
          opened = again;
          reopened = true;
          failure = "localization restarted: resuming the session";
        } else {
          failure = Failure("localization", config_.localization, ist);
        }
      }
    }
    // 4. The mission's decision.
    TickInput in;
    in.time_s = frame.time_s() - t0;
    in.speed_m_s = frame.speed_m_s();
    in.distance_m = distance;
    in.service_failure = failure;
    in.collision = frame.collision();
    in.have_estimate = have_estimate;
    in.health = FromProto(estimate.health());
    in.estimate = {estimate.pose().pose().x(), estimate.pose().pose().y()};
    in.position_variance_m2 = estimate.position_variance_m2();
    in.have_route = !route_id.empty();
    in.remaining_m = route_id.empty() ? -1 : remaining_m;
    in.goal_on_road = {goal_on_road.x(), goal_on_road.y()};
    in.route_error = route_error;
    in.planner_blocked = planner_blocked;
    route_error.clear();  // judged once: a failed re-plan is retried when the machine asks again
    const TickDecision d = machine.Step(in);
    if (d.drop_route && !route_id.empty()) {
      v1::DropRouteRequest drop;
      drop.set_route_id(route_id);
      v1::DropRouteResponse dropped;
      auto ctx = rpc::MakeClientContext(config_.stage_deadline);
      (void)clients_->planner->DropRoute(ctx.get(), drop, &dropped);
      route_id.clear();
      remaining_m = -1;
      status.clear_route();
      planner_blocked = false;
    }
    if (status.localized_after_m() < 0 && in.health == localization::Health::kLocalized) {
      status.set_localized_after_m(distance);
    }
    std::string reason = d.reason;
    bool safe_stop = d.safe_stop;
    // 5. The route, once localized.
    if (d.plan_route) {
      v1::PlanRouteRequest rreq;
      *rreq.mutable_start() = estimate.pose().pose();
      if (req.goal().has_xy()) {
        *rreq.mutable_goal_xy() = req.goal().xy();
      } else {
        *rreq.mutable_goal_latlon() = req.goal().latlon();
      }
      v1::Route route;
      const auto t = Clock::now();
      auto ctx = rpc::MakeClientContext(config_.stage_deadline);
      const grpc::Status st = clients_->planner->PlanRoute(ctx.get(), rreq, &route);
      latency.set_planner_ms(MsSince(t));
      if (st.ok()) {
        route_id = route.route_id();
        remaining_m = -1;
        goal_on_road = route.goal_on_road();
        *status.mutable_route() = route.polyline();
        status.set_route_length_m(route.length_m());
        *status.mutable_goal_on_road() = goal_on_road;
        first_plan = true;
      } else if (st.error_code() == grpc::StatusCode::NOT_FOUND ||
                 st.error_code() == grpc::StatusCode::INVALID_ARGUMENT) {
        route_error = absl::StrCat("no route to the goal: ", st.error_message());
      } else {
        reason = Failure("planner", config_.planner, st);
        safe_stop = true;
      }
    }
    // 6. The command.
    v1::ControlCommand next;
    next.set_brake(0.8);  // the controlled stop, unless a mode below drives
    if (d.drive == DriveMode::kFollowRoute && !route_id.empty()) {
      v1::PlanRequest plan;
      plan.set_route_id(route_id);
      *plan.mutable_pose() = estimate.pose();
      plan.set_speed_m_s(frame.speed_m_s());
      if (fused) {
        *plan.mutable_esdf() = perception::server::ToProto(*driving_grid, perception::server::kEsdfQuantumM);
      } else if (have_perception) {
        *plan.mutable_esdf() = perception.esdf();
      }
      plan.set_dt_s(first_plan ? 0.0 : o.dt_s());
      plan.set_max_speed_m_s(d.max_speed_m_s);
      v1::PlanResponse planned;
      const auto t = Clock::now();
      auto ctx = rpc::MakeClientContext(config_.stage_deadline);
      const grpc::Status st = clients_->planner->Plan(ctx.get(), plan, &planned);
      latency.set_planner_ms(latency.planner_ms() + MsSince(t));
      planner_blocked = st.ok() && planned.emergency_stop();
      if (st.ok()) {
        next = planned.command();
        *status.mutable_waypoints() = planned.waypoints();
        status.set_remaining_m(planned.remaining_m());
        remaining_m = planned.remaining_m();
        first_plan = false;
        if (planned.fallback()) {
          reason = reason.empty() ? "no Frenet trajectory: creeping along the route centerline"
                                  : reason + "; no Frenet trajectory: creeping along the route centerline";
        }
        if (planned.emergency_stop()) {
          reason = "no feasible trajectory (rejected:";
          // In the order of the reasons' names: a protobuf map's order varies from message to
          // message, and a reason that changes every tick is printed every tick.
          const std::map<std::string, uint32_t> rejections(planned.rejections().begin(), planned.rejections().end());
          for (const auto& [why, n] : rejections) absl::StrAppend(&reason, " ", why, " ", n);
          absl::StrAppend(&reason, "): braking");
        }
      } else if (st.error_code() == grpc::StatusCode::NOT_FOUND) {
        // The planner restarted without the route: the machine plans it again next tick.
        reason = "the planner lost the route: stopping to re-plan";
        safe_stop = true;
        route_id.clear();
        remaining_m = -1;
        status.clear_route();
      } else {
        reason = Failure("planner", config_.planner, st);
        safe_stop = true;
      }
    } else if (d.drive == DriveMode::kCreep && have_perception) {
      // Only the ESDF is needed here (the matches went to localization).
      CreepOptions co;
      co.speed_m_s = mc.creep_speed_m_s;
      const planner::Command c = CreepCommand(driving_grid ? &*driving_grid : nullptr, frame.speed_m_s(), co);
      next.set_steer(c.steer);
      next.set_throttle(c.throttle);
      next.set_brake(c.brake);
    }
    command = next;

    // 7. Status.
    latency.set_tick_ms(MsSince(tick_start));
    status.set_state(ToProto(d.state));
    status.set_reason(reason);
    status.set_safe_stop(safe_stop);
    status.set_tick(status.tick() + 1);
    status.set_time_s(frame.time_s());
    *status.mutable_estimate() = estimate;
    *status.mutable_command() = command;
    status.set_speed_m_s(frame.speed_m_s());
    *status.mutable_latency() = latency;
    status.set_distance_m(distance);
    Publish(status);
    if (observer) {
      TickRecord r;
      r.initialize = reopened ? &opened : nullptr;
      r.frame = &frame;
      r.perception = have_perception ? &perception : nullptr;
      r.update = &up;
      r.estimate = &estimate;
      r.status = &status;
      observer(r);
      reopened = false;
    }
    if (o.realtime()) {
      next_tick += std::chrono::microseconds(static_cast<int64_t>(o.dt_s() * 1e6));
      std::this_thread::sleep_until(next_tick);
    }
  }
  // Terminal: release the session and the route.
  if (!vehicle_gone && machine.state() == MissionState::kCancelled) finish(MissionState::kCancelled, "cancelled");
  if (evidence_ != nullptr && updated) {
    // The passes still open are evidence too.
    v1::UpdateRequest last;
    last.set_session_id(id);
    last.set_time_s(estimate.time_s());
    last.mutable_odometry_delta();
    last.set_flush_evidence(true);
    v1::PoseEstimate flushed;
    auto ctx = rpc::MakeClientContext(config_.stage_deadline);
    if (clients_->localization->Update(ctx.get(), last, &flushed).ok()) spool(flushed);
  }
  {
    v1::CloseSessionRequest close;
    close.set_session_id(id);
    v1::CloseSessionResponse closed;
    auto ctx = rpc::MakeClientContext(config_.stage_deadline);
    (void)clients_->localization->CloseSession(ctx.get(), close, &closed);
  }
  if (!route_id.empty()) {
    v1::DropRouteRequest drop;
    drop.set_route_id(route_id);
    v1::DropRouteResponse dropped;
    auto ctx = rpc::MakeClientContext(config_.stage_deadline);
    (void)clients_->planner->DropRoute(ctx.get(), drop, &dropped);
  }
  ALTPILOT_LOG(INFO) << "pilot: " << id << " ended " << v1::MissionState_Name(status.state()) << ": "
                     << status.reason();
  absl::MutexLock lock(&mu_);
  finished_[id] = current_;
  running_ = false;
}

}  // namespace altpilot::pilot::server

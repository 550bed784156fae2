#include "clients/eval/open_loop_run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <Eigen/Core>

#include "absl/strings/str_cat.h"
#include "clients/eval/metrics.h"
#include "clients/eval/tick_sample.h"
#include "common/geo/se2.h"

namespace altpilot::eval {

std::string GivenLandmarkId(int index) { return absl::StrCat("lm-", index); }

namespace {

v1::ResetRequest MakeReset(const RunSpec& spec, const Scenario& scenario, const std::string& work_dir) {
  v1::ResetRequest r;
  r.set_map_path(spec.map_path);
  r.mutable_start_pose()->set_x(scenario.start.x());
  r.mutable_start_pose()->set_y(scenario.start.y());
  r.mutable_start_pose()->set_theta(scenario.start.theta());
  r.set_seed(spec.seed);
  auto* c = r.mutable_corruption();
  c->set_scale_pct(spec.condition.noise_pct);
  c->set_landmark_noise_sigma_m(spec.condition.landmark_noise_m);
  c->set_false_negative_pct(spec.condition.fn_pct);
  c->set_false_positive_pct(spec.condition.fp_pct);
  c->set_warp_m(spec.condition.warp_m);
  r.set_given_map_dir(work_dir);
  if (spec.drive_seed) r.set_drive_seed(*spec.drive_seed);
  return r;
}

v1::InitializeRequest MakeInitialize(const RunSpec& spec, const v1::ResetResponse& world, int particles,
                                     const RunExtras& extras) {
  v1::InitializeRequest req;
  auto* config = req.mutable_config();
  config->set_method(spec.method);
  config->mutable_filter()->set_seed(spec.seed);
  if (particles > 0) config->mutable_filter()->set_particles(static_cast<uint32_t>(particles));
  config->set_use_given_landmarks(true);
  config->set_audit_landmarks(extras.audit);
  if (extras.landmarks != nullptr) {
    for (const v1::SessionLandmark& l : *extras.landmarks) *config->add_landmarks() = l;
  } else {
    for (int i = 0; i < world.given_landmarks_size(); ++i) {
      auto* l = config->add_landmarks();
      l->set_id(GivenLandmarkId(i));
      *l->mutable_position_map() = world.given_landmarks(i).position();
      l->set_tag(world.given_landmarks(i).tag());
    }
  }
  if (spec.mode == kModeGlobal) {
    req.set_global(true);
  } else {
    // The true start on the given map (through the scale and warp that move the truth), with a
    // small covariance (a known start).
    auto* a = req.mutable_around();
    *a->mutable_pose() = world.start_pose_given();
    for (double v : {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.01}) a->add_covariance(v);
  }
  return req;
}

// ALTPILOT_MATCH_TRACE=1: per confident match (cosine ≥ 0.35), where perception put the point
// against the nearest world object of the query's tag within 8 m of it, seen from the truth: the
// object's range, the point's range and bearing error (for measuring perception's range bias).
void TraceMatches(const RunSpec& spec, const v1::ResetResponse& world, const v1::ProcessRequest& perceive,
                  const v1::PerceptionResult& perception, const v1::Pose2& truth) {
  const geo::Pose2 g(truth.x(), truth.y(), truth.theta());
  for (const v1::LandmarkMatch& m : perception.matches()) {
    if (!m.found() || m.cosine() < 0.35) continue;
    std::string tag;
    for (const v1::LandmarkQuery& q : perceive.landmarks()) {
      if (q.id() == m.id()) tag = q.tag();
    }
    const Eigen::Vector2d local(m.position().x(), m.position().y());
    const Eigen::Vector2d at = g * local;
    double best = 8.0;
    Eigen::Vector2d object;
    for (const v1::WorldLandmark& w : world.world_landmarks()) {
      const Eigen::Vector2d o(w.position().x(), w.position().y());
      if (w.tag() == tag && (o - at).norm() < best) best = (o - at).norm(), object = o;
    }
    if (best >= 8.0) {
      std::fprintf(stderr, "match %s s=%d tag=%s cos=%.3f range=%.2f none\n", spec.map.c_str(), spec.scenario,
                   tag.c_str(), m.cosine(), local.norm());
      continue;
    }
    const Eigen::Vector2d to = g.inverse() * object;
    std::fprintf(stderr, "match %s s=%d tag=%s cos=%.3f range=%.2f z=%.2f true_range=%.2f dr=%.2f dbearing=%.4f\n",
                 spec.map.c_str(), spec.scenario, tag.c_str(), m.cosine(), local.norm(), m.position().z(), to.norm(),
                 local.norm() - to.norm(), std::remainder(std::atan2(local.y(), local.x()) - std::atan2(to.y(), to.x()),
                                                          2 * M_PI));
  }
}

}  // namespace

absl::StatusOr<RunRecord> RunOpenLoop(const RunSpec& spec, const Scenario& scenario, RunBackend& backend,
                                      const std::string& work_dir, const OpenLoopOptions& options,
                                      const RunExtras& extras) {
  if (spec.mode != kModeOpenLoop && spec.mode != kModeGlobal) {
    return absl::InvalidArgumentError(absl::StrCat("mode '", spec.mode, "' is not an open-loop mode"));
  }
  if (!(options.dt_s > 0 && options.dt_s <= 1)) return absl::InvalidArgumentError("dt_s must be in (0, 1]");
  const auto wall0 = std::chrono::steady_clock::now();
  RunRecord record;
  record.spec = spec;
  record.goal_category = scenario.goal_category;
  record.route_length_m = scenario.route_length_m;

  v1::ResetResponse world;
  if (auto s = backend.Reset(MakeReset(spec, scenario, work_dir), &world); !s.ok()) return s;
  if (auto s = backend.LoadMap(world.given_osm_path()); !s.ok()) return s;
  RunMetrics metrics(ScoringLandmarks(world));

  v1::PoseEstimate estimate;
  if (extras.world != nullptr) *extras.world = world;
  if (auto s = backend.Initialize(MakeInitialize(spec, world, options.particles, extras), &estimate); !s.ok()) {
    return s;
  }
  const auto collect = [&] {
    if (extras.evidence != nullptr && estimate.has_landmark_evidence()) {
      extras.evidence->push_back(estimate.landmark_evidence());
    }
  };
  v1::Truth truth;
  if (auto s = backend.GetTruth(&truth); !s.ok()) return s;

  // ALTPILOT_EVAL_TRACE=1: one stderr line per tick (error against the truth, spread, odometry scale,
  // health, the posterior mass near the truth, and where the truth itself ranks under the model:
  // truth_pct, the share of particles it outscores, and truth_gap, how far the best particle
  // outscores it, in process only), for reading why a run failed.
  const bool trace = std::getenv("ALTPILOT_EVAL_TRACE") != nullptr;
  const bool match_trace = std::getenv("ALTPILOT_MATCH_TRACE") != nullptr;
  RouteFollower follower(scenario.route, options.follower);
  const int max_ticks =
      options.max_ticks > 0
          ? options.max_ticks
          : static_cast<int>(scenario.route_length_m / options.follower.min_speed_m_s / options.dt_s) + 200;
  for (int tick = 0; tick < max_ticks; ++tick) {
    const auto& tp = truth.pose();
    const DriveCommand c = follower.Command(geo::Pose2(tp.x(), tp.y(), tp.theta()), truth.speed_m_s());
    if (follower.done() && truth.speed_m_s() < 0.05) break;
    v1::StepRequest step;
    step.mutable_command()->set_steer(c.steer);
    step.mutable_command()->set_throttle(c.throttle);
    step.mutable_command()->set_brake(c.brake);
    step.set_dt_s(options.dt_s);
    v1::ProcessRequest perceive;
    if (auto s = backend.Step(step, perceive.mutable_frame()); !s.ok()) return s;
    *perceive.mutable_landmarks() = estimate.landmark_queries();
    perceive.set_ground_samples(estimate.ground_samples());
    v1::UpdateRequest update;
    if (auto s = backend.Process(perceive, update.mutable_perception()); !s.ok()) return s;
    update.set_session_id(estimate.session_id());
    *update.mutable_odometry_delta() = perceive.frame().odometry_delta();
    update.set_time_s(perceive.frame().time_s());
    update.set_wheel_speed_m_s(perceive.frame().speed_m_s());
    if (trace) {
      // Where the truth stands under the model in this update (in process only): the truth after
      // this step, on the car's map.
      v1::Truth now;
      if (auto s = backend.GetTruth(&now); !s.ok()) return s;
      (void)backend.SetTruthProbe(now.pose_given());
    }
    if (auto s = backend.Update(update, &estimate); !s.ok()) return s;
    collect();
    if (auto s = backend.GetTruth(&truth); !s.ok()) return s;
    metrics.Add(MakeTickSample(estimate, truth.pose_given(), truth.distance_m()));
    if (trace) {
      const auto& g = truth.pose_given();
      // The posterior mass near the truth (within 5 m and 0.5 rad), from the displayed subsample.
      int near = 0;
      for (const auto& p : estimate.particles()) {
        near += std::hypot(p.x() - g.x(), p.y() - g.y()) < 5.0 &&
                std::abs(std::remainder(p.theta() - g.theta(), 2 * M_PI)) < 0.5;
      }
      const double near_share =
          estimate.particles().empty() ? 0.0 : static_cast<double>(near) / estimate.particles().size();
      const std::optional<TruthScore> ts = backend.TruthScoreOfLastUpdate();
      // The error and the estimate's standard deviation along the truth's heading and across it.
      const Eigen::Vector2d e(estimate.pose().pose().x() - g.x(), estimate.pose().pose().y() - g.y());
      const Eigen::Vector2d along(std::cos(g.theta()), std::sin(g.theta())), across(-along.y(), along.x());
      Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
      if (estimate.pose().covariance_size() == 9) {
        const auto& pc = estimate.pose().covariance();
        cov << pc[0], pc[1], pc[3], pc[4];
      }
      std::fprintf(stderr,
                   "trace %s %s s=%d d=%.1f err=%.2f var=%.2f scale=%.3f health=%s rec=%d near=%.3f n=%u "
                   "truth_pct=%.3f truth_gap=%.2f e_along=%.2f e_cross=%.2f sd_along=%.2f sd_cross=%.2f\n",
                   spec.method.c_str(), spec.map.c_str(), spec.scenario, truth.distance_m(), e.norm(),
                   estimate.position_variance_m2(), estimate.odometry_scale(),
                   v1::LocalizationHealth_Name(estimate.health()).c_str(), estimate.recovering() ? 1 : 0, near_share,
                   estimate.particle_count(), ts ? ts->percentile : std::nan(""), ts ? ts->gap : std::nan(""),
                   e.dot(along), e.dot(across), std::sqrt(std::max(0.0, along.dot(cov * along))),
                   std::sqrt(std::max(0.0, across.dot(cov * across))));
    }
    if (match_trace) TraceMatches(spec, world, perceive, update.perception(), truth.pose_given());
  }
  if (extras.audit) {
    // The drive is over: its open passes are evidence too.
    v1::UpdateRequest last;
    last.set_session_id(estimate.session_id());
    last.set_time_s(truth.time_s());
    last.set_flush_evidence(true);
    last.mutable_odometry_delta();
    if (auto s = backend.Update(last, &estimate); !s.ok()) return s;
    collect();
  }
  metrics.Fill(spec.mode == kModeGlobal, &record);
  record.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return record;
}

}  // namespace altpilot::eval

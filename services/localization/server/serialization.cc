#include "services/localization/server/serialization.h"

#include <cmath>
#include <initializer_list>
#include <tuple>

#include "absl/strings/str_cat.h"
#include "common/grid/grid_codec.h"

namespace altpilot::localization::server {
namespace {

absl::Status SamplesFromProto(const google::protobuf::RepeatedField<float>& xy, const char* field,
                              std::vector<Eigen::Vector2f>* out) {
  if (xy.size() % 2 != 0) {
    return absl::InvalidArgumentError(absl::StrCat(field, " has ", xy.size(), " values; it holds x, y pairs"));
  }
  out->reserve(xy.size() / 2);
  for (int i = 0; i + 1 < xy.size(); i += 2) out->emplace_back(xy[i], xy[i + 1]);
  return absl::OkStatus();
}

// Reads an optional field into `*target`, checked by `ok` (message names the field).
template <typename T, typename U, typename Ok>
absl::Status Set(bool has, T value, const char* field, const char* range, Ok ok, U* target) {
  if (!has) return absl::OkStatus();
  if (!ok(value)) return absl::InvalidArgumentError(absl::StrCat(field, " = ", value, " is out of range: ", range));
  *target = static_cast<U>(value);
  return absl::OkStatus();
}

constexpr auto kAny = [](double) { return true; };
constexpr auto kNonNegative = [](double v) { return std::isfinite(v) && v >= 0; };
constexpr auto kPositive = [](double v) { return std::isfinite(v) && v > 0; };
constexpr auto kFraction = [](double v) { return std::isfinite(v) && v >= 0 && v <= 1; };

}  // namespace

absl::StatusOr<perception::Grid> GridFromProto(const v1::Grid2& g) {
  if (g.origin().theta() != 0.0) {
    return absl::InvalidArgumentError("perception.esdf: a rotated grid origin is not supported (theta must be 0)");
  }
  auto cells = grid::Cells(g, 1u << 24, "perception.esdf");
  if (!cells.ok()) return cells.status();
  perception::Grid grid;
  grid.x_min = g.origin().x();
  grid.y_min = g.origin().y();
  grid.resolution_m = g.resolution_m();
  // Grid2 rows run along y and columns along x; Grid's rows run along x: transpose.
  grid.rows = static_cast<int>(g.cols());
  grid.cols = static_cast<int>(g.rows());
  grid.data.resize(cells->size());
  for (int r2 = 0; r2 < static_cast<int>(g.rows()); ++r2) {
    for (int c2 = 0; c2 < static_cast<int>(g.cols()); ++c2) {
      grid.at(c2, r2) = (*cells)[static_cast<size_t>(r2) * g.cols() + c2];
    }
  }
  return grid;
}

absl::StatusOr<FrameObservation> FromProto(const v1::PerceptionResult& r) {
  FrameObservation f;
  f.matches.reserve(r.matches_size());
  for (const auto& m : r.matches()) {
    FrameMatch fm;
    fm.id = m.id();
    fm.similarity = m.similarity();
    fm.position = Eigen::Vector2f(static_cast<float>(m.position().x()), static_cast<float>(m.position().y()));
    fm.found = m.found();
    f.matches.push_back(std::move(fm));
  }
  if (r.has_esdf()) {
    auto grid = GridFromProto(r.esdf());
    if (!grid.ok()) return grid.status();
    f.esdf = std::move(*grid);
  }
  if (auto s = SamplesFromProto(r.road_samples_xy(), "perception.road_samples_xy", &f.road_samples); !s.ok()) return s;
  if (auto s = SamplesFromProto(r.offroad_samples_xy(), "perception.offroad_samples_xy", &f.offroad_samples); !s.ok()) {
    return s;
  }
  return f;
}

absl::StatusOr<LocalizerOptions> FromProto(const v1::SessionConfig& c, const LocalizerOptions& defaults) {
  LocalizerOptions o = defaults;
  if (!c.method().empty()) o.method = c.method();
  const v1::FilterSettings& f = c.filter();
  FilterOptions& fo = o.filter;
  const auto count = [](double v) { return v >= 1 && v <= 1e6; };
  absl::Status s;
  const auto chain = [&s](absl::Status next) {
    if (s.ok()) s = std::move(next);
  };
  chain(Set(f.has_particles(), f.particles(), "filter.particles", "[1, 1000000]", count, &fo.particles));
  chain(Set(f.has_resample_ess_fraction(), f.resample_ess_fraction(), "filter.resample_ess_fraction", "[0, 1]",
            kFraction, &fo.resample_ess_fraction));
  if (f.has_kld_sampling()) fo.kld_sampling = f.kld_sampling();
  chain(Set(f.has_kld_min(), f.kld_min(), "filter.kld_min", "[1, 1000000]", count, &fo.kld_min));
  chain(Set(f.has_kld_max(), f.kld_max(), "filter.kld_max", "[1, 1000000]", count, &fo.kld_max));
  chain(Set(f.has_localized_variance_m2(), f.localized_variance_m2(), "filter.localized_variance_m2", "> 0", kPositive,
            &fo.localized_variance_m2));
  chain(Set(f.has_localized_heading_sd_rad(), f.localized_heading_sd_rad(), "filter.localized_heading_sd_rad", "> 0",
            kPositive, &fo.localized_heading_sd_rad));
  chain(Set(f.has_lost_after_updates(), f.lost_after_updates(), "filter.lost_after_updates", "[1, 1000000]", count,
            &fo.lost_after_updates));
  chain(Set(f.has_lost_likelihood_threshold(), f.lost_likelihood_threshold(), "filter.lost_likelihood_threshold",
            "(0, 1]", kFraction, &fo.lost_likelihood_threshold));
  chain(Set(f.has_recovery_fraction(), f.recovery_fraction(), "filter.recovery_fraction", "[0, 1]", kFraction,
            &fo.recovery_fraction));
  chain(Set(
      f.has_display_subsample(), f.display_subsample(), "filter.display_subsample", "[0, 100000]",
      [](double v) { return v <= 1e5; }, &fo.display_subsample));
  if (f.has_seed()) fo.seed = f.seed();
  chain(Set(
      f.has_global_particles(), f.global_particles(), "filter.global_particles", "[0, 1000000]",
      [](double v) { return v <= 1e6; }, &fo.global_particles));
  if (f.has_adaptive_global_count()) fo.adaptive_global_count = f.adaptive_global_count();
  if (f.has_scale_after_confirmation()) fo.scale_after_confirmation = f.scale_after_confirmation();
  if (f.has_object_evidence()) fo.object_evidence = f.object_evidence();
  chain(Set(f.has_object_correlation(), f.object_correlation(), "filter.object_correlation", "[0, 1]", kFraction,
            &fo.object_correlation));
  MotionOptions& m = fo.motion;
  chain(Set(f.has_motion_alpha1(), f.motion_alpha1(), "filter.motion_alpha1", ">= 0", kNonNegative, &m.alpha1));
  chain(Set(f.has_motion_alpha2(), f.motion_alpha2(), "filter.motion_alpha2", ">= 0", kNonNegative, &m.alpha2));
  chain(Set(f.has_motion_alpha3(), f.motion_alpha3(), "filter.motion_alpha3", ">= 0", kNonNegative, &m.alpha3));
  chain(Set(f.has_motion_alpha4(), f.motion_alpha4(), "filter.motion_alpha4", ">= 0", kNonNegative, &m.alpha4));
  chain(Set(f.has_motion_translation_floor_m(), f.motion_translation_floor_m(), "filter.motion_translation_floor_m",
            ">= 0", kNonNegative, &m.translation_floor_m));
  chain(Set(f.has_motion_rotation_floor_rad(), f.motion_rotation_floor_rad(), "filter.motion_rotation_floor_rad",
            ">= 0", kNonNegative, &m.rotation_floor_rad));
  chain(Set(
      f.has_motion_scale_sd(), f.motion_scale_sd(), "filter.motion_scale_sd", "[0, 0.3]",
      [](double v) { return v >= 0 && v <= 0.3; }, &m.scale_sd));
  chain(Set(f.has_motion_scale_walk_sd(), f.motion_scale_walk_sd(), "filter.motion_scale_walk_sd", ">= 0",
            kNonNegative, &m.scale_walk_sd));

  const v1::ObservationSettings& b = c.observation();
  ObservationOptions& oo = o.observation;
  chain(Set(b.has_alpha(), b.alpha(), "observation.alpha", "finite", kAny, &oo.alpha));
  chain(Set(b.has_beta(), b.beta(), "observation.beta", "finite", kAny, &oo.beta));
  chain(Set(b.has_epsilon(), b.epsilon(), "observation.epsilon", "finite", kAny, &oo.epsilon));
  chain(Set(b.has_lambda(), b.lambda(), "observation.lambda", "finite", kAny, &oo.lambda));
  chain(Set(
      b.has_road_points_v(), b.road_points_v(), "observation.road_points_v", "[1, 1024]",
      [](double v) { return v >= 1 && v <= 1024; }, &oo.road_points_v));
  chain(Set(b.has_temperature(), b.temperature(), "observation.temperature", "finite", kAny, &oo.temperature));
  chain(Set(b.has_maplite_sigma_m(), b.maplite_sigma_m(), "observation.maplite_sigma_m", "finite", kAny,
            &oo.maplite_sigma_m));
  chain(Set(b.has_maplite_outlier(), b.maplite_outlier(), "observation.maplite_outlier", "finite", kAny,
            &oo.maplite_outlier));
  chain(Set(b.has_maplite_effective_points(), b.maplite_effective_points(), "observation.maplite_effective_points",
            "finite", kAny, &oo.maplite_effective_points));

  if (b.has_mixture_landmarks()) oo.mixture_landmarks = b.mixture_landmarks();
  if (b.has_scale_free_visibility()) oo.scale_free_visibility = b.scale_free_visibility();
  if (b.has_shared_sensor_scale()) oo.shared_sensor_scale = b.shared_sensor_scale();
  if (b.has_esdf_likelihood()) oo.esdf_likelihood = b.esdf_likelihood();
  for (const auto& [has, value, name, field] : std::initializer_list<std::tuple<bool, double, const char*, double*>>{
           {b.has_esdf_clamp_m(), b.esdf_clamp_m(), "observation.esdf_clamp_m", &oo.esdf_clamp_m},
           {b.has_esdf_road_cap_m(), b.esdf_road_cap_m(), "observation.esdf_road_cap_m", &oo.esdf_road_cap_m},
           {b.has_esdf_outlier(), b.esdf_outlier(), "observation.esdf_outlier", &oo.esdf_outlier},
           {b.has_esdf_effective_points(), b.esdf_effective_points(), "observation.esdf_effective_points",
            &oo.esdf_effective_points},
           {b.has_road_edge_weight(), b.road_edge_weight(), "observation.road_edge_weight", &oo.road_edge_weight},
           {b.has_road_edge_tolerance_m(), b.road_edge_tolerance_m(), "observation.road_edge_tolerance_m",
            &oo.road_edge_tolerance_m},
           {b.has_match_max_probability(), b.match_max_probability(), "observation.match_max_probability",
            &oo.match_max_probability},
           {b.has_match_logit_center(), b.match_logit_center(), "observation.match_logit_center",
            &oo.match_logit_center},
           {b.has_match_logit_slope(), b.match_logit_slope(), "observation.match_logit_slope", &oo.match_logit_slope},
           {b.has_landmark_sigma_m(), b.landmark_sigma_m(), "observation.landmark_sigma_m", &oo.landmark_sigma_m},
           {b.has_landmark_sigma_per_m(), b.landmark_sigma_per_m(), "observation.landmark_sigma_per_m",
            &oo.landmark_sigma_per_m},
           {b.has_evidence_length_m(), b.evidence_length_m(), "observation.evidence_length_m", &oo.evidence_length_m},
           {b.has_agreement_min_similarity(), b.agreement_min_similarity(), "observation.agreement_min_similarity",
            &oo.agreement_min_similarity},
           {b.has_miss_penalty(), b.miss_penalty(), "observation.miss_penalty", &oo.miss_penalty},
           {f.has_innovation_precision(), f.innovation_precision(), "filter.innovation_precision",
            &fo.innovation_precision},
           {f.has_innovation_chance(), f.innovation_chance(), "filter.innovation_chance", &fo.innovation_chance},
           {f.has_lost_log_odds(), f.lost_log_odds(), "filter.lost_log_odds", &fo.lost_log_odds},
           {f.has_innovation_memory_m(), f.innovation_memory_m(), "filter.innovation_memory_m",
            &fo.innovation_memory_m},
           {f.has_recovery_global_after_m(), f.recovery_global_after_m(), "filter.recovery_global_after_m",
            &fo.recovery_global_after_m},
           {f.has_recovery_local_sd_m(), f.recovery_local_sd_m(), "filter.recovery_local_sd_m",
            &fo.recovery_local_sd_m},
           {f.has_recovery_local_growth(), f.recovery_local_growth(), "filter.recovery_local_growth",
            &fo.recovery_local_growth},
           {f.has_global_particles_per_m(), f.global_particles_per_m(), "filter.global_particles_per_m",
            &fo.global_particles_per_m},
           {f.has_confirm_tight_m(), f.confirm_tight_m(), "filter.confirm_tight_m", &fo.confirm_tight_m},
           {f.has_confirm_mode_mass(), f.confirm_mode_mass(), "filter.confirm_mode_mass", &fo.confirm_mode_mass},
       }) {
    // Ranges are checked by ValidateLocalizerOptions below, which names the field.
    chain(Set(has, value, name, "finite", [](double x) { return std::isfinite(x); }, field));
  }
  if (f.has_sequential_innovation()) fo.sequential_innovation = f.sequential_innovation();

  const v1::CameraViewSettings& v = c.camera();
  CameraView& cv = o.camera;
  if (v.has_x_m()) cv.position.x() = v.x_m();
  if (v.has_y_m()) cv.position.y() = v.y_m();
  if (v.has_yaw_rad()) cv.yaw = v.yaw_rad();
  if (v.has_horizontal_fov_rad()) cv.horizontal_fov_rad = v.horizontal_fov_rad();
  if (v.has_max_range_m()) cv.max_range_m = v.max_range_m();
  chain(Set(
      c.has_max_landmark_queries(), c.max_landmark_queries(), "max_landmark_queries", "[0, 1000]",
      [](double q) { return q <= 1000; }, &o.max_landmark_queries));
  if (!s.ok()) return s;
  o.audit = c.audit_landmarks();
  if (auto st = ValidateLocalizerOptions(o); !st.ok()) return st;
  return o;
}

absl::StatusOr<Eigen::Matrix3d> CovarianceFromProto(const v1::PoseWithCovariance& pose) {
  if (pose.covariance_size() != 9) {
    return absl::InvalidArgumentError(
        absl::StrCat("around.covariance has ", pose.covariance_size(), " values; give 9 (row-major 3×3)"));
  }
  Eigen::Matrix3d c;
  for (int i = 0; i < 9; ++i) c(i / 3, i % 3) = pose.covariance(i);
  return c;
}

absl::StatusOr<LandmarkEntry> FromProto(const v1::SessionLandmark& l) {
  LandmarkEntry e;
  e.id = l.id();
  e.position = {l.position_map().x(), l.position_map().y()};
  e.tag = l.tag();
  e.feature.assign(l.feature().begin(), l.feature().end());
  if (e.tag.empty() && e.feature.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("landmark '", e.id, "' has neither a tag nor a feature"));
  }
  return e;
}

v1::LocalizationHealth ToProto(Health h) {
  switch (h) {
    case Health::kLocalizing:
      return v1::LOCALIZING;
    case Health::kLocalized:
      return v1::LOCALIZED;
    case Health::kLost:
      return v1::LOST;
  }
  return v1::LOCALIZATION_HEALTH_UNSPECIFIED;
}

v1::PoseEstimate ToProto(const Localizer& loc, const std::string& session_id, double time_s) {
  const Estimate e = loc.estimate();
  v1::PoseEstimate out;
  out.set_session_id(session_id);
  out.set_time_s(time_s);
  out.set_updates(e.updates);
  out.set_method(loc.options().method);
  auto* pose = out.mutable_pose();
  pose->mutable_pose()->set_x(e.mean.x());
  pose->mutable_pose()->set_y(e.mean.y());
  pose->mutable_pose()->set_theta(e.mean.theta());
  for (int i = 0; i < 9; ++i) pose->add_covariance(e.covariance(i / 3, i % 3));
  out.set_position_variance_m2(e.position_variance_m2);
  out.set_heading_sd_rad(e.heading_sd_rad);
  out.set_odometry_scale(e.odometry_scale);
  out.mutable_median_position()->set_x(e.median_position.x());
  out.mutable_median_position()->set_y(e.median_position.y());
  out.set_ess(e.ess);
  out.set_particle_count(static_cast<uint32_t>(e.particle_count));
  out.set_health(ToProto(e.health));
  out.set_recovering(e.recovering);
  out.set_motion_only(e.motion_only);
  for (const Particle& p : e.subsample) {
    auto* w = out.add_particles();
    w->set_x(p.x);
    w->set_y(p.y);
    w->set_theta(p.theta);
    w->set_weight(p.weight);
  }
  for (const LandmarkQueryItem& q : loc.LandmarkQueries()) {
    auto* lq = out.add_landmark_queries();
    lq->set_id(q.id);
    lq->set_tag(q.tag);
    for (float v : q.feature) lq->add_feature(v);
  }
  out.set_standing(loc.standing());
  out.set_ground_samples(static_cast<uint32_t>(loc.wanted_ground_samples()));
  out.set_unknown_matches(static_cast<uint32_t>(loc.unknown_matches()));
  out.set_landmarks(static_cast<uint32_t>(loc.landmark_count()));
  return out;
}

}  // namespace altpilot::localization::server

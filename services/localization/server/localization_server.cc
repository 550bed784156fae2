#include "services/localization/server/localization_server.h"

#include <initializer_list>
#include <utility>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"

namespace altpilot::localization::server {
namespace {

absl::Status InRange(const char* key, int64_t v, int64_t lo, int64_t hi) {
  if (v < lo || v > hi)
    return absl::InvalidArgumentError(absl::StrCat(key, " = ", v, " must be in [", lo, ", ", hi, "]"));
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<LocalizationServerConfig> LocalizationServerConfigFrom(const Config& c) {
  LocalizationServerConfig p;
  ALTPILOT_ASSIGN_OR_RETURN(p.server.address,
                            c.GetString("server.address", absl::StrCat("127.0.0.1:", kDefaultLocalizationPort)));
  ALTPILOT_ASSIGN_OR_RETURN(
      p.server.metrics_address,
      c.GetString("server.metrics_address", absl::StrCat("127.0.0.1:", kDefaultLocalizationMetricsPort)));
  int64_t v = 0;
  ALTPILOT_ASSIGN_OR_RETURN(v, c.GetInt("server.max_message_bytes", p.server.max_message_bytes));
  if (auto s = InRange("server.max_message_bytes", v, 1024, 1LL << 30); !s.ok()) return s;
  p.server.max_message_bytes = static_cast<int>(v);
  ALTPILOT_ASSIGN_OR_RETURN(v, c.GetInt("server.workers", p.limits.workers));
  if (auto s = InRange("server.workers", v, 1, 64); !s.ok()) return s;
  p.limits.workers = static_cast<int>(v);
  ALTPILOT_ASSIGN_OR_RETURN(p.source.map_service, c.GetString("map_service", p.source.map_service));
  ALTPILOT_ASSIGN_OR_RETURN(p.source.map_path, c.GetString("map_path", p.source.map_path));
  ALTPILOT_ASSIGN_OR_RETURN(p.source.landmarks_cache, c.GetString("landmarks_cache", p.source.landmarks_cache));
  ALTPILOT_ASSIGN_OR_RETURN(v, c.GetInt("max_sessions", p.limits.max_sessions));
  if (auto s = InRange("max_sessions", v, 1, 100000); !s.ok()) return s;
  p.limits.max_sessions = static_cast<int>(v);
  ALTPILOT_ASSIGN_OR_RETURN(v, c.GetInt("idle_timeout_s", p.limits.idle_timeout.count()));
  if (auto s = InRange("idle_timeout_s", v, 1, 86400 * 30); !s.ok()) return s;
  p.limits.idle_timeout = std::chrono::seconds(v);
  ALTPILOT_ASSIGN_OR_RETURN(p.defaults.method, c.GetString("method", p.defaults.method));
  ALTPILOT_ASSIGN_OR_RETURN(v, c.GetInt("particles", p.defaults.filter.particles));
  if (auto s = InRange("particles", v, 1, 1000000); !s.ok()) return s;
  p.defaults.filter.particles = static_cast<int>(v);
  ALTPILOT_ASSIGN_OR_RETURN(v, c.GetInt("max_landmark_queries", p.defaults.max_landmark_queries));
  if (auto s = InRange("max_landmark_queries", v, 0, 1000); !s.ok()) return s;
  p.defaults.max_landmark_queries = static_cast<int>(v);
  ALTPILOT_ASSIGN_OR_RETURN(v, c.GetInt("text_encoder.dimension", p.defaults.feature_dimension));
  if (auto s = InRange("text_encoder.dimension", v, 16, 8192); !s.ok()) return s;
  p.defaults.feature_dimension = static_cast<int>(v);
  // The thresholds that read perception's match score depend on the camera's feature model
  // (docs/localization.md); ranges are checked by ValidateLocalizerOptions.
  ObservationOptions& obs = p.defaults.observation;
  ALTPILOT_ASSIGN_OR_RETURN(obs.agreement_min_similarity,
                            c.GetDouble("observation.agreement_min_similarity", obs.agreement_min_similarity));
  ALTPILOT_ASSIGN_OR_RETURN(obs.miss_penalty, c.GetDouble("observation.miss_penalty", obs.miss_penalty));
  ALTPILOT_ASSIGN_OR_RETURN(obs.maplite_effective_points,
                            c.GetDouble("observation.maplite_effective_points", obs.maplite_effective_points));
  // The filter's and the observation model's model settings (services/localization/*.h; ranges
  // are checked by ValidateLocalizerOptions below).
  FilterOptions& filter = p.defaults.filter;
  for (const auto& [key, field] : std::initializer_list<std::pair<const char*, double*>>{
           {"filter.recovery_global_after_m", &filter.recovery_global_after_m},
           {"odometry_check_ratio", &p.defaults.odometry_check_ratio},
           {"filter.motion_scale_sd", &filter.motion.scale_sd},
           {"filter.motion_scale_walk_sd", &filter.motion.scale_walk_sd},
           {"filter.recovery_local_sd_m", &filter.recovery_local_sd_m},
           {"filter.recovery_local_growth", &filter.recovery_local_growth},
           {"filter.recovery_fraction", &filter.recovery_fraction},
           {"filter.global_particles_per_m", &filter.global_particles_per_m},
           {"filter.confirm_tight_m", &filter.confirm_tight_m},
           {"filter.confirm_mode_mass", &filter.confirm_mode_mass},
           {"filter.unconfirmed_tempering", &filter.unconfirmed_tempering},
           {"filter.lost_agreement_threshold", &filter.lost_agreement_threshold},
           {"filter.unmapped_evidence_after_m", &filter.unmapped_evidence_after_m},
           {"filter.innovation_precision", &filter.innovation_precision},
           {"filter.innovation_chance", &filter.innovation_chance},
           {"filter.lost_log_odds", &filter.lost_log_odds},
           {"filter.innovation_memory_m", &filter.innovation_memory_m},
           {"filter.innovation_object_radius_m", &filter.innovation_object_radius_m},
           {"filter.object_correlation", &filter.object_correlation},
           {"observation.lambda", &obs.lambda},
           {"observation.esdf_clamp_m", &obs.esdf_clamp_m},
           {"observation.esdf_road_cap_m", &obs.esdf_road_cap_m},
           {"observation.esdf_outlier", &obs.esdf_outlier},
           {"observation.esdf_effective_points", &obs.esdf_effective_points},
           {"observation.road_edge_weight", &obs.road_edge_weight},
           {"observation.road_edge_tolerance_m", &obs.road_edge_tolerance_m},
           {"observation.match_max_probability", &obs.match_max_probability},
           {"observation.match_logit_center", &obs.match_logit_center},
           {"observation.match_logit_slope", &obs.match_logit_slope},
           {"observation.landmark_sigma_m", &obs.landmark_sigma_m},
           {"observation.landmark_sigma_per_m", &obs.landmark_sigma_per_m},
           {"observation.evidence_length_m", &obs.evidence_length_m},
           {"observation.temperature", &obs.temperature},
           {"observation.miss_range_m", &obs.miss_range_m},
           {"audit.match_min_similarity", &p.defaults.auditor.match_min_similarity},
           {"audit.detection_min_similarity", &p.defaults.auditor.detection_min_similarity},
           {"audit.gate_m", &p.defaults.auditor.gate_m},
           {"audit.expected_range_m", &p.defaults.auditor.expected_range_m},
           {"audit.frame_detection_probability", &p.defaults.auditor.frame_detection_probability},
           {"audit.max_position_variance_m2", &p.defaults.auditor.max_position_variance_m2},
       }) {
    ALTPILOT_ASSIGN_OR_RETURN(*field, c.GetDouble(key, *field));
  }
  ALTPILOT_ASSIGN_OR_RETURN(obs.esdf_likelihood, c.GetBool("observation.esdf_likelihood", obs.esdf_likelihood));
  ALTPILOT_ASSIGN_OR_RETURN(obs.mixture_landmarks, c.GetBool("observation.mixture_landmarks", obs.mixture_landmarks));
  ALTPILOT_ASSIGN_OR_RETURN(obs.scale_free_visibility,
                            c.GetBool("observation.scale_free_visibility", obs.scale_free_visibility));
  ALTPILOT_ASSIGN_OR_RETURN(obs.shared_sensor_scale,
                            c.GetBool("observation.shared_sensor_scale", obs.shared_sensor_scale));
  ALTPILOT_ASSIGN_OR_RETURN(filter.sequential_innovation,
                            c.GetBool("filter.sequential_innovation", filter.sequential_innovation));
  ALTPILOT_ASSIGN_OR_RETURN(filter.adaptive_global_count,
                            c.GetBool("filter.adaptive_global_count", filter.adaptive_global_count));
  ALTPILOT_ASSIGN_OR_RETURN(filter.scale_after_confirmation,
                            c.GetBool("filter.scale_after_confirmation", filter.scale_after_confirmation));
  ALTPILOT_ASSIGN_OR_RETURN(filter.object_evidence, c.GetBool("filter.object_evidence", filter.object_evidence));
  ALTPILOT_ASSIGN_OR_RETURN(v, c.GetInt("filter.global_particles", filter.global_particles));
  if (auto s = InRange("filter.global_particles", v, 0, 1000000); !s.ok()) return s;
  filter.global_particles = static_cast<int>(v);
  ALTPILOT_ASSIGN_OR_RETURN(p.defaults.auditor.vocabulary,
                            c.GetStringList("audit.vocabulary", p.defaults.auditor.vocabulary));
  ALTPILOT_ASSIGN_OR_RETURN(v, c.GetInt("filter.lost_after_updates", filter.lost_after_updates));
  if (auto s = InRange("filter.lost_after_updates", v, 1, 1000000); !s.ok()) return s;
  filter.lost_after_updates = static_cast<int>(v);
  if (auto s = ValidateLocalizerOptions(p.defaults); !s.ok()) return s;
  return p;
}

absl::StatusOr<std::unique_ptr<LocalizationServer>> LocalizationServer::Start(const LocalizationServerConfig& config) {
  std::unique_ptr<LocalizationServer> s(new LocalizationServer());
  s->source_ = std::make_shared<map::client::MapSource>(config.source);
  s->service_ = std::make_unique<LocalizationGrpcService>(s->source_, config.defaults, config.limits);
  rpc::ServerOptions named = config.server;
  named.name = "localization service";
  named.health_names = {v1::LocalizationService::service_full_name()};
  auto runner = rpc::ServerRunner::Start(named, {s->service_.get()});
  if (!runner.ok()) return runner.status();
  s->runner_ = std::move(*runner);
  return s;
}

LocalizationServer::~LocalizationServer() {
  if (runner_) {
    runner_->Shutdown();
    runner_->Wait();
  }
  service_.reset();
}

}  // namespace altpilot::localization::server

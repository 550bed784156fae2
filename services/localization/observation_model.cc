#include "services/localization/observation_model.h"

#include <cmath>
#include <string>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "services/localization/altpilot_model.h"
#include "services/localization/internal/model_checks.h"
#include "services/localization/maplite_model.h"

// Defaults (observation_model.h), measured on simulated drives (localizer_test): α = −0.5 makes
// d = σ(β d̃) − 0.5 ∈ [0, 0.38], so a landmark the frame does not confirm adds nothing (with α = 0
// every visible landmark adds ≥ 0.5, which favors particles that merely see many landmarks and
// locked global starts onto landmark-dense wrong places); β = 2/m, ε = 0.5 m: d falls from 0.38 at
// a perfect match to 0.16 at 1 m and 0.07 at 3 m. λ = 0.005 weighs v = 32 ESDF samples (≈ 3 m
// each on a road) like one or two landmarks. Temperature 0.1 (see altpilot_model.h). MapLite:
// σ = 1 m, outlier floor 0.05.
namespace altpilot::localization {

namespace {

// "deadreck": motion only. The filter skips the update; LogWeights gives zeros for callers that
// call it anyway (a uniform factor leaves the weights unchanged).
class DeadReckModel : public ObservationModel {
 public:
  std::string name() const override { return "deadreck"; }
  bool uses_observations() const override { return false; }
  absl::Status LogWeights(const std::vector<Particle>& particles, const Observation& /*observation*/,
                          std::vector<double>* log_weights) const override {
    if (absl::Status s = internal::CheckParticles(particles); !s.ok()) return s;
    log_weights->assign(particles.size(), 0.0);
    return absl::OkStatus();
  }
};

absl::Status OutOfRange(const char* field, double value, const char* range) {
  return absl::InvalidArgumentError(absl::StrCat("observation option ", field, " = ", value, " must be ", range));
}

}  // namespace

absl::Status ValidateObservationOptions(const ObservationOptions& o) {
  // α ∈ [-0.5, 0] keeps d = α + σ(β d̃) inside [0, 1] since σ(β d̃) ∈ (0.5, 1) for β d̃ > 0.
  if (!(o.alpha >= -0.5 && o.alpha <= 0.0)) return OutOfRange("alpha", o.alpha, "in [-0.5, 0]");
  if (!(o.beta > 0.0 && o.beta <= 1e3)) return OutOfRange("beta", o.beta, "in (0, 1000] 1/m");
  if (!(o.epsilon > 0.0 && o.epsilon <= 1e3)) return OutOfRange("epsilon", o.epsilon, "in (0, 1000] m");
  if (!(o.lambda >= 0.0 && o.lambda <= 1e3)) return OutOfRange("lambda", o.lambda, "in [0, 1000]");
  if (!(o.esdf_clamp_m >= 0.0 && o.esdf_clamp_m <= 100.0)) return OutOfRange("esdf_clamp_m", o.esdf_clamp_m, "in [0, 100] m");
  if (!(o.esdf_road_cap_m >= 0.0 && o.esdf_road_cap_m <= 100.0)) {
    return OutOfRange("esdf_road_cap_m", o.esdf_road_cap_m, "in [0, 100] m");
  }
  if (!(o.esdf_outlier > 0.0 && o.esdf_outlier < 1.0)) return OutOfRange("esdf_outlier", o.esdf_outlier, "in (0, 1)");
  if (!(o.esdf_effective_points > 0.0 && o.esdf_effective_points <= 1024.0)) {
    return OutOfRange("esdf_effective_points", o.esdf_effective_points, "in (0, 1024]");
  }
  if (!(o.match_max_probability > 0.0 && o.match_max_probability < 1.0)) {
    return OutOfRange("match_max_probability", o.match_max_probability, "in (0, 1)");
  }
  if (!(o.match_logit_center >= 0.0 && o.match_logit_center <= 1.0)) {
    return OutOfRange("match_logit_center", o.match_logit_center, "in [0, 1]");
  }
  if (!(o.match_logit_slope > 0.0 && o.match_logit_slope <= 1e4)) {
    return OutOfRange("match_logit_slope", o.match_logit_slope, "in (0, 10000]");
  }
  if (!(o.landmark_sigma_m > 0.0 && o.landmark_sigma_m <= 1000.0)) {
    return OutOfRange("landmark_sigma_m", o.landmark_sigma_m, "in (0, 1000] m");
  }
  if (!(o.landmark_sigma_per_m >= 0.0 && o.landmark_sigma_per_m <= 10.0)) {
    return OutOfRange("landmark_sigma_per_m", o.landmark_sigma_per_m, "in [0, 10]");
  }
  if (!(o.evidence_length_m >= 0.0 && o.evidence_length_m <= 1000.0)) {
    return OutOfRange("evidence_length_m", o.evidence_length_m, "in [0, 1000] m");
  }
  if (!(o.road_points_v >= 1 && o.road_points_v <= 1024)) {
    return OutOfRange("road_points_v", o.road_points_v, "in [1, 1024]");
  }
  if (!(o.agreement_min_similarity >= 0.0 && o.agreement_min_similarity <= 1.0)) {
    return OutOfRange("agreement_min_similarity", o.agreement_min_similarity, "in [0, 1]");
  }
  if (!(o.agreement_radius_m > 0.0 && o.agreement_radius_m <= 100.0)) {
    return OutOfRange("agreement_radius_m", o.agreement_radius_m, "in (0, 100]");
  }
  if (!(o.agreement_radius_per_m >= 0.0 && o.agreement_radius_per_m <= 1.0)) {
    return OutOfRange("agreement_radius_per_m", o.agreement_radius_per_m, "in [0, 1]");
  }
  if (!(o.miss_penalty >= 0.0 && o.miss_penalty <= 1.0)) return OutOfRange("miss_penalty", o.miss_penalty, "in [0, 1]");
  if (!(o.miss_range_m >= 0.0 && o.miss_range_m <= 500.0)) {
    return OutOfRange("miss_range_m", o.miss_range_m, "in [0, 500] m");
  }
  if (!(o.temperature >= 1e-6 && o.temperature <= 1e6)) {
    return OutOfRange("temperature", o.temperature, "in [1e-6, 1e6]");
  }
  if (!(o.maplite_sigma_m > 0.0 && o.maplite_sigma_m <= 100.0)) {
    return OutOfRange("maplite_sigma_m", o.maplite_sigma_m, "in (0, 100] m");
  }
  if (!(o.maplite_outlier > 0.0 && o.maplite_outlier < 1.0)) {
    return OutOfRange("maplite_outlier", o.maplite_outlier, "in (0, 1)");
  }
  if (!(o.road_cache_cell_m >= 0.05 && o.road_cache_cell_m <= 10.0)) {
    return OutOfRange("road_cache_cell_m", o.road_cache_cell_m, "in [0.05, 10] m");
  }
  if (!(o.maplite_grid_m >= 0.05 && o.maplite_grid_m <= 10.0)) {
    return OutOfRange("maplite_grid_m", o.maplite_grid_m, "in [0.05, 10] m");
  }
  if (!(o.maplite_max_points >= 1 && o.maplite_max_points <= 100000)) {
    return OutOfRange("maplite_max_points", o.maplite_max_points, "in [1, 100000]");
  }
  if (!(o.road_edge_tolerance_m >= 0.0 && o.road_edge_tolerance_m <= 50.0)) {
    return OutOfRange("road_edge_tolerance_m", o.road_edge_tolerance_m, "in [0, 50]");
  }
  if (!(o.road_edge_weight >= 0.0 && o.road_edge_weight <= 100.0)) {
    return OutOfRange("road_edge_weight", o.road_edge_weight, "in [0, 100]");
  }
  if (!(o.maplite_effective_points >= 0.0 && o.maplite_effective_points <= 100000.0)) {
    return OutOfRange("maplite_effective_points", o.maplite_effective_points, "in [0, 100000]");
  }
  return absl::OkStatus();
}

const std::vector<std::string>& MethodNames() {
  static const std::vector<std::string>* const names = new std::vector<std::string>{
      "altpilot", "altpilot-l", "maplite", "deadreck", "altpilot-noscale", "altpilot-noneg", "altpilot-plain"};
  return *names;
}

bool MethodUsesLandmarks(const std::string& method) {
  return method == "altpilot" || method == "altpilot-l" || method == "altpilot-noscale" ||
         method == "altpilot-noneg" || method == "altpilot-plain";
}

absl::StatusOr<std::unique_ptr<ObservationModel>> MakeObservationModel(const std::string& name,
                                                                       const ObservationOptions& options,
                                                                       std::shared_ptr<const map::RoadMap> map) {
  if (absl::Status s = ValidateObservationOptions(options); !s.ok()) return s;
  if (name == "deadreck") return std::unique_ptr<ObservationModel>(std::make_unique<DeadReckModel>());
  if (name != "maplite" && !MethodUsesLandmarks(name)) {
    return absl::InvalidArgumentError(absl::StrCat("unknown observation model '", name, "': use ",
                                                   absl::StrJoin(MethodNames(), ", ")));
  }
  if (map == nullptr) return absl::InvalidArgumentError(absl::StrCat("observation model ", name, " needs a map"));
  if (name == "maplite") return std::unique_ptr<ObservationModel>(std::make_unique<MapLiteModel>(options, map));
  ObservationOptions o = options;
  if (name == "altpilot-l") o.lambda = 0.0, o.road_edge_weight = 0.0;  // ALT-Pilot(L): landmarks only
  if (name == "altpilot-noscale") o.scale_state = false;
  if (name == "altpilot-noneg") o.negative_information = false;
  return std::unique_ptr<ObservationModel>(std::make_unique<AltPilotModel>(name, o, std::move(map)));
}

}  // namespace altpilot::localization

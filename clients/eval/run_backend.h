#ifndef ALTPILOT_CLIENTS_EVAL_RUN_BACKEND_H_
#define ALTPILOT_CLIENTS_EVAL_RUN_BACKEND_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "altpilot/v1/localization.pb.h"
#include "altpilot/v1/perception.pb.h"
#include "altpilot/v1/planner.pb.h"
#include "altpilot/v1/sim.pb.h"

// What an evaluation run talks to: the simulator, perception, localization, the planner and the car's map, in
// the services' own messages. Two implementations run the same code: in-process (the services'
// request functions called directly, the fast path) and over gRPC (a Stack of real services on
// loopback). Same requests → same answers, bit for bit; eval_test checks it.
namespace altpilot::eval {

// Where the true pose stands under the localization model (RunBackend::SetTruthProbe).
struct TruthScore {
  double percentile = 0;  // share of the particles the model scored below the truth, [0, 1]
  double gap = 0;         // the best particle's log-likelihood minus the truth's (model units, ≥ 0 when outscored)
};

class RunBackend {
 public:
  virtual ~RunBackend() = default;
  // Diagnostics of an evaluation run, in process only: from now on every localization update also
  // scores `pose` (the truth on the car's map) with the session's model; TruthScoreOfLastUpdate()
  // reads the last update's. UNIMPLEMENTED / nullopt where the backend cannot see the model.
  virtual absl::Status SetTruthProbe(const v1::Pose2& /*pose*/) {
    return absl::UnimplementedError("this backend cannot score the truth");
  }
  virtual std::optional<TruthScore> TruthScoreOfLastUpdate() { return std::nullopt; }
  virtual absl::Status Reset(const v1::ResetRequest& request, v1::ResetResponse* response) = 0;
  virtual absl::Status Step(const v1::StepRequest& request, v1::SensorFrame* frame) = 0;
  virtual absl::Status GetTruth(v1::Truth* truth) = 0;
  virtual absl::Status Process(const v1::ProcessRequest& request, v1::PerceptionResult* result) = 0;
  // The car's map (an OSM file written by Reset's given_map_dir), as the map service loads it.
  virtual absl::Status LoadMap(const std::string& osm_path) = 0;
  virtual absl::Status Initialize(const v1::InitializeRequest& request, v1::PoseEstimate* estimate) = 0;
  virtual absl::Status Update(const v1::UpdateRequest& request, v1::PoseEstimate* estimate) = 0;
  // The planner on the loaded map: a route, then one tick of tracking it.
  virtual absl::Status PlanRoute(const v1::PlanRouteRequest& request, v1::Route* route) = 0;
  virtual absl::Status Plan(const v1::PlanRequest& request, v1::PlanResponse* response) = 0;
};

// The services' request functions in this process; the default configuration of each service,
// with `localization_overrides` ("key=value" of the localization service's config, e.g.
// "observation.lambda=0.001") applied to the localization's.
absl::StatusOr<std::unique_ptr<RunBackend>> MakeInProcessBackend(
    const std::vector<std::string>& localization_overrides = {});

// OK when the overrides parse and give a valid localization config; else INVALID_ARGUMENT naming
// the key.
absl::Status ValidateLocalizationOverrides(const std::vector<std::string>& localization_overrides);

// Every service on loopback gRPC (a cli::Stack of its own, free ports).
absl::StatusOr<std::unique_ptr<RunBackend>> MakeGrpcBackend();

}  // namespace altpilot::eval

#endif  // ALTPILOT_CLIENTS_EVAL_RUN_BACKEND_H_

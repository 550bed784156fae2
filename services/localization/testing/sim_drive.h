#ifndef ALTPILOT_SERVICES_LOCALIZATION_TESTING_SIM_DRIVE_H_
#define ALTPILOT_SERVICES_LOCALIZATION_TESTING_SIM_DRIVE_H_

#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "altpilot/v1/perception.pb.h"
#include "common/text/text_encoder.h"
#include "services/localization/localizer.h"
#include "services/perception/perception.h"
#include "services/sim/simulator.h"

// The vehicle side of a localization run, in-process and open loop: the simulator drives the true
// car along the road (a pure-pursuit driver on the truth, so the route does not depend on the
// estimate), and every frame goes through perception's request path (the same function the
// perception service runs) with the localizer's landmark queries.
namespace altpilot::localization::testing {

struct SimDriveOptions {
  double speed_m_s = 8.0;
  double dt_s = 0.2;
  double lookahead_m = 6.0;  // pure pursuit: the road point this far ahead is steered at
};

struct DriveTick {
  geo::Pose2 odometry;  // the simulator's (noisy) odometry increment
  v1::PerceptionResult perception;
  sim::Truth truth;
};

class SimDrive {
 public:
  static absl::StatusOr<std::unique_ptr<SimDrive>> Create(const sim::Scenario& scenario, SimDriveOptions options = {});

  // The landmarks of the map the car is given (the simulator's given landmarks), ids "lm-<i>".
  std::vector<LandmarkEntry> GivenLandmarks() const;

  absl::StatusOr<DriveTick> Step(const std::vector<LandmarkQueryItem>& queries, int ground_samples);

  sim::Simulator& simulator() { return *sim_; }

 private:
  SimDrive() = default;
  sim::ControlCommand Drive() const;

  SimDriveOptions options_;
  std::unique_ptr<sim::Simulator> sim_;
  std::shared_ptr<const text::TextEncoder> text_;
  std::shared_ptr<const perception::Perception> perception_;
};

}  // namespace altpilot::localization::testing

#endif  // ALTPILOT_SERVICES_LOCALIZATION_TESTING_SIM_DRIVE_H_

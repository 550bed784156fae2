#include "services/localization/testing/sim_drive.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "services/perception/server/perception_server.h"
#include "services/perception/server/process_request.h"
#include "services/sim/server/serialization.h"

namespace altpilot::localization::testing {

absl::StatusOr<std::unique_ptr<SimDrive>> SimDrive::Create(const sim::Scenario& scenario, SimDriveOptions options) {
  std::unique_ptr<SimDrive> d(new SimDrive());
  d->options_ = options;
  auto sim = sim::Simulator::Create(scenario);
  if (!sim.ok()) return sim.status();
  d->sim_ = std::move(*sim);
  perception::server::PerceptionServerConfig config;
  auto text = text::MakeTextEncoder(config.text_encoder);
  if (!text.ok()) return text.status();
  d->text_ = std::move(*text);
  auto perception = perception::server::MakePerception(config, d->text_);
  if (!perception.ok()) return perception.status();
  d->perception_ = std::move(*perception);
  return d;
}

std::vector<LandmarkEntry> SimDrive::GivenLandmarks() const {
  std::vector<LandmarkEntry> out;
  const auto& given = sim_->given_landmarks().landmarks;
  for (size_t i = 0; i < given.size(); ++i)
    out.push_back({absl::StrCat("lm-", i), given[i].position, given[i].tag, {}});
  return out;
}

sim::ControlCommand SimDrive::Drive() const {
  const sim::Truth t = sim_->truth();
  const map::RoadMap& map = sim_->world().map();
  // Steer at the centerline point nearest to a point ahead, keeping the current direction.
  const Eigen::Vector2d ahead = t.pose * Eigen::Vector2d(options_.lookahead_m, 0.0);
  sim::ControlCommand c;
  if (auto rp = map.index().Nearest(ahead)) {
    const Eigen::Vector2d local = t.pose.inverse() * rp->point;
    const double ld2 = std::max(1.0, local.squaredNorm());
    const double wheelbase = sim_->scenario().vehicle.wheelbase_m;
    c.steer = std::clamp(std::atan(2.0 * wheelbase * local.y() / ld2), -0.5, 0.5);
  }
  const double dv = options_.speed_m_s - t.speed_m_s;
  c.throttle = std::clamp(0.5 * dv, 0.0, 1.0);
  c.brake = std::clamp(-0.5 * dv, 0.0, 1.0);
  return c;
}

absl::StatusOr<DriveTick> SimDrive::Step(const std::vector<LandmarkQueryItem>& queries, int ground_samples) {
  auto frame = sim_->Step(Drive(), options_.dt_s);
  if (!frame.ok()) return frame.status();
  DriveTick tick;
  tick.odometry = frame->odometry_delta;
  v1::ProcessRequest request;
  *request.mutable_frame() = sim::server::ToProto(*frame, sim_->scenario());
  for (const auto& q : queries) {
    auto* lq = request.add_landmarks();
    lq->set_id(q.id);
    lq->set_tag(q.tag);
    for (float v : q.feature) lq->add_feature(v);
  }
  request.set_ground_samples(static_cast<uint32_t>(ground_samples));
  if (auto s = perception::server::ProcessRequest(*perception_, *text_, request, &tick.perception); !s.ok()) return s;
  tick.truth = sim_->truth();
  return tick;
}

}  // namespace altpilot::localization::testing

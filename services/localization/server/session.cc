#include "services/localization/server/session.h"

#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "services/localization/server/serialization.h"
#include "services/map/client/evidence_codec.h"

namespace altpilot::localization::server {

absl::StatusOr<std::vector<LandmarkEntry>> GivenEntries(const v1::SessionConfig& config) {
  std::vector<LandmarkEntry> entries;
  entries.reserve(config.landmarks_size());
  for (const auto& l : config.landmarks()) {
    auto e = FromProto(l);
    if (!e.ok()) return e.status();
    entries.push_back(std::move(*e));
  }
  return entries;
}

absl::StatusOr<std::unique_ptr<Localizer>> StartLocalizer(const v1::InitializeRequest& request,
                                                          const LocalizerOptions& defaults,
                                                          std::shared_ptr<const map::RoadMap> map,
                                                          std::vector<LandmarkEntry> landmarks) {
  auto options = FromProto(request.config(), defaults);
  if (!options.ok()) return options.status();
  auto localizer = Localizer::Create(*options, std::move(map));
  if (!localizer.ok()) return localizer.status();
  if (auto s = (*localizer)->SetLandmarks(std::move(landmarks)); !s.ok()) return s;
  absl::Status init;
  if (request.has_around()) {
    const auto& p = request.around().pose();
    auto cov = CovarianceFromProto(request.around());
    if (!cov.ok()) return cov.status();
    init = (*localizer)->InitializeAround(geo::Pose2(p.x(), p.y(), p.theta()), *cov);
  } else if (request.global()) {
    init = (*localizer)->InitializeGlobal();
  } else {
    return absl::InvalidArgumentError("give a start: global = true, or around = a pose with covariance");
  }
  if (!init.ok()) return init;
  return localizer;
}

std::vector<LandmarkEntry> ToEntries(const map::client::LandmarkSnapshot& snapshot, const map::RoadMap& map) {
  std::vector<LandmarkEntry> out;
  if (snapshot.landmarks == nullptr) return out;
  out.reserve(snapshot.landmarks->size());
  for (const auto& [id, l] : *snapshot.landmarks) {
    out.push_back({id, map.projection().ToMap(l.position), l.tag, {}});
  }
  return out;
}

void Session::SetProbe(const std::optional<geo::Pose2>& pose) {
  absl::MutexLock lock(&mu_);
  localizer_->SetProbe(pose);
}

std::optional<ProbeScore> Session::last_probe() {
  absl::MutexLock lock(&mu_);
  return localizer_->last_probe();
}

Session::Session(std::string id, std::unique_ptr<Localizer> localizer, std::shared_ptr<map::client::MapSource> source,
                 uint64_t landmark_revision, double time_s)
    : id_(std::move(id)),
      localizer_(std::move(localizer)),
      source_(std::move(source)),
      landmark_revision_(landmark_revision),
      last_used_(std::chrono::steady_clock::now()) {
  absl::MutexLock lock(&mu_);
  current_ = MakeEstimate(time_s, 0.0);
}

v1::PoseEstimate Session::Current() {
  absl::MutexLock lock(&mu_);
  return current_;
}

v1::PoseEstimate Session::MakeEstimate(double time_s, double update_ms) {
  v1::PoseEstimate e = ToProto(*localizer_, id_, time_s);
  e.set_landmark_revision(landmark_revision_);
  e.set_update_ms(update_ms);
  return e;
}

absl::StatusOr<v1::PoseEstimate> Session::Update(const v1::UpdateRequest& req) {
  const auto& o = req.odometry_delta();
  const geo::Pose2 odometry(o.x(), o.y(), o.theta());
  if (req.has_wheel_speed_m_s() && !std::isfinite(req.wheel_speed_m_s())) {
    return absl::InvalidArgumentError("wheel_speed_m_s is NaN or infinite");
  }
  if (!std::isfinite(req.time_s())) return absl::InvalidArgumentError("time_s is NaN or infinite");
  std::optional<FrameObservation> frame;
  if (req.has_perception()) {
    auto f = FromProto(req.perception());
    if (!f.ok()) return f.status();
    frame = std::move(*f);
  }
  absl::MutexLock lock(&mu_);
  if (closed_) return absl::NotFoundError(absl::StrCat("session '", id_, "' was closed"));
  last_used_ = std::chrono::steady_clock::now();
  if (source_ != nullptr) {
    const map::client::LandmarkSnapshot latest = source_->Latest();
    if (latest.revision != landmark_revision_) {
      if (auto s = localizer_->SetLandmarks(ToEntries(latest, localizer_->map())); !s.ok()) return s;
      landmark_revision_ = latest.revision;
    }
  }
  // The wheels' distance over the interval since the previous update (trapezoid of the two
  // readings); none across a gap of more than a second.
  std::optional<double> wheel;
  if (req.has_wheel_speed_m_s() && last_wheel_.has_value()) {
    const double dt = req.time_s() - last_wheel_->first;
    if (dt > 0 && dt <= 1.0) wheel = 0.5 * (std::abs(req.wheel_speed_m_s()) + std::abs(last_wheel_->second)) * dt;
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (auto s = localizer_->Update(odometry, frame ? &*frame : nullptr, wheel); !s.ok()) return s;
  if (req.has_wheel_speed_m_s()) {
    last_wheel_ = std::make_pair(req.time_s(), req.wheel_speed_m_s());
  } else {
    last_wheel_.reset();
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  current_ = MakeEstimate(req.time_s(), ms);
  Publish(current_);
  // The audit evidence goes to this caller once (not to Current() or the watchers): it sends it on.
  v1::PoseEstimate out = current_;
  const map::EvidenceBatch evidence = localizer_->TakeAuditEvidence(req.flush_evidence());
  if (!evidence.passes.empty() || !evidence.detections.empty()) {
    *out.mutable_landmark_evidence() = map::client::EvidenceToProto(evidence);
  }
  return out;
}

void Session::Publish(const v1::PoseEstimate& e) {
  for (auto& [token, l] : listeners_) l.first(e);
}

int Session::Subscribe(Listener listener, std::function<void()> on_close) {
  absl::MutexLock lock(&mu_);
  if (closed_) {
    on_close();
    return 0;
  }
  listener(current_);
  const int token = next_token_++;
  listeners_[token] = {std::move(listener), std::move(on_close)};
  return token;
}

void Session::Unsubscribe(int token) {
  absl::MutexLock lock(&mu_);
  listeners_.erase(token);
}

void Session::Close() {
  absl::MutexLock lock(&mu_);
  if (closed_) return;
  closed_ = true;
  for (auto& [token, l] : listeners_) l.second();
  listeners_.clear();
}

bool Session::closed() {
  absl::MutexLock lock(&mu_);
  return closed_;
}

std::chrono::steady_clock::time_point Session::last_used() {
  absl::MutexLock lock(&mu_);
  return last_used_;
}

}  // namespace altpilot::localization::server

#ifndef ALTPILOT_SERVICES_LOCALIZATION_SERVER_SESSION_H_
#define ALTPILOT_SERVICES_LOCALIZATION_SERVER_SESSION_H_

#include <chrono>
#include <functional>
#include <map>
#include <utility>
#include <optional>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "altpilot/v1/localization.pb.h"
#include "services/localization/localizer.h"
#include "services/map/client/map_source.h"

namespace altpilot::localization::server {

// The map service's landmarks put in the map frame of `map` (ids kept).
std::vector<LandmarkEntry> ToEntries(const map::client::LandmarkSnapshot& snapshot, const map::RoadMap& map);

// The landmarks a use_given_landmarks request carries (INVALID_ARGUMENT naming a bad one).
absl::StatusOr<std::vector<LandmarkEntry>> GivenEntries(const v1::SessionConfig& config);

// Initialize as the service runs it, without the transport: the options of `request.config()`
// over `defaults`, the localizer on `map` with `landmarks`, and the start (global or around).
// In-process callers (evaluation) use it so their filter is exactly a session's.
absl::StatusOr<std::unique_ptr<Localizer>> StartLocalizer(const v1::InitializeRequest& request,
                                                          const LocalizerOptions& defaults,
                                                          std::shared_ptr<const map::RoadMap> map,
                                                          std::vector<LandmarkEntry> landmarks);

// One vehicle's session in the service: its Localizer, where its landmarks come from, the latest
// estimate, and the Watch streams that follow it. Thread-safe; calls are serialized.
class Session {
 public:
  using Listener = std::function<void(const v1::PoseEstimate&)>;

  // `source` null: the session's landmarks were given by the caller and never refreshed.
  Session(std::string id, std::unique_ptr<Localizer> localizer, std::shared_ptr<map::client::MapSource> source,
          uint64_t landmark_revision, double time_s);

  const std::string& id() const { return id_; }
  // The estimate of Initialize (already published).
  v1::PoseEstimate Current();
  // Evaluation only: Localizer::SetProbe, and the last update's score of the probe.
  void SetProbe(const std::optional<geo::Pose2>& pose);
  std::optional<ProbeScore> last_probe();
  // One tick (see LocalizationService.Update). Landmarks are brought up to the mirror's latest
  // revision first. The session is unchanged when the request is refused.
  absl::StatusOr<v1::PoseEstimate> Update(const v1::UpdateRequest& request);

  // Listeners get the current estimate at once, then every new one; `on_close` when the session ends.
  int Subscribe(Listener listener, std::function<void()> on_close);
  void Unsubscribe(int token);
  void Close();
  bool closed();

  std::chrono::steady_clock::time_point last_used();

 private:
  v1::PoseEstimate MakeEstimate(double time_s, double update_ms) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  void Publish(const v1::PoseEstimate& estimate) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  const std::string id_;
  absl::Mutex mu_;
  std::unique_ptr<Localizer> localizer_ ABSL_GUARDED_BY(mu_);
  std::shared_ptr<map::client::MapSource> source_;
  uint64_t landmark_revision_ ABSL_GUARDED_BY(mu_);
  v1::PoseEstimate current_ ABSL_GUARDED_BY(mu_);
  std::map<int, std::pair<Listener, std::function<void()>>> listeners_ ABSL_GUARDED_BY(mu_);
  int next_token_ ABSL_GUARDED_BY(mu_) = 1;
  bool closed_ ABSL_GUARDED_BY(mu_) = false;
  // (time_s, wheel speed) of the last update that carried a wheel speed, for the next one's check.
  std::optional<std::pair<double, double>> last_wheel_ ABSL_GUARDED_BY(mu_);
  std::chrono::steady_clock::time_point last_used_ ABSL_GUARDED_BY(mu_);
};

}  // namespace altpilot::localization::server

#endif  // ALTPILOT_SERVICES_LOCALIZATION_SERVER_SESSION_H_

#include "services/goal_gateway/server/vehicle_history.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "google/protobuf/util/time_util.h"

namespace altpilot::goal_gateway::server {
namespace {

// Keeps every other element of a full repeated field (the first and the newest stay).
template <typename Field>
void Thin(Field* field) {
  int out = 0;
  for (int i = 0; i < field->size(); i += 2) field->SwapElements(out++, i);
  if (field->size() % 2 == 0 && field->size() > 0) field->SwapElements(out++, field->size() - 1);
  while (field->size() > out) field->RemoveLast();
}

template <typename Field>
void Bound(Field* field, size_t max) {
  if (static_cast<size_t>(field->size()) > max) Thin(field);
}

}  // namespace

v1::MissionSummary VehicleHistoryStore::SummaryOf(const Mission& m) {
  v1::MissionSummary s;
  s.set_mission_id(m.history.mission_id());
  s.set_state(m.history.state());
  s.set_time_s(m.time_s);
  s.set_distance_m(m.distance_m);
  s.set_samples(static_cast<uint32_t>(m.history.samples_size()));
  *s.mutable_started() = google::protobuf::util::TimeUtil::MillisecondsToTimestamp(absl::ToUnixMillis(m.started));
  s.set_kept(true);
  return s;
}

std::optional<VehicleHistoryStore::Ended> VehicleHistoryStore::Add(const std::string& vehicle_id,
                                                                   const v1::MissionStatus& status, absl::Time now) {
  if (status.mission_id().empty()) return std::nullopt;
  absl::MutexLock lock(&mu_);
  std::deque<Mission>& missions = vehicles_[vehicle_id];
  if (missions.empty() || missions.back().history.mission_id() != status.mission_id()) {
    // A mission seen again after a newer one (a stale stream) is not reopened.
    for (const Mission& m : missions) {
      if (m.history.mission_id() == status.mission_id()) return std::nullopt;
    }
    missions.emplace_back();
    missions.back().started = now;
    missions.back().history.set_vehicle_id(vehicle_id);
    missions.back().history.set_mission_id(status.mission_id());
    if (missions.size() > kMaxMissions) missions.pop_front();
  }
  Mission& m = missions.back();
  v1::VehicleHistory& h = m.history;
  m.time_s = status.time_s();
  m.distance_m = status.distance_m();
  const v1::StateChange* last = h.states_size() > 0 ? &h.states(h.states_size() - 1) : nullptr;
  if (last == nullptr || last->state() != status.state() ||
      (!status.reason().empty() && last->reason() != status.reason())) {
    v1::StateChange* c = h.add_states();
    c->set_time_s(status.time_s());
    c->set_distance_m(status.distance_m());
    c->set_state(status.state());
    c->set_reason(status.reason());
    Bound(h.mutable_states(), kMaxStates);
  }
  h.set_state(status.state());
  std::optional<Ended> ended;
  const bool terminal = status.state() == v1::MISSION_STATE_ARRIVED || status.state() == v1::MISSION_STATE_FAILED ||
                        status.state() == v1::MISSION_STATE_CANCELLED;
  if (terminal && !m.ended) {
    m.ended = true;
    ended = Ended{h, SummaryOf(m)};
  }
  // The first status, or one seen already.
  if (status.tick() == 0 || status.tick() <= m.last_tick) return ended;
  m.last_tick = status.tick();
  const auto& e = status.estimate().pose().pose();
  // The track only where the estimate is a claim (LOCALIZED): the mean of a set spread over the
  // town after a global start is no place the car has been.
  if (status.has_estimate() && status.estimate().health() == v1::LOCALIZED && std::isfinite(e.x()) &&
      std::isfinite(e.y()) &&
      (m.last_distance_m < 0 || status.distance_m() - m.last_distance_m >= kTrackSpacingM)) {
    v1::Point2* p = h.add_track();
    p->set_x(e.x());
    p->set_y(e.y());
    m.last_distance_m = status.distance_m();
    Bound(h.mutable_track(), kMaxTrack);
  }
  if (status.has_truth() &&
      (m.last_truth_distance_m < 0 || status.truth_distance_m() - m.last_truth_distance_m >= kTrackSpacingM)) {
    v1::Point2* p = h.add_truth_track();
    p->set_x(status.truth_pose().x());
    p->set_y(status.truth_pose().y());
    m.last_truth_distance_m = status.truth_distance_m();
    Bound(h.mutable_truth_track(), kMaxTrack);
  }
  v1::HistorySample* s = h.add_samples();
  s->set_tick(status.tick());
  s->set_time_s(status.time_s());
  s->set_distance_m(status.distance_m());
  s->set_spread_m(std::sqrt(std::max(0.0, status.estimate().position_variance_m2())));
  if (status.has_truth() && status.has_estimate()) {
    s->set_error_m(std::hypot(e.x() - status.truth_pose().x(), e.y() - status.truth_pose().y()));
  }
  *s->mutable_latency() = status.latency();
  Bound(h.mutable_samples(), kMaxSamples);
  if (ended) {  // with the final sample
    ended->history = h;
    ended->summary = SummaryOf(m);
  }
  return ended;
}

absl::StatusOr<v1::VehicleHistory> VehicleHistoryStore::Get(const std::string& vehicle_id,
                                                            const std::string& mission_id) const {
  absl::MutexLock lock(&mu_);
  v1::VehicleHistory out;
  out.set_vehicle_id(vehicle_id);
  auto it = vehicles_.find(vehicle_id);
  if (it == vehicles_.end() || it->second.empty()) {
    if (!mission_id.empty())
      return absl::NotFoundError(absl::StrCat("no mission '", mission_id, "' kept for ", vehicle_id));
    return out;
  }
  const Mission* chosen = nullptr;
  for (const Mission& m : it->second) {
    if (mission_id.empty() || m.history.mission_id() == mission_id) chosen = &m;
  }
  if (chosen == nullptr) {
    return absl::NotFoundError(
        absl::StrCat("no mission '", mission_id, "' kept for ", vehicle_id, " (the last ", kMaxMissions, " are)"));
  }
  out = chosen->history;
  for (auto m = it->second.rbegin(); m != it->second.rend(); ++m) *out.add_missions() = SummaryOf(*m);
  return out;
}

std::vector<v1::MissionSummary> VehicleHistoryStore::Summaries(const std::string& vehicle_id) const {
  absl::MutexLock lock(&mu_);
  std::vector<v1::MissionSummary> out;
  auto it = vehicles_.find(vehicle_id);
  if (it == vehicles_.end()) return out;
  for (auto m = it->second.rbegin(); m != it->second.rend(); ++m) out.push_back(SummaryOf(*m));
  return out;
}

}  // namespace altpilot::goal_gateway::server

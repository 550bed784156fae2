#include "services/map/internal/store_rules.h"

#include <chrono>
#include <random>

#include "absl/strings/str_format.h"

namespace altpilot::map::internal {

int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string NewLandmarkId() {
  static thread_local std::mt19937_64 rng{
      std::random_device{}() ^ static_cast<uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count())};
  return absl::StrFormat("lm_%016x", rng());
}

std::optional<Landmark> UpsertResult(const std::optional<Landmark>& existing, const Landmark& incoming,
                                     LandmarkChange::Kind* kind) {
  if (!existing) {
    *kind = LandmarkChange::Kind::kCreated;
    Landmark created = incoming;
    if (created.id.empty()) created.id = NewLandmarkId();
    return created;
  }
  if (existing->tag == incoming.tag && existing->position.lat == incoming.position.lat &&
      existing->position.lon == incoming.position.lon) {
    return std::nullopt;
  }
  *kind = LandmarkChange::Kind::kUpdated;
  Landmark merged = *existing;
  merged.tag = incoming.tag;
  merged.position = incoming.position;
  return merged;
}

}  // namespace altpilot::map::internal

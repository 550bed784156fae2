#ifndef ALTPILOT_SERVICES_MAP_LANDMARK_STORE_H_
#define ALTPILOT_SERVICES_MAP_LANDMARK_STORE_H_

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "absl/status/statusor.h"
#include "services/map/landmark.h"
#include "services/map/landmark_audit.h"

namespace altpilot::map {

// Durable storage of landmarks. Every write is atomic and durable when the call returns OK: a
// crash right after loses nothing, and a failed write leaves the store as it was. Each write gets
// the next store revision and is appended to a change log, so a client that was away can catch up
// with ChangesSince(). The log is compacted as it is written: it keeps each landmark's latest
// change only (a deletion stays as a tombstone), so catching up costs at most one change per
// landmark ever stored, however many writes there were. Implementations are thread-safe.
class LandmarkStore {
 public:
  virtual ~LandmarkStore() = default;

  // Stores a new landmark. An empty id is assigned; a given id that exists is ALREADY_EXISTS.
  virtual absl::StatusOr<LandmarkChange> Create(const Landmark& landmark) = 0;
  virtual absl::StatusOr<Landmark> Get(const std::string& id) const = 0;
  // Replaces tag and position of landmark `landmark.id` (NOT_FOUND if absent).
  virtual absl::StatusOr<LandmarkChange> Update(const Landmark& landmark) = 0;
  virtual absl::StatusOr<LandmarkChange> Delete(const std::string& id) = 0;
  // Landmarks inside `box` (all when nullopt), ordered by id, at most `limit` (0 = no limit).
  virtual absl::StatusOr<std::vector<Landmark>> List(const std::optional<LatLonBox>& box, size_t limit) const = 0;
  // In one transaction: each landmark updates the stored one with the same id, else the one with
  // the same osm_ref, else is created. Unchanged landmarks produce no change (re-importing the
  // same file does nothing). Returns the changes made.
  virtual absl::StatusOr<std::vector<LandmarkChange>> Upsert(const std::vector<Landmark>& landmarks) = 0;
  // The latest change of each landmark changed after revision `after`, by revision (oldest
  // first), at most `limit` (0 = no limit). Replaying them onto a mirror at `after` gives the
  // store as of the last one.
  virtual absl::StatusOr<std::vector<LandmarkChange>> ChangesSince(uint64_t after, size_t limit) const = 0;
  // The latest change of landmark `id` (the log keeps one per landmark ever stored: for a deleted
  // one, its deletion), or nullopt when no landmark ever had this id.
  virtual absl::StatusOr<std::optional<LandmarkChange>> LastChange(const std::string& id) const = 0;
  virtual uint64_t Revision() const = 0;
  virtual absl::StatusOr<size_t> Count() const = 0;

  // Text-feature cache, keyed by landmark id and encoder key ("wordnet/512"). A change of the tag
  // drops the landmark's cached features.
  virtual absl::Status PutFeatures(const std::string& encoder_key,
                                   const std::vector<std::pair<std::string, std::vector<float>>>& features) = 0;
  virtual absl::StatusOr<std::unordered_map<std::string, std::vector<float>>> GetFeatures(
      const std::string& encoder_key) const = 0;

  // The landmark audit's log (landmark_audit.h). Stores an evidence batch (EvidenceToJson) under
  // its key, with the store revision it arrived at, once: false when the key is stored already
  // (nothing changes: a retried batch). Durable when it returns.
  virtual absl::StatusOr<bool> PutEvidence(const std::string& key, const std::string& body, uint64_t revision) = 0;
  // Every stored batch in arrival order: (body, revision).
  virtual absl::StatusOr<std::vector<std::pair<std::string, uint64_t>>> ListEvidence() const = 0;
  // Decisions about findings: one per finding id (a new one replaces it).
  virtual absl::Status PutDecision(const FindingDecision& decision) = 0;
  virtual absl::StatusOr<std::vector<FindingDecision>> ListDecisions() const = 0;
};

}  // namespace altpilot::map

#endif  // ALTPILOT_SERVICES_MAP_LANDMARK_STORE_H_

#ifndef ALTPILOT_SERVICES_MAP_SQLITE_LANDMARK_STORE_H_
#define ALTPILOT_SERVICES_MAP_SQLITE_LANDMARK_STORE_H_

#include <memory>
#include <string>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "services/map/landmark_store.h"

struct sqlite3;

namespace altpilot::map {

// LandmarkStore in one SQLite file (the embedded default). WAL journal with synchronous=FULL:
// a commit is on disk before a write returns. Schema version in PRAGMA user_version, migrated
// forward on open. One connection guarded by a mutex (writes are serialized anyway).
// ":memory:" gives a throwaway store for tests.
class SqliteLandmarkStore : public LandmarkStore {
 public:
  static absl::StatusOr<std::unique_ptr<SqliteLandmarkStore>> Open(const std::string& path);
  ~SqliteLandmarkStore() override;

  absl::StatusOr<LandmarkChange> Create(const Landmark& landmark) override;
  absl::StatusOr<Landmark> Get(const std::string& id) const override;
  absl::StatusOr<LandmarkChange> Update(const Landmark& landmark) override;
  absl::StatusOr<LandmarkChange> Delete(const std::string& id) override;
  absl::StatusOr<std::vector<Landmark>> List(const std::optional<LatLonBox>& box, size_t limit) const override;
  absl::StatusOr<std::vector<LandmarkChange>> Upsert(const std::vector<Landmark>& landmarks) override;
  absl::StatusOr<std::vector<LandmarkChange>> ChangesSince(uint64_t after, size_t limit) const override;
  absl::StatusOr<std::optional<LandmarkChange>> LastChange(const std::string& id) const override;
  uint64_t Revision() const override;
  absl::StatusOr<size_t> Count() const override;
  absl::Status PutFeatures(const std::string& encoder_key,
                           const std::vector<std::pair<std::string, std::vector<float>>>& features) override;
  absl::StatusOr<std::unordered_map<std::string, std::vector<float>>> GetFeatures(
      const std::string& encoder_key) const override;
  absl::StatusOr<bool> PutEvidence(const std::string& key, const std::string& body, uint64_t revision) override;
  absl::StatusOr<std::vector<std::pair<std::string, uint64_t>>> ListEvidence() const override;
  absl::Status PutDecision(const FindingDecision& decision) override;
  absl::StatusOr<std::vector<FindingDecision>> ListDecisions() const override;

  const std::string& path() const { return path_; }

 private:
  SqliteLandmarkStore(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  absl::Status Migrate() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // Inside a transaction: write the row and the change-log entry.
  absl::StatusOr<LandmarkChange> WriteLocked(LandmarkChange::Kind kind, Landmark lm) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // NOT_FOUND naming the id when absent.
  absl::StatusOr<Landmark> GetLocked(const std::string& id) const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  absl::StatusOr<std::optional<Landmark>> FindLocked(const std::string& column, const std::string& value) const
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  mutable absl::Mutex mu_;
  sqlite3* db_ ABSL_GUARDED_BY(mu_);
  const std::string path_;
};

}  // namespace altpilot::map

#endif  // ALTPILOT_SERVICES_MAP_SQLITE_LANDMARK_STORE_H_

#ifndef ALTPILOT_SERVICES_MAP_POSTGRES_LANDMARK_STORE_H_
#define ALTPILOT_SERVICES_MAP_POSTGRES_LANDMARK_STORE_H_

#include <memory>
#include <string>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "services/map/landmark_store.h"

namespace altpilot::map {
namespace internal {
class PgConnection;  // libpq stays inside the .cc files
}  // namespace internal

struct PostgresStoreOptions {
  // Seconds to wait for the server when connecting; a connect_timeout in the URI wins.
  int connect_timeout_s = 5;
  // Attempts per write when PostgreSQL reports a serialization failure or deadlock (SQLSTATE
  // 40001/40P01); after the last one the write fails with ABORTED.
  int max_attempts = 5;
};

// LandmarkStore in a PostgreSQL database, so several map services (separate processes, e.g. on
// one edge database) can share one store. Same contract as SqliteLandmarkStore:
// - Every write is one READ COMMITTED transaction that first locks the single row of
//   `store_revision` (SELECT ... FOR UPDATE). Writers from all clients are thereby serialized, so
//   revisions are gap-free and a change-log entry with revision r commits before r + 1 is handed
//   out: ChangesSince never skips an entry that commits later. OK means COMMIT returned, which is
//   durable (the session raises synchronous_commit=off to on).
// - The schema is versioned in `schema_migrations`; migrations run on Open, each in its own
//   transaction under pg_advisory_xact_lock, so services starting together do not race.
// - Values always travel as query parameters (PQexecParams), never inside SQL text.
// Thread-safe: one connection guarded by a mutex. A broken connection is re-opened once per call
// (other calls wait, at most connect_timeout_s); a write whose connection broke before COMMIT is
// retried on the new connection, one that broke during COMMIT fails with UNAVAILABLE (its outcome
// is unknown).
class PostgresLandmarkStore : public LandmarkStore {
 public:
  // `conninfo`: a libpq URI (postgresql://user@host:5432/dbname?sslmode=...) or key=value string.
  // INVALID_ARGUMENT for a malformed URI, UNAVAILABLE when the server cannot be reached (the
  // message names host, port, database and user, never the password), FAILED_PRECONDITION when
  // the database's schema is newer than this build.
  static absl::StatusOr<std::unique_ptr<PostgresLandmarkStore>> Open(const std::string& conninfo,
                                                                     const PostgresStoreOptions& options = {});
  ~PostgresLandmarkStore() override;

  absl::StatusOr<LandmarkChange> Create(const Landmark& landmark) override;
  absl::StatusOr<Landmark> Get(const std::string& id) const override;
  absl::StatusOr<LandmarkChange> Update(const Landmark& landmark) override;
  absl::StatusOr<LandmarkChange> Delete(const std::string& id) override;
  absl::StatusOr<std::vector<Landmark>> List(const std::optional<LatLonBox>& box, size_t limit) const override;
  absl::StatusOr<std::vector<LandmarkChange>> Upsert(const std::vector<Landmark>& landmarks) override;
  absl::StatusOr<std::vector<LandmarkChange>> ChangesSince(uint64_t after, size_t limit) const override;
  absl::StatusOr<std::optional<LandmarkChange>> LastChange(const std::string& id) const override;
  // 0 when the server cannot be reached.
  uint64_t Revision() const override;
  absl::StatusOr<size_t> Count() const override;
  // Vectors are stored as bytea of native-endian float32.
  absl::Status PutFeatures(const std::string& encoder_key,
                           const std::vector<std::pair<std::string, std::vector<float>>>& features) override;
  absl::StatusOr<std::unordered_map<std::string, std::vector<float>>> GetFeatures(
      const std::string& encoder_key) const override;
  absl::StatusOr<bool> PutEvidence(const std::string& key, const std::string& body, uint64_t revision) override;
  absl::StatusOr<std::vector<std::pair<std::string, uint64_t>>> ListEvidence() const override;
  absl::Status PutDecision(const FindingDecision& decision) override;
  absl::StatusOr<std::vector<FindingDecision>> ListDecisions() const override;

  // "host=... port=... dbname=... user=..." of the server (no password), for messages and logs.
  const std::string& target() const;

 private:
  PostgresLandmarkStore(std::unique_ptr<internal::PgConnection> db, const PostgresStoreOptions& options);
  absl::Status Migrate() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  mutable absl::Mutex mu_;
  // One connection; the pointer is const, the connection is used under mu_ only.
  const std::unique_ptr<internal::PgConnection> db_ ABSL_PT_GUARDED_BY(mu_);
  const PostgresStoreOptions options_;
};

}  // namespace altpilot::map

#endif  // ALTPILOT_SERVICES_MAP_POSTGRES_LANDMARK_STORE_H_

#ifndef ALTPILOT_SERVICES_MAP_LANDMARK_CATALOG_H_
#define ALTPILOT_SERVICES_MAP_LANDMARK_CATALOG_H_

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "common/text/text_encoder.h"
#include "services/map/landmark_store.h"

namespace altpilot::map {

struct ScoredLandmark {
  Landmark landmark;
  float score = 0.0f;  // cosine similarity of query and tag features, [-1, 1]
};

struct ImportResult {
  int created = 0;
  int updated = 0;
  int unchanged = 0;
};

// The landmark side of the map service: a durable store, each landmark's text feature (computed
// once per tag and cached in the store), semantic search, and change notification.
// Thread-safe: reads run concurrently; writes are serialized, and listeners are called in
// revision order while the write lock is held, so they must only enqueue (never block or write).
class LandmarkCatalog {
 public:
  using Listener = std::function<void(const LandmarkChange&)>;

  // Loads every landmark and its cached feature; features missing for `encoder` are computed and
  // stored.
  static absl::StatusOr<std::unique_ptr<LandmarkCatalog>> Create(std::unique_ptr<LandmarkStore> store,
                                                                 std::shared_ptr<const text::TextEncoder> encoder);

  absl::StatusOr<LandmarkChange> Add(const Landmark& landmark);
  // Add for a landmark whose id stands for one client request, so that no retry makes it twice:
  // ALREADY_EXISTS while it exists (as Add), FAILED_PRECONDITION once it was deleted.
  absl::StatusOr<LandmarkChange> AddOnce(const Landmark& landmark);
  absl::StatusOr<LandmarkChange> Update(const Landmark& landmark);
  absl::StatusOr<LandmarkChange> Remove(const std::string& id);
  // Upsert semantics of LandmarkStore::Upsert (idempotent import).
  absl::StatusOr<ImportResult> Import(const std::vector<Landmark>& landmarks);

  absl::StatusOr<Landmark> Get(const std::string& id) const;
  // Landmarks in `box` (all when nullopt), by id; `truncated` is set when `limit` (0 = none) cut it.
  std::vector<Landmark> List(const std::optional<LatLonBox>& box, size_t limit, bool* truncated = nullptr) const;
  // The `k` landmarks whose tags are most similar to `query`, best first (one matrix-vector product).
  absl::StatusOr<std::vector<ScoredLandmark>> Search(std::string_view query, int k) const;
  // Tag features of the given landmarks (for callers that match them against camera features).
  absl::StatusOr<text::Feature> FeatureOf(const std::string& id) const;

  // Delivers every change after `after_revision` (from the store's log), then each new change,
  // until Unsubscribe. Returns the subscription id; OUT_OF_RANGE when `after_revision` is ahead of
  // the store (the watcher mirrored another store).
  absl::StatusOr<int> Subscribe(uint64_t after_revision, Listener listener);
  // Calls `listener` with each change from now on, without a replay: for a watcher that reads
  // what it missed from ChangesSince, a page at a time. OUT_OF_RANGE as Subscribe.
  absl::StatusOr<int> Watch(uint64_t after_revision, Listener listener);
  void Unsubscribe(int id);
  // The store's compacted change log after `after` (LandmarkStore::ChangesSince); no catalog lock
  // is taken, so a listener may call it.
  absl::StatusOr<std::vector<LandmarkChange>> ChangesSince(uint64_t after, size_t limit) const;

  // The landmark audit (landmark_audit.h), kept in the store and aggregated in memory.
  // Every batch is validated first (INVALID_ARGUMENT naming the first bad one, nothing stored);
  // a batch whose key is stored already is a duplicate and changes nothing.
  struct EvidenceResult {
    int accepted = 0;
    int duplicates = 0;
  };
  absl::StatusOr<EvidenceResult> ReportEvidence(const std::vector<EvidenceBatch>& batches);
  // Findings about the current landmarks in `box` (a candidate by its position; all when
  // nullopt), of `kinds` (empty: every kind), open ones only unless `include_resolved` (then
  // decided ones too, as their decision records them), by id.
  std::vector<Finding> Findings(const std::optional<LatLonBox>& box, const std::vector<FindingKind>& kinds,
                                bool include_resolved) const;
  // Accept applies the finding's change to the store (source kAudit): a missing landmark is
  // removed, a misplaced one moved, a mislabeled one retagged, a candidate created; the
  // decision records who and the change's revision. Reject records it. NOT_FOUND for an id no
  // finding has, FAILED_PRECONDITION when it was decided already. `by`: 1–64 printable characters.
  absl::StatusOr<Finding> ResolveFinding(const std::string& id, bool accept, const std::string& by);
  // The audit.auto_apply policy: accepts (by "policy") every open finding whose confidence is at
  // least `min_confidence`; returns how many it applied.
  absl::StatusOr<int> AutoApply(double min_confidence);
  struct AuditCounts {
    uint64_t batches = 0, duplicates = 0, accepted = 0, rejected = 0;
  };
  AuditCounts audit_counts() const;

  size_t size() const;
  uint64_t revision() const;
  const text::TextEncoder& encoder() const { return *encoder_; }
  std::string encoder_key() const;

 private:
  LandmarkCatalog(std::unique_ptr<LandmarkStore> store, std::shared_ptr<const text::TextEncoder> encoder)
      : store_(std::move(store)), encoder_(std::move(encoder)) {}
  absl::StatusOr<text::Feature> EncodeTag(const std::string& tag) const;
  using FeatureBatch = std::vector<std::pair<std::string, std::vector<float>>>;
  // Applies a committed change to the in-memory view and notifies listeners; appends the features
  // to cache to `features` (written in one transaction by CacheFeatures).
  void ApplyLocked(const LandmarkChange& change, FeatureBatch* features) ABSL_EXCLUSIVE_LOCKS_REQUIRED(write_mu_);
  // Creates the landmark in the store and applies it (Add's work, under write_mu_).
  absl::StatusOr<LandmarkChange> CreateLocked(const Landmark& landmark) ABSL_EXCLUSIVE_LOCKS_REQUIRED(write_mu_);
  void CacheFeatures(const FeatureBatch& features) ABSL_EXCLUSIVE_LOCKS_REQUIRED(write_mu_);
  void RebuildMatrixLocked() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  absl::Status CheckWatchStartLocked(uint64_t after_revision) const ABSL_EXCLUSIVE_LOCKS_REQUIRED(write_mu_);

  struct Entry {
    Landmark landmark;
    text::Feature feature;
  };

  std::unique_ptr<LandmarkStore> store_;
  std::shared_ptr<const text::TextEncoder> encoder_;

  // The audit: taken after resolve_mu_ (which serializes ResolveFinding) and before write_mu_.
  absl::Mutex resolve_mu_;
  mutable absl::Mutex audit_mu_;
  LandmarkAudit audit_ ABSL_GUARDED_BY(audit_mu_);
  std::map<std::string, FindingDecision> decisions_ ABSL_GUARDED_BY(audit_mu_);
  AuditCounts counts_ ABSL_GUARDED_BY(audit_mu_);

  // Serializes writes and subscription; taken before mu_.
  absl::Mutex write_mu_;
  std::map<int, Listener> listeners_ ABSL_GUARDED_BY(write_mu_);
  int next_listener_ ABSL_GUARDED_BY(write_mu_) = 1;

  mutable absl::Mutex mu_;
  std::map<std::string, Entry> entries_ ABSL_GUARDED_BY(mu_);
  // Search matrix: one column per entry (same order as matrix_ids_), rebuilt lazily after writes.
  mutable bool matrix_dirty_ ABSL_GUARDED_BY(mu_) = true;
  mutable Eigen::MatrixXf matrix_ ABSL_GUARDED_BY(mu_);
  mutable std::vector<std::string> matrix_ids_ ABSL_GUARDED_BY(mu_);
  // Features by tag text, so repeated tags ("street lamp" × 500) are encoded once.
  mutable absl::Mutex tag_cache_mu_;
  mutable std::map<std::string, text::Feature> tag_cache_ ABSL_GUARDED_BY(tag_cache_mu_);
};

}  // namespace altpilot::map

#endif  // ALTPILOT_SERVICES_MAP_LANDMARK_CATALOG_H_

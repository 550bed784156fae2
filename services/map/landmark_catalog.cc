#include "services/map/landmark_catalog.h"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <set>

#include "absl/strings/str_cat.h"
#include "common/logging.h"

namespace altpilot::map {

absl::StatusOr<std::unique_ptr<LandmarkCatalog>> LandmarkCatalog::Create(
    std::unique_ptr<LandmarkStore> store, std::shared_ptr<const text::TextEncoder> encoder) {
  std::unique_ptr<LandmarkCatalog> c(new LandmarkCatalog(std::move(store), std::move(encoder)));
  auto all = c->store_->List(std::nullopt, 0);
  if (!all.ok()) return all.status();
  auto cached = c->store_->GetFeatures(c->encoder_key());
  if (!cached.ok()) return cached.status();
  std::vector<std::pair<std::string, std::vector<float>>> fresh;
  absl::MutexLock lock(&c->mu_);
  for (Landmark& lm : *all) {
    text::Feature f;
    auto it = cached->find(lm.id);
    if (it != cached->end() && static_cast<int>(it->second.size()) == c->encoder_->dimension()) {
      f = Eigen::Map<const Eigen::VectorXf>(it->second.data(), it->second.size());
    } else {
      auto enc = c->EncodeTag(lm.tag);
      if (!enc.ok()) return enc.status();
      f = *enc;
      fresh.push_back({lm.id, std::vector<float>(f.data(), f.data() + f.size())});
    }
    const std::string id = lm.id;
    c->entries_[id] = Entry{std::move(lm), std::move(f)};
  }
  if (!fresh.empty()) {
    if (auto s = c->store_->PutFeatures(c->encoder_key(), fresh); !s.ok()) {
      ALTPILOT_LOG(WARNING) << "could not cache " << fresh.size() << " landmark features: " << s;
    }
  }
  // The audit's state is its log replayed.
  auto evidence = c->store_->ListEvidence();
  if (!evidence.ok()) return evidence.status();
  auto decisions = c->store_->ListDecisions();
  if (!decisions.ok()) return decisions.status();
  absl::MutexLock audit_lock(&c->audit_mu_);
  int unreadable = 0;
  for (const auto& [body, revision] : *evidence) {
    auto batch = EvidenceFromJson(body);
    if (!batch.ok()) {
      // A damaged row costs its own evidence, not the landmark service.
      if (unreadable++ == 0) {
        ALTPILOT_LOG(WARNING) << "landmark audit: skipping stored evidence: " << batch.status();
      }
      continue;
    }
    c->audit_.Add(*batch, revision);
  }
  if (unreadable > 1) {
    ALTPILOT_LOG(WARNING) << "landmark audit: " << unreadable << " stored batches skipped in all";
  }
  c->counts_.batches = evidence->size();
  for (FindingDecision& d : *decisions) c->decisions_[d.finding_id] = std::move(d);
  return c;
}

absl::StatusOr<LandmarkCatalog::EvidenceResult> LandmarkCatalog::ReportEvidence(
    const std::vector<EvidenceBatch>& batches) {
  for (size_t i = 0; i < batches.size(); ++i) {
    if (auto s = ValidateEvidenceBatch(batches[i]); !s.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("batches[", i, "]: ", s.message()));
    }
  }
  EvidenceResult out;
  absl::MutexLock lock(&audit_mu_);
  for (const EvidenceBatch& b : batches) {
    const uint64_t rev = revision();
    auto stored = store_->PutEvidence(b.Key(), EvidenceToJson(b), rev);
    if (!stored.ok()) return stored.status();
    if (*stored) {
      audit_.Add(b, rev);
      ++out.accepted;
      ++counts_.batches;
    } else {
      ++out.duplicates;
      ++counts_.duplicates;
    }
  }
  return out;
}

std::vector<Finding> LandmarkCatalog::Findings(const std::optional<LatLonBox>& box,
                                               const std::vector<FindingKind>& kinds, bool include_resolved) const {
  const std::vector<Landmark> landmarks = List(std::nullopt, 0);
  const auto wanted = [&](const Finding& f) {
    if (!kinds.empty() && std::find(kinds.begin(), kinds.end(), f.kind) == kinds.end()) return false;
    return !box || box->Contains(f.position) || box->Contains(f.proposed_position);
  };
  std::vector<Finding> out;
  absl::MutexLock lock(&audit_mu_);
  std::set<std::string> listed;
  for (Finding& f : audit_.Findings(landmarks, decisions_)) {
    if ((f.status != FindingStatus::kOpen && !include_resolved) || !wanted(f)) continue;
    listed.insert(f.id);
    out.push_back(std::move(f));
  }
  if (include_resolved) {
    // A decided finding whose landmark has changed since (an accept moved it) is no longer
    // computed: its decision stands for it.
    for (const auto& [id, d] : decisions_) {
      if (listed.count(id)) continue;
      Finding f;
      f.id = id;
      const size_t colon = id.find(':');
      const std::string prefix = id.substr(0, colon);
      f.kind = prefix == "new" ? FindingKind::kCandidateNew : ParseFindingKind(prefix).value_or(FindingKind::kMissing);
      if (f.kind != FindingKind::kCandidateNew && colon != std::string::npos) f.landmark_id = id.substr(colon + 1);
      f.status = d.status;
      f.resolved_by = d.by;
      f.applied_revision = d.revision;
      if (!kinds.empty() && std::find(kinds.begin(), kinds.end(), f.kind) == kinds.end()) continue;
      out.push_back(std::move(f));
    }
    std::sort(out.begin(), out.end(), [](const Finding& a, const Finding& b) { return a.id < b.id; });
  }
  return out;
}

absl::StatusOr<Finding> LandmarkCatalog::ResolveFinding(const std::string& id, bool accept, const std::string& by) {
  if (by.empty() || by.size() > 64 || !std::all_of(by.begin(), by.end(), [](char c) { return c >= ' ' && c <= '~'; })) {
    return absl::InvalidArgumentError("resolved_by must be 1-64 printable ASCII characters");
  }
  absl::MutexLock resolving(&resolve_mu_);
  std::optional<Finding> found;
  for (Finding& f : Findings(std::nullopt, {}, /*include_resolved=*/true)) {
    if (f.id == id) found = std::move(f);
  }
  if (!found) return absl::NotFoundError(absl::StrCat("no finding '", id, "'"));
  if (found->status != FindingStatus::kOpen) {
    return absl::FailedPreconditionError(
        absl::StrCat("finding '", id, "' was ", std::string(FindingStatusName(found->status)), " by ",
                     found->resolved_by));
  }
  FindingDecision d;
  d.finding_id = id;
  d.status = accept ? FindingStatus::kAccepted : FindingStatus::kRejected;
  d.by = by;
  d.time_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                  std::chrono::system_clock::now().time_since_epoch()).count();
  if (accept) {
    absl::StatusOr<LandmarkChange> change = absl::InternalError("no change");
    if (found->kind == FindingKind::kCandidateNew) {
      Landmark lm;
      lm.tag = found->proposed_tag;
      lm.position = found->proposed_position;
      lm.source = LandmarkSource::kAudit;
      change = Add(lm);
    } else if (found->kind == FindingKind::kMissing) {
      change = Remove(found->landmark_id);
    } else {
      auto lm = Get(found->landmark_id);
      if (!lm.ok()) return lm.status();
      if (found->kind == FindingKind::kMisplaced) lm->position = found->proposed_position;
      if (found->kind == FindingKind::kMislabeled) lm->tag = found->proposed_tag;
      lm->source = LandmarkSource::kAudit;
      change = Update(*lm);
    }
    if (!change.ok()) return change.status();
    d.revision = change->revision;
  }
  // Applied before it is recorded: a crash in between leaves the change without its decision
  // (the finding then no longer appears, its landmark having changed), never a decision
  // claiming a change that was not made.
  if (auto s = store_->PutDecision(d); !s.ok()) return s;
  absl::MutexLock lock(&audit_mu_);
  decisions_[id] = d;
  ++(accept ? counts_.accepted : counts_.rejected);
  found->status = d.status;
  found->resolved_by = d.by;
  found->applied_revision = d.revision;
  return *found;
}

absl::StatusOr<int> LandmarkCatalog::AutoApply(double min_confidence) {
  int applied = 0;
  for (const Finding& f : Findings(std::nullopt, {}, false)) {
    if (f.confidence < min_confidence) continue;
    auto r = ResolveFinding(f.id, true, "policy");
    // Another finding's change may have made this one moot (its landmark changed meanwhile).
    if (!r.ok() && !absl::IsNotFound(r.status()) && !absl::IsFailedPrecondition(r.status())) return r.status();
    applied += r.ok();
  }
  return applied;
}

LandmarkCatalog::AuditCounts LandmarkCatalog::audit_counts() const {
  absl::MutexLock lock(&audit_mu_);
  return counts_;
}

std::string LandmarkCatalog::encoder_key() const { return absl::StrCat(encoder_->name(), "/", encoder_->dimension()); }

absl::StatusOr<text::Feature> LandmarkCatalog::EncodeTag(const std::string& tag) const {
  {
    absl::MutexLock lock(&tag_cache_mu_);
    auto it = tag_cache_.find(tag);
    if (it != tag_cache_.end()) return it->second;
  }
  auto f = encoder_->Encode(tag);
  if (!f.ok()) return f.status();
  absl::MutexLock lock(&tag_cache_mu_);
  tag_cache_[tag] = *f;
  return f;
}

void LandmarkCatalog::ApplyLocked(const LandmarkChange& change, FeatureBatch* features) {
  {
    absl::MutexLock lock(&mu_);
    if (change.kind == LandmarkChange::Kind::kDeleted) {
      entries_.erase(change.landmark.id);
    } else {
      auto f = EncodeTag(change.landmark.tag);
      // Encoding a validated tag cannot fail; keep a zero feature rather than lose the landmark.
      text::Feature feature = f.ok() ? *f : text::Feature::Zero(encoder_->dimension());
      entries_[change.landmark.id] = Entry{change.landmark, feature};
      if (f.ok()) features->push_back({change.landmark.id, std::vector<float>(f->data(), f->data() + f->size())});
    }
    matrix_dirty_ = true;
  }
  for (auto& [id, listener] : listeners_) listener(change);
}

void LandmarkCatalog::CacheFeatures(const FeatureBatch& features) {
  if (features.empty()) return;
  // A failed cache write only costs a recomputation on the next start.
  if (auto s = store_->PutFeatures(encoder_key(), features); !s.ok()) {
    ALTPILOT_LOG(WARNING) << "could not cache " << features.size() << " landmark features: " << s;
  }
}

absl::StatusOr<LandmarkChange> LandmarkCatalog::Add(const Landmark& landmark) {
  absl::MutexLock wl(&write_mu_);
  return CreateLocked(landmark);
}

absl::StatusOr<LandmarkChange> LandmarkCatalog::CreateLocked(const Landmark& landmark) {
  auto change = store_->Create(landmark);
  if (!change.ok()) return change;
  FeatureBatch features;
  ApplyLocked(*change, &features);
  CacheFeatures(features);
  return change;
}

absl::StatusOr<LandmarkChange> LandmarkCatalog::AddOnce(const Landmark& landmark) {
  absl::MutexLock wl(&write_mu_);
  auto last = store_->LastChange(landmark.id);
  if (!last.ok()) return last.status();
  if (last->has_value() && (*last)->kind == LandmarkChange::Kind::kDeleted) {
    return absl::FailedPreconditionError(absl::StrCat("landmark '", landmark.id, "' was created by this request and ",
                                                      "deleted since (revision ", (*last)->revision,
                                                      "): a new request_id creates another"));
  }
  return CreateLocked(landmark);
}

absl::StatusOr<LandmarkChange> LandmarkCatalog::Update(const Landmark& landmark) {
  absl::MutexLock wl(&write_mu_);
  auto change = store_->Update(landmark);
  if (!change.ok()) return change;
  FeatureBatch features;
  ApplyLocked(*change, &features);
  CacheFeatures(features);
  return change;
}

absl::StatusOr<LandmarkChange> LandmarkCatalog::Remove(const std::string& id) {
  absl::MutexLock wl(&write_mu_);
  auto change = store_->Delete(id);
  if (!change.ok()) return change;
  FeatureBatch features;
  ApplyLocked(*change, &features);
  CacheFeatures(features);
  return change;
}

absl::StatusOr<ImportResult> LandmarkCatalog::Import(const std::vector<Landmark>& landmarks) {
  absl::MutexLock wl(&write_mu_);
  auto changes = store_->Upsert(landmarks);
  if (!changes.ok()) return changes.status();
  ImportResult r;
  FeatureBatch features;
  for (const auto& c : *changes) {
    (c.kind == LandmarkChange::Kind::kCreated ? r.created : r.updated)++;
    ApplyLocked(c, &features);
  }
  CacheFeatures(features);
  r.unchanged = static_cast<int>(landmarks.size()) - r.created - r.updated;
  return r;
}

absl::StatusOr<Landmark> LandmarkCatalog::Get(const std::string& id) const {
  absl::MutexLock lock(&mu_);
  auto it = entries_.find(id);
  if (it == entries_.end()) return absl::NotFoundError(absl::StrCat("no landmark with id '", id, "'"));
  return it->second.landmark;
}

std::vector<Landmark> LandmarkCatalog::List(const std::optional<LatLonBox>& box, size_t limit, bool* truncated) const {
  absl::MutexLock lock(&mu_);
  std::vector<Landmark> out;
  if (truncated) *truncated = false;
  for (const auto& [id, e] : entries_) {
    if (box && !box->Contains(e.landmark.position)) continue;
    if (limit > 0 && out.size() == limit) {
      if (truncated) *truncated = true;
      break;
    }
    out.push_back(e.landmark);
  }
  return out;
}

void LandmarkCatalog::RebuildMatrixLocked() const {
  matrix_.resize(encoder_->dimension(), static_cast<Eigen::Index>(entries_.size()));
  matrix_ids_.clear();
  Eigen::Index col = 0;
  for (const auto& [id, e] : entries_) {
    matrix_.col(col++) = e.feature;
    matrix_ids_.push_back(id);
  }
  matrix_dirty_ = false;
}

absl::StatusOr<std::vector<ScoredLandmark>> LandmarkCatalog::Search(std::string_view query, int k) const {
  if (k <= 0) return absl::InvalidArgumentError("search: k must be >= 1");
  auto q = encoder_->Encode(query);
  if (!q.ok()) return q.status();
  absl::MutexLock lock(&mu_);
  if (matrix_dirty_) RebuildMatrixLocked();
  const Eigen::VectorXf scores = matrix_.transpose() * *q;
  std::vector<int> order(scores.size());
  std::iota(order.begin(), order.end(), 0);
  const int n = std::min<int>(k, static_cast<int>(order.size()));
  std::partial_sort(order.begin(), order.begin() + n, order.end(), [&](int a, int b) {
    return scores[a] != scores[b] ? scores[a] > scores[b] : matrix_ids_[a] < matrix_ids_[b];
  });
  std::vector<ScoredLandmark> out;
  for (int i = 0; i < n; ++i) out.push_back({entries_.at(matrix_ids_[order[i]]).landmark, scores[order[i]]});
  return out;
}

absl::StatusOr<text::Feature> LandmarkCatalog::FeatureOf(const std::string& id) const {
  absl::MutexLock lock(&mu_);
  auto it = entries_.find(id);
  if (it == entries_.end()) return absl::NotFoundError(absl::StrCat("no landmark with id '", id, "'"));
  return it->second.feature;
}

absl::StatusOr<int> LandmarkCatalog::Subscribe(uint64_t after_revision, Listener listener) {
  absl::MutexLock wl(&write_mu_);
  if (auto s = CheckWatchStartLocked(after_revision); !s.ok()) return s;
  auto backlog = store_->ChangesSince(after_revision, 0);
  if (!backlog.ok()) return backlog.status();
  for (const auto& c : *backlog) listener(c);
  const int id = next_listener_++;
  listeners_[id] = std::move(listener);
  return id;
}

absl::StatusOr<int> LandmarkCatalog::Watch(uint64_t after_revision, Listener listener) {
  absl::MutexLock wl(&write_mu_);
  if (auto s = CheckWatchStartLocked(after_revision); !s.ok()) return s;
  const int id = next_listener_++;
  listeners_[id] = std::move(listener);
  return id;
}

absl::Status LandmarkCatalog::CheckWatchStartLocked(uint64_t after_revision) const {
  if (const uint64_t now = store_->Revision(); after_revision > now) {
    // The watcher has seen revisions this store never made: it is another store (new, or
    // restored from a backup). Silence would leave the watcher's mirror stale for good.
    return absl::OutOfRangeError(absl::StrCat("after_revision ", after_revision, " is ahead of this store's revision ",
                                              now, " (a new or restored store): watch again from revision 0"));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<LandmarkChange>> LandmarkCatalog::ChangesSince(uint64_t after, size_t limit) const {
  return store_->ChangesSince(after, limit);
}

void LandmarkCatalog::Unsubscribe(int id) {
  absl::MutexLock wl(&write_mu_);
  listeners_.erase(id);
}

size_t LandmarkCatalog::size() const {
  absl::MutexLock lock(&mu_);
  return entries_.size();
}

uint64_t LandmarkCatalog::revision() const { return store_->Revision(); }

}  // namespace altpilot::map

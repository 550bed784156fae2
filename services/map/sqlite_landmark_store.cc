#include "services/map/sqlite_landmark_store.h"

#include <chrono>
#include <cstring>
#include <random>

#include <sqlite3.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "services/map/internal/store_rules.h"

namespace altpilot::map {
namespace {

constexpr int kSchemaVersion = 3;

// Migrations, applied in order; migration i takes the schema from version i to i + 1.
constexpr const char* kMigrations[] = {
    R"sql(
    CREATE TABLE landmarks (
      id TEXT PRIMARY KEY,
      lat REAL NOT NULL, lon REAL NOT NULL,
      tag TEXT NOT NULL,
      source TEXT NOT NULL,
      osm_ref TEXT,
      created_ms INTEGER NOT NULL, updated_ms INTEGER NOT NULL,
      revision INTEGER NOT NULL);
    CREATE UNIQUE INDEX landmarks_osm_ref ON landmarks(osm_ref) WHERE osm_ref IS NOT NULL;
    CREATE INDEX landmarks_lat_lon ON landmarks(lat, lon);
    CREATE TABLE changes (
      revision INTEGER PRIMARY KEY AUTOINCREMENT,
      kind INTEGER NOT NULL, time_ms INTEGER NOT NULL,
      id TEXT NOT NULL, lat REAL NOT NULL, lon REAL NOT NULL, tag TEXT NOT NULL,
      source TEXT NOT NULL, osm_ref TEXT, created_ms INTEGER NOT NULL, updated_ms INTEGER NOT NULL);
    CREATE TABLE features (
      id TEXT NOT NULL REFERENCES landmarks(id) ON DELETE CASCADE,
      encoder TEXT NOT NULL,
      vec BLOB NOT NULL,
      PRIMARY KEY (id, encoder));
    )sql",
    // 2: the change log keeps one entry per landmark, its latest (deletions as tombstones), so
    // its size is bounded by the landmarks ever stored, not by the writes (AUTOINCREMENT never
    // reuses a revision, so the store's revision survives the compaction).
    R"sql(
    CREATE INDEX changes_id ON changes(id);
    DELETE FROM changes WHERE revision NOT IN (SELECT MAX(revision) FROM changes GROUP BY id);
    )sql",
    // 3: the landmark audit's evidence log and the decisions about its findings.
    R"sql(
    CREATE TABLE audit_evidence (
      seq INTEGER PRIMARY KEY AUTOINCREMENT,
      batch_key TEXT NOT NULL UNIQUE,
      revision INTEGER NOT NULL,
      body TEXT NOT NULL);
    CREATE TABLE audit_decisions (
      finding_id TEXT PRIMARY KEY,
      status TEXT NOT NULL, decided_by TEXT NOT NULL,
      revision INTEGER NOT NULL, time_ms INTEGER NOT NULL);
    )sql",
};
static_assert(sizeof(kMigrations) / sizeof(kMigrations[0]) == kSchemaVersion);

// A prepared statement that finalizes itself.
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql) : db_(db) { rc_ = sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr); }
  ~Stmt() { sqlite3_finalize(stmt_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  absl::Status ok() const {
    return rc_ == SQLITE_OK ? absl::OkStatus()
                            : absl::InternalError(absl::StrCat("landmark store: ", sqlite3_errmsg(db_)));
  }
  Stmt& Bind(int i, const std::string& v) {
    sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& BindOptional(int i, const std::string& v) {
    if (v.empty()) sqlite3_bind_null(stmt_, i);
    else Bind(i, v);
    return *this;
  }
  Stmt& Bind(int i, double v) {
    sqlite3_bind_double(stmt_, i, v);
    return *this;
  }
  Stmt& Bind(int i, int64_t v) {
    sqlite3_bind_int64(stmt_, i, v);
    return *this;
  }
  Stmt& BindBlob(int i, const void* data, size_t bytes) {
    sqlite3_bind_blob(stmt_, i, data, static_cast<int>(bytes), SQLITE_TRANSIENT);
    return *this;
  }
  void Reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  // SQLITE_ROW, SQLITE_DONE or an error code.
  int Step() { return sqlite3_step(stmt_); }
  absl::Status Run() {
    const int rc = Step();
    if (rc == SQLITE_DONE || rc == SQLITE_ROW) return absl::OkStatus();
    return Error(rc);
  }
  absl::Status Error(int rc) const {
    if (rc == SQLITE_FULL) return absl::ResourceExhaustedError("landmark store: disk full");
    if (rc == SQLITE_BUSY || rc == SQLITE_LOCKED) return absl::UnavailableError("landmark store is busy; retry");
    if (rc == SQLITE_CONSTRAINT) return absl::AlreadyExistsError(absl::StrCat("landmark store: ", sqlite3_errmsg(db_)));
    return absl::InternalError(absl::StrCat("landmark store: ", sqlite3_errmsg(db_)));
  }
  std::string Text(int col) const {
    const auto* p = sqlite3_column_text(stmt_, col);
    return p ? std::string(reinterpret_cast<const char*>(p)) : std::string();
  }
  double Double(int col) const { return sqlite3_column_double(stmt_, col); }
  int64_t Int(int col) const { return sqlite3_column_int64(stmt_, col); }
  std::vector<float> Floats(int col) const {
    const int bytes = sqlite3_column_bytes(stmt_, col);
    std::vector<float> v(bytes / sizeof(float));
    if (bytes > 0) std::memcpy(v.data(), sqlite3_column_blob(stmt_, col), v.size() * sizeof(float));
    return v;
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  int rc_ = SQLITE_OK;
};

absl::Status Exec(sqlite3* db, const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &err) == SQLITE_OK) return absl::OkStatus();
  absl::Status s = absl::InternalError(absl::StrCat("landmark store: ", err ? err : "unknown error"));
  sqlite3_free(err);
  return s;
}

// Rolls back unless committed.
class Transaction {
 public:
  explicit Transaction(sqlite3* db) : db_(db) { begun_ = Exec(db, "BEGIN IMMEDIATE"); }
  ~Transaction() {
    if (begun_.ok() && !done_) Exec(db_, "ROLLBACK").IgnoreError();
  }
  const absl::Status& begun() const { return begun_; }
  absl::Status Commit() {
    done_ = true;
    return Exec(db_, "COMMIT");
  }

 private:
  sqlite3* db_;
  absl::Status begun_;
  bool done_ = false;
};

constexpr const char* kColumns = "id, lat, lon, tag, source, osm_ref, created_ms, updated_ms, revision";

Landmark RowToLandmark(const Stmt& s) {
  Landmark lm;
  lm.id = s.Text(0);
  lm.position = {s.Double(1), s.Double(2)};
  lm.tag = s.Text(3);
  lm.source = ParseLandmarkSource(s.Text(4)).value_or(LandmarkSource::kUser);
  lm.osm_ref = s.Text(5);
  lm.created_ms = s.Int(6);
  lm.updated_ms = s.Int(7);
  lm.revision = static_cast<uint64_t>(s.Int(8));
  return lm;
}

// A row of the change log: the landmark columns, then kind and time_ms.
LandmarkChange RowToChange(const Stmt& s) {
  LandmarkChange c;
  c.landmark = RowToLandmark(s);
  c.revision = c.landmark.revision;
  c.kind = static_cast<LandmarkChange::Kind>(s.Int(9));
  c.time_ms = s.Int(10);
  return c;
}

}  // namespace

absl::StatusOr<std::unique_ptr<SqliteLandmarkStore>> SqliteLandmarkStore::Open(const std::string& path) {
  sqlite3* db = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                                 nullptr);
  if (rc != SQLITE_OK) {
    std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    return absl::UnavailableError(absl::StrCat("cannot open landmark store '", path, "': ", msg));
  }
  std::unique_ptr<SqliteLandmarkStore> store(new SqliteLandmarkStore(db, path));
  absl::MutexLock lock(&store->mu_);
  sqlite3_busy_timeout(db, 5000);
  for (const char* pragma : {"PRAGMA journal_mode=WAL", "PRAGMA synchronous=FULL", "PRAGMA foreign_keys=ON"}) {
    if (auto s = Exec(db, pragma); !s.ok()) {
      return absl::UnavailableError(absl::StrCat("landmark store '", path, "' is not usable: ", s.message()));
    }
  }
  if (auto s = store->Migrate(); !s.ok()) {
    return absl::FailedPreconditionError(absl::StrCat("landmark store '", path, "': ", s.message()));
  }
  return store;
}

SqliteLandmarkStore::~SqliteLandmarkStore() {
  absl::MutexLock lock(&mu_);
  sqlite3_close(db_);
}

absl::Status SqliteLandmarkStore::Migrate() {
  Stmt v(db_, "PRAGMA user_version");
  if (auto s = v.ok(); !s.ok()) return s;
  if (v.Step() != SQLITE_ROW) return absl::InternalError("cannot read schema version (not a SQLite database?)");
  const int version = static_cast<int>(v.Int(0));
  if (version > kSchemaVersion) {
    return absl::FailedPreconditionError(absl::StrCat("schema version ", version, " is newer than this build's ",
                                                      kSchemaVersion, "; upgrade altpilot"));
  }
  for (int i = version; i < kSchemaVersion; ++i) {
    Transaction tx(db_);
    if (!tx.begun().ok()) return tx.begun();
    if (auto s = Exec(db_, kMigrations[i]); !s.ok()) return s;
    if (auto s = Exec(db_, absl::StrCat("PRAGMA user_version=", i + 1).c_str()); !s.ok()) return s;
    if (auto s = tx.Commit(); !s.ok()) return s;
  }
  return absl::OkStatus();
}

absl::StatusOr<std::optional<Landmark>> SqliteLandmarkStore::FindLocked(const std::string& column,
                                                                        const std::string& value) const {
  Stmt s(db_, absl::StrCat("SELECT ", kColumns, " FROM landmarks WHERE ", column, " = ?1").c_str());
  if (auto st = s.ok(); !st.ok()) return st;
  s.Bind(1, value);
  const int rc = s.Step();
  if (rc == SQLITE_ROW) return std::optional<Landmark>(RowToLandmark(s));
  if (rc == SQLITE_DONE) return std::optional<Landmark>();
  return s.Error(rc);
}

absl::StatusOr<Landmark> SqliteLandmarkStore::GetLocked(const std::string& id) const {
  auto found = FindLocked("id", id);
  if (!found.ok()) return found.status();
  if (!found->has_value()) return absl::NotFoundError(absl::StrCat("no landmark with id '", id, "'"));
  return **found;
}

absl::StatusOr<LandmarkChange> SqliteLandmarkStore::WriteLocked(LandmarkChange::Kind kind, Landmark lm) {
  const int64_t now = internal::NowMs();
  if (kind == LandmarkChange::Kind::kCreated) lm.created_ms = now;
  lm.updated_ms = now;
  Stmt log(db_,
           "INSERT INTO changes (kind, time_ms, id, lat, lon, tag, source, osm_ref, created_ms, updated_ms) "
           "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)");
  if (auto s = log.ok(); !s.ok()) return s;
  log.Bind(1, static_cast<int64_t>(kind)).Bind(2, now).Bind(3, lm.id).Bind(4, lm.position.lat).Bind(5, lm.position.lon);
  log.Bind(6, lm.tag).Bind(7, std::string(LandmarkSourceName(lm.source))).BindOptional(8, lm.osm_ref);
  log.Bind(9, lm.created_ms).Bind(10, lm.updated_ms);
  if (auto s = log.Run(); !s.ok()) return s;
  lm.revision = static_cast<uint64_t>(sqlite3_last_insert_rowid(db_));
  // Compaction: the landmark's earlier entries are superseded by this one.
  Stmt superseded(db_, "DELETE FROM changes WHERE id = ?1 AND revision < ?2");
  if (auto s = superseded.ok(); !s.ok()) return s;
  if (auto s = superseded.Bind(1, lm.id).Bind(2, static_cast<int64_t>(lm.revision)).Run(); !s.ok()) return s;

  if (kind == LandmarkChange::Kind::kDeleted) {
    Stmt del(db_, "DELETE FROM landmarks WHERE id = ?1");
    if (auto s = del.ok(); !s.ok()) return s;
    if (auto s = del.Bind(1, lm.id).Run(); !s.ok()) return s;
  } else {
    Stmt up(db_,
            "INSERT INTO landmarks (id, lat, lon, tag, source, osm_ref, created_ms, updated_ms, revision) "
            "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9) ON CONFLICT(id) DO UPDATE SET lat = excluded.lat, "
            "lon = excluded.lon, tag = excluded.tag, updated_ms = excluded.updated_ms, revision = excluded.revision");
    if (auto s = up.ok(); !s.ok()) return s;
    up.Bind(1, lm.id).Bind(2, lm.position.lat).Bind(3, lm.position.lon).Bind(4, lm.tag);
    up.Bind(5, std::string(LandmarkSourceName(lm.source))).BindOptional(6, lm.osm_ref);
    up.Bind(7, lm.created_ms).Bind(8, lm.updated_ms).Bind(9, static_cast<int64_t>(lm.revision));
    if (auto s = up.Run(); !s.ok()) return s;
    if (kind == LandmarkChange::Kind::kUpdated) {
      Stmt drop(db_, "DELETE FROM features WHERE id = ?1");
      if (auto s = drop.ok(); !s.ok()) return s;
      if (auto s = drop.Bind(1, lm.id).Run(); !s.ok()) return s;
    }
  }
  return LandmarkChange{kind, lm.revision, lm, now};
}

absl::StatusOr<LandmarkChange> SqliteLandmarkStore::Create(const Landmark& input) {
  Landmark lm = input;
  lm.tag = NormalizeTag(lm.tag);
  if (auto s = ValidateLandmark(lm); !s.ok()) return s;
  absl::MutexLock lock(&mu_);
  Transaction tx(db_);
  if (!tx.begun().ok()) return tx.begun();
  if (lm.id.empty()) {
    lm.id = internal::NewLandmarkId();
  } else {
    auto existing = FindLocked("id", lm.id);
    if (!existing.ok()) return existing.status();
    if (existing->has_value()) return absl::AlreadyExistsError(absl::StrCat("landmark '", lm.id, "' already exists"));
  }
  if (!lm.osm_ref.empty()) {
    auto existing = FindLocked("osm_ref", lm.osm_ref);
    if (!existing.ok()) return existing.status();
    if (existing->has_value()) {
      return absl::AlreadyExistsError(
          absl::StrCat("a landmark for ", lm.osm_ref, " already exists: '", (*existing)->id, "'"));
    }
  }
  auto change = WriteLocked(LandmarkChange::Kind::kCreated, lm);
  if (!change.ok()) return change.status();
  if (auto s = tx.Commit(); !s.ok()) return s;
  return change;
}

absl::StatusOr<Landmark> SqliteLandmarkStore::Get(const std::string& id) const {
  absl::MutexLock lock(&mu_);
  return GetLocked(id);
}

absl::StatusOr<LandmarkChange> SqliteLandmarkStore::Update(const Landmark& input) {
  Landmark lm = input;
  lm.tag = NormalizeTag(lm.tag);
  if (auto s = ValidateLandmark(lm); !s.ok()) return s;
  absl::MutexLock lock(&mu_);
  Transaction tx(db_);
  if (!tx.begun().ok()) return tx.begun();
  auto existing = GetLocked(lm.id);
  if (!existing.ok()) return existing.status();
  Landmark merged = *existing;
  merged.tag = lm.tag;
  merged.position = lm.position;
  auto change = WriteLocked(LandmarkChange::Kind::kUpdated, merged);
  if (!change.ok()) return change.status();
  if (auto s = tx.Commit(); !s.ok()) return s;
  return change;
}

absl::StatusOr<LandmarkChange> SqliteLandmarkStore::Delete(const std::string& id) {
  absl::MutexLock lock(&mu_);
  Transaction tx(db_);
  if (!tx.begun().ok()) return tx.begun();
  auto existing = GetLocked(id);
  if (!existing.ok()) return existing.status();
  auto change = WriteLocked(LandmarkChange::Kind::kDeleted, *existing);
  if (!change.ok()) return change.status();
  if (auto s = tx.Commit(); !s.ok()) return s;
  return change;
}

absl::StatusOr<std::vector<Landmark>> SqliteLandmarkStore::List(const std::optional<LatLonBox>& box,
                                                                size_t limit) const {
  if (box) {
    if (auto s = ValidateBox(*box); !s.ok()) return s;
  }
  std::string sql = absl::StrCat("SELECT ", kColumns, " FROM landmarks");
  if (box) sql += " WHERE lat BETWEEN ?1 AND ?2 AND lon BETWEEN ?3 AND ?4";
  sql += " ORDER BY id";
  if (limit > 0) absl::StrAppend(&sql, " LIMIT ", limit);
  absl::MutexLock lock(&mu_);
  Stmt s(db_, sql.c_str());
  if (auto st = s.ok(); !st.ok()) return st;
  if (box) s.Bind(1, box->min.lat).Bind(2, box->max.lat).Bind(3, box->min.lon).Bind(4, box->max.lon);
  std::vector<Landmark> out;
  int rc;
  while ((rc = s.Step()) == SQLITE_ROW) out.push_back(RowToLandmark(s));
  if (rc != SQLITE_DONE) return s.Error(rc);
  return out;
}

absl::StatusOr<std::vector<LandmarkChange>> SqliteLandmarkStore::Upsert(const std::vector<Landmark>& input) {
  std::vector<Landmark> lms = input;
  for (auto& lm : lms) {
    lm.tag = NormalizeTag(lm.tag);
    if (auto s = ValidateLandmark(lm); !s.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("landmark ", lm.osm_ref.empty() ? lm.id : lm.osm_ref, ": ", s.message()));
    }
  }
  absl::MutexLock lock(&mu_);
  Transaction tx(db_);
  if (!tx.begun().ok()) return tx.begun();
  std::vector<LandmarkChange> changes;
  for (Landmark lm : lms) {
    std::optional<Landmark> existing;
    if (!lm.id.empty()) {
      auto f = FindLocked("id", lm.id);
      if (!f.ok()) return f.status();
      existing = *f;
    }
    if (!existing && !lm.osm_ref.empty()) {
      auto f = FindLocked("osm_ref", lm.osm_ref);
      if (!f.ok()) return f.status();
      existing = *f;
    }
    LandmarkChange::Kind kind = LandmarkChange::Kind::kCreated;
    std::optional<Landmark> target = internal::UpsertResult(existing, lm, &kind);
    if (!target) continue;  // unchanged
    lm = std::move(*target);
    auto change = WriteLocked(kind, lm);
    if (!change.ok()) return change.status();
    changes.push_back(*change);
  }
  if (auto s = tx.Commit(); !s.ok()) return s;
  return changes;
}

absl::StatusOr<std::vector<LandmarkChange>> SqliteLandmarkStore::ChangesSince(uint64_t after, size_t limit) const {
  std::string sql =
      "SELECT id, lat, lon, tag, source, osm_ref, created_ms, updated_ms, revision, kind, time_ms FROM changes "
      "WHERE revision > ?1 ORDER BY revision";
  if (limit > 0) absl::StrAppend(&sql, " LIMIT ", limit);
  absl::MutexLock lock(&mu_);
  Stmt s(db_, sql.c_str());
  if (auto st = s.ok(); !st.ok()) return st;
  s.Bind(1, static_cast<int64_t>(after));
  std::vector<LandmarkChange> out;
  int rc;
  while ((rc = s.Step()) == SQLITE_ROW) out.push_back(RowToChange(s));
  if (rc != SQLITE_DONE) return s.Error(rc);
  return out;
}

absl::StatusOr<std::optional<LandmarkChange>> SqliteLandmarkStore::LastChange(const std::string& id) const {
  absl::MutexLock lock(&mu_);
  Stmt s(db_,
         "SELECT id, lat, lon, tag, source, osm_ref, created_ms, updated_ms, revision, kind, time_ms FROM changes "
         "WHERE id = ?1 ORDER BY revision DESC LIMIT 1");
  if (auto st = s.ok(); !st.ok()) return st;
  s.Bind(1, id);
  const int rc = s.Step();
  if (rc == SQLITE_DONE) return std::optional<LandmarkChange>();
  if (rc != SQLITE_ROW) return s.Error(rc);
  return std::optional<LandmarkChange>(RowToChange(s));
}

uint64_t SqliteLandmarkStore::Revision() const {
  absl::MutexLock lock(&mu_);
  Stmt s(db_, "SELECT COALESCE(MAX(revision), 0) FROM changes");
  return s.ok().ok() && s.Step() == SQLITE_ROW ? static_cast<uint64_t>(s.Int(0)) : 0;
}

absl::StatusOr<size_t> SqliteLandmarkStore::Count() const {
  absl::MutexLock lock(&mu_);
  Stmt s(db_, "SELECT COUNT(*) FROM landmarks");
  if (auto st = s.ok(); !st.ok()) return st;
  const int rc = s.Step();
  if (rc != SQLITE_ROW) return s.Error(rc);
  return static_cast<size_t>(s.Int(0));
}

absl::Status SqliteLandmarkStore::PutFeatures(const std::string& encoder_key,
                                              const std::vector<std::pair<std::string, std::vector<float>>>& features) {
  absl::MutexLock lock(&mu_);
  Transaction tx(db_);
  if (!tx.begun().ok()) return tx.begun();
  Stmt s(db_, "INSERT OR REPLACE INTO features (id, encoder, vec) SELECT ?1, ?2, ?3 WHERE EXISTS "
              "(SELECT 1 FROM landmarks WHERE id = ?1)");
  if (auto st = s.ok(); !st.ok()) return st;
  for (const auto& [id, vec] : features) {
    s.Reset();
    s.Bind(1, id).Bind(2, encoder_key).BindBlob(3, vec.data(), vec.size() * sizeof(float));
    if (auto st = s.Run(); !st.ok()) return st;
  }
  return tx.Commit();
}

absl::StatusOr<std::unordered_map<std::string, std::vector<float>>> SqliteLandmarkStore::GetFeatures(
    const std::string& encoder_key) const {
  absl::MutexLock lock(&mu_);
  Stmt s(db_, "SELECT id, vec FROM features WHERE encoder = ?1");
  if (auto st = s.ok(); !st.ok()) return st;
  s.Bind(1, encoder_key);
  std::unordered_map<std::string, std::vector<float>> out;
  int rc;
  while ((rc = s.Step()) == SQLITE_ROW) out[s.Text(0)] = s.Floats(1);
  if (rc != SQLITE_DONE) return s.Error(rc);
  return out;
}

absl::StatusOr<bool> SqliteLandmarkStore::PutEvidence(const std::string& key, const std::string& body,
                                                      uint64_t revision) {
  absl::MutexLock lock(&mu_);
  Stmt s(db_, "INSERT INTO audit_evidence (batch_key, revision, body) VALUES (?1, ?2, ?3) ON CONFLICT DO NOTHING");
  if (auto st = s.ok(); !st.ok()) return st;
  s.Bind(1, key).Bind(2, static_cast<int64_t>(revision)).Bind(3, body);
  if (auto st = s.Run(); !st.ok()) return st;
  return sqlite3_changes(db_) > 0;
}

absl::StatusOr<std::vector<std::pair<std::string, uint64_t>>> SqliteLandmarkStore::ListEvidence() const {
  absl::MutexLock lock(&mu_);
  Stmt s(db_, "SELECT body, revision FROM audit_evidence ORDER BY seq");
  if (auto st = s.ok(); !st.ok()) return st;
  std::vector<std::pair<std::string, uint64_t>> out;
  for (int rc = s.Step();; rc = s.Step()) {
    if (rc == SQLITE_DONE) break;
    if (rc != SQLITE_ROW) return s.Error(rc);
    out.emplace_back(s.Text(0), static_cast<uint64_t>(s.Int(1)));
  }
  return out;
}

absl::Status SqliteLandmarkStore::PutDecision(const FindingDecision& d) {
  absl::MutexLock lock(&mu_);
  Stmt s(db_,
         "INSERT INTO audit_decisions (finding_id, status, decided_by, revision, time_ms) VALUES (?1, ?2, ?3, ?4, ?5) "
         "ON CONFLICT (finding_id) DO UPDATE SET status = excluded.status, decided_by = excluded.decided_by, "
         "revision = excluded.revision, time_ms = excluded.time_ms");
  if (auto st = s.ok(); !st.ok()) return st;
  s.Bind(1, d.finding_id).Bind(2, std::string(FindingStatusName(d.status))).Bind(3, d.by);
  s.Bind(4, static_cast<int64_t>(d.revision)).Bind(5, d.time_ms);
  return s.Run();
}

absl::StatusOr<std::vector<FindingDecision>> SqliteLandmarkStore::ListDecisions() const {
  absl::MutexLock lock(&mu_);
  Stmt s(db_, "SELECT finding_id, status, decided_by, revision, time_ms FROM audit_decisions ORDER BY finding_id");
  if (auto st = s.ok(); !st.ok()) return st;
  std::vector<FindingDecision> out;
  for (int rc = s.Step();; rc = s.Step()) {
    if (rc == SQLITE_DONE) break;
    if (rc != SQLITE_ROW) return s.Error(rc);
    FindingDecision d;
    d.finding_id = s.Text(0);
    d.status = ParseFindingStatus(s.Text(1));
    d.by = s.Text(2);
    d.revision = static_cast<uint64_t>(s.Int(3));
    d.time_ms = s.Int(4);
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace altpilot::map

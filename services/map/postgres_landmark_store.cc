#include "services/map/postgres_landmark_store.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <limits>
#include <random>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "common/status_macros.h"
#include "services/map/internal/pg_connection.h"
#include "services/map/internal/store_rules.h"

namespace altpilot::map {
namespace {

using internal::PgExec;
using internal::PgNum;
using internal::PgParams;
using internal::PgQuery;
using internal::PgResult;
using internal::PgText;

constexpr int kSchemaVersion = 3;
// pg_advisory_xact_lock key that serializes schema migrations ("altplmk1").
constexpr int64_t kMigrationLockKey = 0x616c74706c6d6b31;

// Migrations, applied in order; migration i takes the schema from version i to i + 1. Ids use the
// "C" collation so ORDER BY id is bytewise, as in SQLite.
constexpr const char* kMigrations[] = {
    R"sql(
    CREATE TABLE store_revision (
      singleton boolean PRIMARY KEY DEFAULT true CHECK (singleton),
      revision bigint NOT NULL);
    INSERT INTO store_revision (singleton, revision) VALUES (true, 0);
    CREATE TABLE landmarks (
      id text COLLATE "C" PRIMARY KEY,
      lat double precision NOT NULL, lon double precision NOT NULL,
      tag text NOT NULL, source text NOT NULL, osm_ref text,
      created_ms bigint NOT NULL, updated_ms bigint NOT NULL, revision bigint NOT NULL);
    CREATE UNIQUE INDEX landmarks_osm_ref ON landmarks (osm_ref) WHERE osm_ref IS NOT NULL;
    CREATE INDEX landmarks_lat_lon ON landmarks (lat, lon);
    CREATE TABLE changes (
      revision bigint PRIMARY KEY,
      kind smallint NOT NULL, time_ms bigint NOT NULL,
      id text COLLATE "C" NOT NULL, lat double precision NOT NULL, lon double precision NOT NULL,
      tag text NOT NULL, source text NOT NULL, osm_ref text,
      created_ms bigint NOT NULL, updated_ms bigint NOT NULL);
    CREATE TABLE features (
      id text COLLATE "C" NOT NULL REFERENCES landmarks (id) ON DELETE CASCADE,
      encoder text NOT NULL,
      vec bytea NOT NULL,
      PRIMARY KEY (id, encoder));
    )sql",
    // 2: the change log keeps one entry per landmark, its latest (deletions as tombstones), so
    // its size is bounded by the landmarks ever stored, not by the writes.
    R"sql(
    CREATE INDEX changes_id ON changes (id);
    DELETE FROM changes WHERE revision NOT IN (SELECT MAX(revision) FROM changes GROUP BY id);
    )sql",
    // 3: the landmark audit's evidence log and the decisions about its findings.
    R"sql(
    CREATE TABLE audit_evidence (
      seq bigserial PRIMARY KEY,
      batch_key text COLLATE "C" NOT NULL UNIQUE,
      revision bigint NOT NULL,
      body text NOT NULL);
    CREATE TABLE audit_decisions (
      finding_id text COLLATE "C" PRIMARY KEY,
      status text NOT NULL, decided_by text NOT NULL,
      revision bigint NOT NULL, time_ms bigint NOT NULL);
    )sql",
};
static_assert(sizeof(kMigrations) / sizeof(kMigrations[0]) == kSchemaVersion);

#define ALTPILOT_LANDMARK_COLUMNS "id, lat, lon, tag, source, osm_ref, created_ms, updated_ms, revision"

Landmark RowToLandmark(const PGresult* r, int row) {
  Landmark lm;
  lm.id = PgText(r, row, 0);
  lm.position = {PgNum<double>(r, row, 1), PgNum<double>(r, row, 2)};
  lm.tag = PgText(r, row, 3);
  lm.source = ParseLandmarkSource(PgText(r, row, 4)).value_or(LandmarkSource::kUser);
  lm.osm_ref = PgText(r, row, 5);
  lm.created_ms = PgNum<int64_t>(r, row, 6);
  lm.updated_ms = PgNum<int64_t>(r, row, 7);
  lm.revision = PgNum<uint64_t>(r, row, 8);
  return lm;
}

// A row of the change log: the landmark columns, then kind and time_ms.
LandmarkChange RowToChange(const PGresult* r, int row) {
  LandmarkChange c;
  c.landmark = RowToLandmark(r, row);
  c.revision = c.landmark.revision;
  c.kind = static_cast<LandmarkChange::Kind>(PgNum<int>(r, row, 9));
  c.time_ms = PgNum<int64_t>(r, row, 10);
  return c;
}

// Text parameters are C strings, so an id with a NUL byte cannot name any stored row.
bool HasNul(const std::string& s) { return s.find('\0') != std::string::npos; }

absl::StatusOr<std::optional<Landmark>> Find(PGconn* c, const char* sql, const std::string& value) {
  ALTPILOT_ASSIGN_OR_RETURN(PgResult r, PgQuery(c, sql, PgParams().Text(value)));
  if (PQntuples(r.get()) == 0) return std::optional<Landmark>();
  return std::optional<Landmark>(RowToLandmark(r.get(), 0));
}
constexpr const char* kById = "SELECT " ALTPILOT_LANDMARK_COLUMNS " FROM landmarks WHERE id = $1";
constexpr const char* kByOsmRef = "SELECT " ALTPILOT_LANDMARK_COLUMNS " FROM landmarks WHERE osm_ref = $1";

absl::StatusOr<Landmark> GetById(PGconn* c, const std::string& id) {
  if (HasNul(id)) return absl::NotFoundError("no landmark with an id containing a NUL byte");
  ALTPILOT_ASSIGN_OR_RETURN(std::optional<Landmark> lm, Find(c, kById, id));
  if (!lm) return absl::NotFoundError(absl::StrCat("no landmark with id '", id, "'"));
  return *lm;
}

// Takes the store-wide write lock (the counter row, until COMMIT/ROLLBACK); returns the revision.
absl::StatusOr<uint64_t> LockRevision(PGconn* c) {
  ALTPILOT_ASSIGN_OR_RETURN(PgResult r, PgQuery(c, "SELECT revision FROM store_revision FOR UPDATE"));
  if (PQntuples(r.get()) != 1)
    return absl::DataLossError("PostgreSQL landmark store: the store_revision row is missing");
  return PgNum<uint64_t>(r.get(), 0, 0);
}

absl::Status SetRevision(PGconn* c, uint64_t revision) {
  return PgQuery(c, "UPDATE store_revision SET revision = $1", PgParams().Int(static_cast<int64_t>(revision))).status();
}

// Inside a write transaction holding LockRevision: the change-log entry and the row.
absl::StatusOr<LandmarkChange> WriteChange(PGconn* c, LandmarkChange::Kind kind, Landmark lm, uint64_t revision) {
  const int64_t now = internal::NowMs();
  if (kind == LandmarkChange::Kind::kCreated) lm.created_ms = now;
  lm.updated_ms = now;
  lm.revision = revision;
  const std::string source(LandmarkSourceName(lm.source));
  PgParams log;
  log.Int(static_cast<int64_t>(revision)).Int(static_cast<int64_t>(kind)).Int(now).Text(lm.id);
  log.Double(lm.position.lat).Double(lm.position.lon).Text(lm.tag).Text(source).OptionalText(lm.osm_ref);
  log.Int(lm.created_ms).Int(lm.updated_ms);
  if (auto r = PgQuery(c,
                       "INSERT INTO changes (revision, kind, time_ms, id, lat, lon, tag, source, osm_ref, created_ms, "
                       "updated_ms) VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11)",
                       log);
      !r.ok()) {
    return r.status();
  }
  // Compaction: the landmark's earlier entries are superseded by this one.
  if (auto r = PgQuery(c, "DELETE FROM changes WHERE id = $1 AND revision < $2",
                       PgParams().Text(lm.id).Int(static_cast<int64_t>(revision)));
      !r.ok()) {
    return r.status();
  }
  if (kind == LandmarkChange::Kind::kDeleted) {
    if (auto r = PgQuery(c, "DELETE FROM landmarks WHERE id = $1", PgParams().Text(lm.id)); !r.ok()) return r.status();
    return LandmarkChange{kind, revision, lm, now};
  }
  PgParams row;
  row.Text(lm.id).Double(lm.position.lat).Double(lm.position.lon).Text(lm.tag).Text(source).OptionalText(lm.osm_ref);
  row.Int(lm.created_ms).Int(lm.updated_ms).Int(static_cast<int64_t>(revision));
  if (auto r =
          PgQuery(c,
                  "INSERT INTO landmarks (" ALTPILOT_LANDMARK_COLUMNS ") VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9) "
                  "ON CONFLICT (id) DO UPDATE SET lat = EXCLUDED.lat, lon = EXCLUDED.lon, tag = EXCLUDED.tag, "
                  "updated_ms = EXCLUDED.updated_ms, revision = EXCLUDED.revision",
                  row);
      !r.ok()) {
    return r.status();
  }
  if (kind == LandmarkChange::Kind::kUpdated) {
    if (auto r = PgQuery(c, "DELETE FROM features WHERE id = $1", PgParams().Text(lm.id)); !r.ok()) return r.status();
  }
  return LandmarkChange{kind, revision, lm, now};
}

}  // namespace

absl::StatusOr<std::unique_ptr<PostgresLandmarkStore>> PostgresLandmarkStore::Open(
    const std::string& conninfo, const PostgresStoreOptions& options) {
  if (options.connect_timeout_s < 1 || options.max_attempts < 1) {
    return absl::InvalidArgumentError("PostgresStoreOptions: connect_timeout_s and max_attempts must be >= 1");
  }
  auto db = internal::PgConnection::Open(conninfo, options.connect_timeout_s);
  if (!db.ok()) {
    return absl::Status(db.status().code(), absl::StrCat("landmark store: ", db.status().message()));
  }
  std::unique_ptr<PostgresLandmarkStore> store(new PostgresLandmarkStore(std::move(*db), options));
  absl::MutexLock lock(&store->mu_);
  if (auto s = store->Migrate(); !s.ok()) {
    return absl::Status(s.code(), absl::StrCat("PostgreSQL landmark store (", store->target(), "): ", s.message()));
  }
  return store;
}

PostgresLandmarkStore::PostgresLandmarkStore(std::unique_ptr<internal::PgConnection> db,
                                             const PostgresStoreOptions& options)
    : db_(std::move(db)), options_(options) {}

PostgresLandmarkStore::~PostgresLandmarkStore() = default;

const std::string& PostgresLandmarkStore::target() const { return db_->target(); }

absl::Status PostgresLandmarkStore::Migrate() {
  PGconn* const c = db_->get();
  for (bool done = false; !done;) {
    auto status = db_->InTransaction(options_.max_attempts, [&]() -> absl::Status {
      done = false;
      if (auto r = PgQuery(c, "SELECT pg_advisory_xact_lock($1)", PgParams().Int(kMigrationLockKey)); !r.ok()) {
        return r.status();
      }
      if (auto s = PgExec(c,
                          "CREATE TABLE IF NOT EXISTS schema_migrations (version integer PRIMARY KEY, "
                          "applied_at timestamptz NOT NULL DEFAULT now())");
          !s.ok()) {
        return s;
      }
      ALTPILOT_ASSIGN_OR_RETURN(PgResult r, PgQuery(c, "SELECT COALESCE(MAX(version), 0) FROM schema_migrations"));
      const int version = PgNum<int>(r.get(), 0, 0);
      if (version > kSchemaVersion) {
        return absl::FailedPreconditionError(absl::StrCat("schema version ", version, " is newer than this build's ",
                                                          kSchemaVersion, "; upgrade altpilot"));
      }
      if (version == kSchemaVersion) {
        done = true;
        return absl::OkStatus();
      }
      if (auto s = PgExec(c, kMigrations[version]); !s.ok()) {
        return absl::Status(
            s.code(),
            absl::StrCat("migration to schema version ", version + 1, " failed: ", s.message(),
                         absl::IsPermissionDenied(s) ? " (the user needs "
                                                       "CREATE on the schema, or let the database owner start first)"
                                                     : ""));
      }
      return PgQuery(c, "INSERT INTO schema_migrations (version) VALUES ($1)", PgParams().Int(version + 1)).status();
    });
    if (!status.ok()) return status;
  }
  return absl::OkStatus();
}

absl::StatusOr<LandmarkChange> PostgresLandmarkStore::Create(const Landmark& input) {
  Landmark lm = input;
  lm.tag = NormalizeTag(lm.tag);
  if (auto s = ValidateLandmark(lm); !s.ok()) return s;
  if (HasNul(lm.id)) return absl::InvalidArgumentError("landmark id must not contain NUL bytes");
  absl::MutexLock lock(&mu_);
  LandmarkChange change;
  auto s = db_->InTransaction(options_.max_attempts, [&]() -> absl::Status {
    ALTPILOT_ASSIGN_OR_RETURN(const uint64_t revision, LockRevision(db_->get()));
    Landmark row = lm;
    if (row.id.empty()) {
      row.id = internal::NewLandmarkId();
    } else {
      ALTPILOT_ASSIGN_OR_RETURN(const std::optional<Landmark> existing, Find(db_->get(), kById, row.id));
      if (existing) return absl::AlreadyExistsError(absl::StrCat("landmark '", row.id, "' already exists"));
    }
    if (!row.osm_ref.empty()) {
      ALTPILOT_ASSIGN_OR_RETURN(const std::optional<Landmark> existing, Find(db_->get(), kByOsmRef, row.osm_ref));
      if (existing) {
        return absl::AlreadyExistsError(
            absl::StrCat("a landmark for ", row.osm_ref, " already exists: '", existing->id, "'"));
      }
    }
    ALTPILOT_ASSIGN_OR_RETURN(change, WriteChange(db_->get(), LandmarkChange::Kind::kCreated, row, revision + 1));
    return SetRevision(db_->get(), revision + 1);
  });
  if (!s.ok()) return s;
  return change;
}

absl::StatusOr<Landmark> PostgresLandmarkStore::Get(const std::string& id) const {
  absl::MutexLock lock(&mu_);
  absl::StatusOr<Landmark> out;
  if (auto s = db_->Read([&] { return (out = GetById(db_->get(), id)).status(); }); !s.ok()) return s;
  return out;
}

absl::StatusOr<LandmarkChange> PostgresLandmarkStore::Update(const Landmark& input) {
  Landmark lm = input;
  lm.tag = NormalizeTag(lm.tag);
  if (auto s = ValidateLandmark(lm); !s.ok()) return s;
  absl::MutexLock lock(&mu_);
  LandmarkChange change;
  auto s = db_->InTransaction(options_.max_attempts, [&]() -> absl::Status {
    ALTPILOT_ASSIGN_OR_RETURN(const uint64_t revision, LockRevision(db_->get()));
    ALTPILOT_ASSIGN_OR_RETURN(Landmark merged, GetById(db_->get(), lm.id));
    merged.tag = lm.tag;
    merged.position = lm.position;
    ALTPILOT_ASSIGN_OR_RETURN(change, WriteChange(db_->get(), LandmarkChange::Kind::kUpdated, merged, revision + 1));
    return SetRevision(db_->get(), revision + 1);
  });
  if (!s.ok()) return s;
  return change;
}

absl::StatusOr<LandmarkChange> PostgresLandmarkStore::Delete(const std::string& id) {
  absl::MutexLock lock(&mu_);
  LandmarkChange change;
  auto s = db_->InTransaction(options_.max_attempts, [&]() -> absl::Status {
    ALTPILOT_ASSIGN_OR_RETURN(const uint64_t revision, LockRevision(db_->get()));
    ALTPILOT_ASSIGN_OR_RETURN(Landmark existing, GetById(db_->get(), id));
    ALTPILOT_ASSIGN_OR_RETURN(change, WriteChange(db_->get(), LandmarkChange::Kind::kDeleted, existing, revision + 1));
    return SetRevision(db_->get(), revision + 1);
  });
  if (!s.ok()) return s;
  return change;
}

absl::StatusOr<std::vector<Landmark>> PostgresLandmarkStore::List(const std::optional<LatLonBox>& box,
                                                                  size_t limit) const {
  PgParams params;
  if (box) {
    if (auto s = ValidateBox(*box); !s.ok()) return s;
    params.Double(box->min.lat).Double(box->max.lat).Double(box->min.lon).Double(box->max.lon);
  }
  limit > 0 ? params.Int(static_cast<int64_t>(limit)) : params.Null();  // LIMIT NULL = no limit
  const char* sql = box ? "SELECT " ALTPILOT_LANDMARK_COLUMNS
                          " FROM landmarks "
                          "WHERE lat BETWEEN $1 AND $2 AND lon BETWEEN $3 AND $4 ORDER BY id LIMIT $5"
                        : "SELECT " ALTPILOT_LANDMARK_COLUMNS " FROM landmarks ORDER BY id LIMIT $1";
  absl::MutexLock lock(&mu_);
  std::vector<Landmark> out;
  auto s = db_->Read([&]() -> absl::Status {
    ALTPILOT_ASSIGN_OR_RETURN(PgResult r, PgQuery(db_->get(), sql, params));
    out.clear();
    for (int i = 0; i < PQntuples(r.get()); ++i) out.push_back(RowToLandmark(r.get(), i));
    return absl::OkStatus();
  });
  if (!s.ok()) return s;
  return out;
}

absl::StatusOr<std::vector<LandmarkChange>> PostgresLandmarkStore::Upsert(const std::vector<Landmark>& input) {
  std::vector<Landmark> lms = input;
  for (auto& lm : lms) {
    lm.tag = NormalizeTag(lm.tag);
    absl::Status s = ValidateLandmark(lm);
    if (s.ok() && HasNul(lm.id)) s = absl::InvalidArgumentError("landmark id must not contain NUL bytes");
    if (!s.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("landmark ", lm.osm_ref.empty() ? lm.id : lm.osm_ref, ": ", s.message()));
    }
  }
  absl::MutexLock lock(&mu_);
  std::vector<LandmarkChange> changes;
  auto s = db_->InTransaction(options_.max_attempts, [&]() -> absl::Status {
    changes.clear();
    ALTPILOT_ASSIGN_OR_RETURN(const uint64_t first, LockRevision(db_->get()));
    uint64_t revision = first;
    for (Landmark lm : lms) {
      std::optional<Landmark> existing;
      if (!lm.id.empty()) {
        ALTPILOT_ASSIGN_OR_RETURN(existing, Find(db_->get(), kById, lm.id));
      }
      if (!existing && !lm.osm_ref.empty()) {
        ALTPILOT_ASSIGN_OR_RETURN(existing, Find(db_->get(), kByOsmRef, lm.osm_ref));
      }
      LandmarkChange::Kind kind = LandmarkChange::Kind::kCreated;
      std::optional<Landmark> target = internal::UpsertResult(existing, lm, &kind);
      if (!target) continue;  // unchanged
      lm = std::move(*target);
      ALTPILOT_ASSIGN_OR_RETURN(LandmarkChange change, WriteChange(db_->get(), kind, lm, ++revision));
      changes.push_back(std::move(change));
    }
    return revision == first ? absl::OkStatus() : SetRevision(db_->get(), revision);
  });
  if (!s.ok()) return s;
  return changes;
}

absl::StatusOr<std::vector<LandmarkChange>> PostgresLandmarkStore::ChangesSince(uint64_t after, size_t limit) const {
  PgParams params;
  params.Int(static_cast<int64_t>(std::min<uint64_t>(after, std::numeric_limits<int64_t>::max())));
  limit > 0 ? params.Int(static_cast<int64_t>(limit)) : params.Null();
  absl::MutexLock lock(&mu_);
  std::vector<LandmarkChange> out;
  auto s = db_->Read([&]() -> absl::Status {
    ALTPILOT_ASSIGN_OR_RETURN(PgResult r, PgQuery(db_->get(),
                                                  "SELECT " ALTPILOT_LANDMARK_COLUMNS ", kind, time_ms FROM changes "
                                                  "WHERE revision > $1 ORDER BY revision LIMIT $2",
                                                  params));
    out.clear();
    for (int i = 0; i < PQntuples(r.get()); ++i) out.push_back(RowToChange(r.get(), i));
    return absl::OkStatus();
  });
  if (!s.ok()) return s;
  return out;
}

absl::StatusOr<std::optional<LandmarkChange>> PostgresLandmarkStore::LastChange(const std::string& id) const {
  PgParams params;
  params.Text(id);
  absl::MutexLock lock(&mu_);
  std::optional<LandmarkChange> out;
  auto s = db_->Read([&]() -> absl::Status {
    ALTPILOT_ASSIGN_OR_RETURN(PgResult r, PgQuery(db_->get(),
                                                  "SELECT " ALTPILOT_LANDMARK_COLUMNS ", kind, time_ms FROM changes "
                                                  "WHERE id = $1 ORDER BY revision DESC LIMIT 1",
                                                  params));
    out.reset();
    if (PQntuples(r.get()) > 0) out = RowToChange(r.get(), 0);
    return absl::OkStatus();
  });
  if (!s.ok()) return s;
  return out;
}

uint64_t PostgresLandmarkStore::Revision() const {
  absl::MutexLock lock(&mu_);
  uint64_t revision = 0;
  db_->Read([&]() -> absl::Status {
       ALTPILOT_ASSIGN_OR_RETURN(PgResult r, PgQuery(db_->get(), "SELECT revision FROM store_revision"));
       revision = PQntuples(r.get()) == 1 ? PgNum<uint64_t>(r.get(), 0, 0) : 0;
       return absl::OkStatus();
     })
      .IgnoreError();
  return revision;
}

absl::StatusOr<size_t> PostgresLandmarkStore::Count() const {
  absl::MutexLock lock(&mu_);
  size_t count = 0;
  auto s = db_->Read([&]() -> absl::Status {
    ALTPILOT_ASSIGN_OR_RETURN(PgResult r, PgQuery(db_->get(), "SELECT COUNT(*) FROM landmarks"));
    count = PgNum<size_t>(r.get(), 0, 0);
    return absl::OkStatus();
  });
  if (!s.ok()) return s;
  return count;
}

absl::Status PostgresLandmarkStore::PutFeatures(
    const std::string& encoder_key, const std::vector<std::pair<std::string, std::vector<float>>>& features) {
  if (HasNul(encoder_key)) return absl::InvalidArgumentError("encoder key must not contain NUL bytes");
  absl::MutexLock lock(&mu_);
  return db_->InTransaction(options_.max_attempts, [&]() -> absl::Status {
    // The store lock orders this with a concurrent Delete, so the foreign-key check cannot fail.
    if (auto r = LockRevision(db_->get()); !r.ok()) return r.status();
    for (const auto& [id, vec] : features) {
      if (HasNul(id)) continue;  // names no landmark, like any unknown id
      PgParams p;
      p.Text(id).Text(encoder_key).Bytes(vec.data(), vec.size() * sizeof(float));
      if (auto r = PgQuery(db_->get(),
                           "INSERT INTO features (id, encoder, vec) SELECT $1::text, $2::text, $3::bytea "
                           "WHERE EXISTS (SELECT 1 FROM landmarks WHERE id = $1::text) "
                           "ON CONFLICT (id, encoder) DO UPDATE SET vec = EXCLUDED.vec",
                           p);
          !r.ok()) {
        return r.status();
      }
    }
    return absl::OkStatus();
  });
}

absl::StatusOr<std::unordered_map<std::string, std::vector<float>>> PostgresLandmarkStore::GetFeatures(
    const std::string& encoder_key) const {
  if (HasNul(encoder_key)) return absl::InvalidArgumentError("encoder key must not contain NUL bytes");
  absl::MutexLock lock(&mu_);
  std::unordered_map<std::string, std::vector<float>> out;
  auto s = db_->Read([&]() -> absl::Status {
    // Binary results: the id's UTF-8 bytes and the raw bytea.
    ALTPILOT_ASSIGN_OR_RETURN(PgResult r, PgQuery(db_->get(), "SELECT id, vec FROM features WHERE encoder = $1",
                                                  PgParams().Text(encoder_key), /*result_format=*/1));
    out.clear();
    for (int i = 0; i < PQntuples(r.get()); ++i) {
      std::vector<float> vec(static_cast<size_t>(PQgetlength(r.get(), i, 1)) / sizeof(float));
      if (!vec.empty()) std::memcpy(vec.data(), PQgetvalue(r.get(), i, 1), vec.size() * sizeof(float));
      out[PgText(r.get(), i, 0)] = std::move(vec);
    }
    return absl::OkStatus();
  });
  if (!s.ok()) return s;
  return out;
}

absl::StatusOr<bool> PostgresLandmarkStore::PutEvidence(const std::string& key, const std::string& body,
                                                        uint64_t revision) {
  if (HasNul(key) || HasNul(body)) return absl::InvalidArgumentError("evidence must not contain NUL bytes");
  absl::MutexLock lock(&mu_);
  bool inserted = false;
  auto s = db_->InTransaction(options_.max_attempts, [&]() -> absl::Status {
    ALTPILOT_ASSIGN_OR_RETURN(
        PgResult r, PgQuery(db_->get(),
                            "INSERT INTO audit_evidence (batch_key, revision, body) VALUES ($1, $2, $3) "
                            "ON CONFLICT (batch_key) DO NOTHING RETURNING seq",
                            PgParams().Text(key).Int(static_cast<int64_t>(revision)).Text(body)));
    inserted = PQntuples(r.get()) > 0;
    return absl::OkStatus();
  });
  if (!s.ok()) return s;
  return inserted;
}

absl::StatusOr<std::vector<std::pair<std::string, uint64_t>>> PostgresLandmarkStore::ListEvidence() const {
  absl::MutexLock lock(&mu_);
  std::vector<std::pair<std::string, uint64_t>> out;
  auto s = db_->Read([&]() -> absl::Status {
    ALTPILOT_ASSIGN_OR_RETURN(PgResult r, PgQuery(db_->get(), "SELECT body, revision FROM audit_evidence ORDER BY seq"));
    out.clear();
    for (int i = 0; i < PQntuples(r.get()); ++i) out.emplace_back(PgText(r.get(), i, 0), PgNum<uint64_t>(r.get(), i, 1));
    return absl::OkStatus();
  });
  if (!s.ok()) return s;
  return out;
}

absl::Status PostgresLandmarkStore::PutDecision(const FindingDecision& d) {
  if (HasNul(d.finding_id) || HasNul(d.by)) return absl::InvalidArgumentError("decision must not contain NUL bytes");
  absl::MutexLock lock(&mu_);
  return db_->InTransaction(options_.max_attempts, [&]() -> absl::Status {
    PgParams p;
    p.Text(d.finding_id).Text(std::string(FindingStatusName(d.status))).Text(d.by);
    p.Int(static_cast<int64_t>(d.revision)).Int(d.time_ms);
    return PgQuery(db_->get(),
                   "INSERT INTO audit_decisions (finding_id, status, decided_by, revision, time_ms) "
                   "VALUES ($1, $2, $3, $4, $5) ON CONFLICT (finding_id) DO UPDATE SET status = EXCLUDED.status, "
                   "decided_by = EXCLUDED.decided_by, revision = EXCLUDED.revision, time_ms = EXCLUDED.time_ms",
                   p)
        .status();
  });
}

absl::StatusOr<std::vector<FindingDecision>> PostgresLandmarkStore::ListDecisions() const {
  absl::MutexLock lock(&mu_);
  std::vector<FindingDecision> out;
  auto s = db_->Read([&]() -> absl::Status {
    ALTPILOT_ASSIGN_OR_RETURN(
        PgResult r, PgQuery(db_->get(), "SELECT finding_id, status, decided_by, revision, time_ms FROM audit_decisions "
                                        "ORDER BY finding_id"));
    out.clear();
    for (int i = 0; i < PQntuples(r.get()); ++i) {
      FindingDecision d;
      d.finding_id = PgText(r.get(), i, 0);
      d.status = ParseFindingStatus(PgText(r.get(), i, 1));
      d.by = PgText(r.get(), i, 2);
      d.revision = PgNum<uint64_t>(r.get(), i, 3);
      d.time_ms = PgNum<int64_t>(r.get(), i, 4);
      out.push_back(std::move(d));
    }
    return absl::OkStatus();
  });
  if (!s.ok()) return s;
  return out;
}

#undef ALTPILOT_LANDMARK_COLUMNS

}  // namespace altpilot::map

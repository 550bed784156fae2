#include "services/goal_gateway/goal_store.h"

#include <random>

#include <sqlite3.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace altpilot::goal_gateway {
namespace {

absl::Status Error(sqlite3* db, const std::string& what) {
  const int rc = sqlite3_errcode(db);
  const std::string msg = absl::StrCat("goal store: ", what, ": ", sqlite3_errmsg(db));
  if (rc == SQLITE_BUSY || rc == SQLITE_LOCKED) return absl::UnavailableError(msg + "; retry");
  return absl::InternalError(msg);
}

// Finalizes on scope exit.
struct Stmt {
  sqlite3_stmt* s = nullptr;
  ~Stmt() { sqlite3_finalize(s); }
};

constexpr char kSchema[] =
    "CREATE TABLE IF NOT EXISTS goals ("
    " id TEXT PRIMARY KEY, vehicle_id TEXT NOT NULL, mission_id TEXT NOT NULL, state INTEGER NOT NULL,"
    " created_ms INTEGER NOT NULL, payload BLOB NOT NULL)";
constexpr char kGoalsIndex[] = "CREATE INDEX IF NOT EXISTS goals_by_vehicle ON goals (vehicle_id, created_ms)";
constexpr char kMissionsSchema[] =
    "CREATE TABLE IF NOT EXISTS missions ("
    " vehicle_id TEXT NOT NULL, mission_id TEXT NOT NULL, ended_ms INTEGER NOT NULL, summary BLOB NOT NULL,"
    " history BLOB NOT NULL, PRIMARY KEY (vehicle_id, mission_id))";
constexpr char kMissionsIndex[] = "CREATE INDEX IF NOT EXISTS missions_by_end ON missions (vehicle_id, ended_ms)";

void BindText(sqlite3_stmt* s, int i, const std::string& v) {
  sqlite3_bind_text(s, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
}
void BindBlob(sqlite3_stmt* s, int i, const std::string& v) {
  sqlite3_bind_blob(s, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
}
std::string Text(sqlite3_stmt* s, int col) {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(s, col));
  return p ? std::string(p, sqlite3_column_bytes(s, col)) : std::string();
}
std::string Blob(sqlite3_stmt* s, int col) {
  const auto* p = static_cast<const char*>(sqlite3_column_blob(s, col));
  return p ? std::string(p, sqlite3_column_bytes(s, col)) : std::string();
}

StoredGoal GoalRow(sqlite3_stmt* s) {
  StoredGoal g;
  g.id = Text(s, 0);
  g.vehicle_id = Text(s, 1);
  g.mission_id = Text(s, 2);
  g.state = sqlite3_column_int(s, 3);
  g.created_ms = sqlite3_column_int64(s, 4);
  g.payload = Blob(s, 5);
  return g;
}

// The rows `sql` selects with (vehicle_id, limit) bound, each read by `row`.
template <typename T, typename Row>
absl::StatusOr<std::vector<T>> RowsOfVehicle(sqlite3* db, const char* sql, const std::string& vehicle_id, int limit,
                                             Row row, const char* what) {
  Stmt st;
  if (sqlite3_prepare_v2(db, sql, -1, &st.s, nullptr) != SQLITE_OK) return Error(db, "prepare");
  BindText(st.s, 1, vehicle_id);
  sqlite3_bind_int(st.s, 2, limit);
  std::vector<T> out;
  int rc;
  while ((rc = sqlite3_step(st.s)) == SQLITE_ROW) out.push_back(row(st.s));
  if (rc != SQLITE_DONE) return Error(db, absl::StrCat(what, vehicle_id));
  return out;
}

}  // namespace

std::string GoalStore::NewId() {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  return absl::StrFormat("g_%016x", rng());
}

absl::StatusOr<std::unique_ptr<GoalStore>> GoalStore::Open(const std::string& path) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX, nullptr) !=
      SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    return absl::UnavailableError(absl::StrCat("cannot open the goal store ", path, ": ", msg));
  }
  sqlite3_busy_timeout(db, 5000);
  for (const char* sql : {"PRAGMA journal_mode=WAL", "PRAGMA synchronous=FULL", kSchema, kGoalsIndex, kMissionsSchema,
                          kMissionsIndex}) {
    if (sqlite3_exec(db, sql, nullptr, nullptr, nullptr) != SQLITE_OK) {
      auto s = Error(db, absl::StrCat("opening ", path));
      sqlite3_close(db);
      return s;
    }
  }
  return std::unique_ptr<GoalStore>(new GoalStore(db));
}

GoalStore::~GoalStore() {
  absl::MutexLock lock(&mu_);
  sqlite3_close(db_);
}

absl::Status GoalStore::Put(const StoredGoal& g) {
  absl::MutexLock lock(&mu_);
  Stmt st;
  if (sqlite3_prepare_v2(db_, "INSERT OR REPLACE INTO goals VALUES (?, ?, ?, ?, ?, ?)", -1, &st.s, nullptr) != SQLITE_OK) {
    return Error(db_, "prepare");
  }
  BindText(st.s, 1, g.id);
  BindText(st.s, 2, g.vehicle_id);
  BindText(st.s, 3, g.mission_id);
  sqlite3_bind_int(st.s, 4, g.state);
  sqlite3_bind_int64(st.s, 5, g.created_ms);
  BindBlob(st.s, 6, g.payload);
  if (sqlite3_step(st.s) != SQLITE_DONE) return Error(db_, absl::StrCat("writing goal ", g.id));
  return absl::OkStatus();
}

absl::StatusOr<StoredGoal> GoalStore::Get(const std::string& id) const {
  absl::MutexLock lock(&mu_);
  Stmt st;
  if (sqlite3_prepare_v2(db_, "SELECT id, vehicle_id, mission_id, state, created_ms, payload FROM goals WHERE id = ?", -1,
                         &st.s, nullptr) != SQLITE_OK) {
    return Error(db_, "prepare");
  }
  BindText(st.s, 1, id);
  const int rc = sqlite3_step(st.s);
  if (rc == SQLITE_DONE) return absl::NotFoundError(absl::StrCat("unknown goal '", id, "'"));
  if (rc != SQLITE_ROW) return Error(db_, absl::StrCat("reading goal ", id));
  return GoalRow(st.s);
}

absl::StatusOr<int64_t> GoalStore::Count() const {
  absl::MutexLock lock(&mu_);
  Stmt st;
  if (sqlite3_prepare_v2(db_, "SELECT COUNT(*) FROM goals", -1, &st.s, nullptr) != SQLITE_OK) return Error(db_, "prepare");
  if (sqlite3_step(st.s) != SQLITE_ROW) return Error(db_, "count");
  return sqlite3_column_int64(st.s, 0);
}

absl::StatusOr<std::vector<StoredGoal>> GoalStore::GoalsOf(const std::string& vehicle_id, int limit) const {
  absl::MutexLock lock(&mu_);
  return RowsOfVehicle<StoredGoal>(db_,
                                   "SELECT id, vehicle_id, mission_id, state, created_ms, payload FROM goals"
                                   " WHERE vehicle_id = ? AND mission_id != '' ORDER BY created_ms DESC, rowid DESC"
                                   " LIMIT ?",
                                   vehicle_id, limit, GoalRow, "listing the goals of ");
}

absl::Status GoalStore::PutMission(const StoredMission& m) {
  absl::MutexLock lock(&mu_);
  if (sqlite3_exec(db_, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr) != SQLITE_OK) return Error(db_, "begin");
  const auto fail = [&](const std::string& what) {
    auto s = Error(db_, what);
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    return s;
  };
  {
    Stmt st;
    if (sqlite3_prepare_v2(db_, "INSERT OR REPLACE INTO missions VALUES (?, ?, ?, ?, ?)", -1, &st.s, nullptr) !=
        SQLITE_OK) {
      return fail("prepare");
    }
    BindText(st.s, 1, m.vehicle_id);
    BindText(st.s, 2, m.mission_id);
    sqlite3_bind_int64(st.s, 3, m.ended_ms);
    BindBlob(st.s, 4, m.summary);
    BindBlob(st.s, 5, m.history);
    if (sqlite3_step(st.s) != SQLITE_DONE) return fail(absl::StrCat("writing mission ", m.mission_id));
  }
  {
    Stmt st;
    if (sqlite3_prepare_v2(db_,
                           "DELETE FROM missions WHERE vehicle_id = ?1 AND mission_id NOT IN (SELECT mission_id FROM"
                           " missions WHERE vehicle_id = ?1 ORDER BY ended_ms DESC, rowid DESC LIMIT ?2)",
                           -1, &st.s, nullptr) != SQLITE_OK) {
      return fail("prepare");
    }
    BindText(st.s, 1, m.vehicle_id);
    sqlite3_bind_int(st.s, 2, kKeptMissions);
    if (sqlite3_step(st.s) != SQLITE_DONE) return fail(absl::StrCat("trimming the missions of ", m.vehicle_id));
  }
  if (sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr) != SQLITE_OK) return fail("commit");
  return absl::OkStatus();
}

absl::StatusOr<StoredMission> GoalStore::GetMission(const std::string& vehicle_id,
                                                    const std::string& mission_id) const {
  absl::MutexLock lock(&mu_);
  Stmt st;
  if (sqlite3_prepare_v2(db_,
                         "SELECT ended_ms, summary, history FROM missions WHERE vehicle_id = ? AND mission_id = ?", -1,
                         &st.s, nullptr) != SQLITE_OK) {
    return Error(db_, "prepare");
  }
  BindText(st.s, 1, vehicle_id);
  BindText(st.s, 2, mission_id);
  const int rc = sqlite3_step(st.s);
  if (rc == SQLITE_DONE) return absl::NotFoundError(absl::StrCat("no mission '", mission_id, "' kept for ", vehicle_id));
  if (rc != SQLITE_ROW) return Error(db_, absl::StrCat("reading mission ", mission_id));
  return StoredMission{vehicle_id, mission_id, sqlite3_column_int64(st.s, 0), Blob(st.s, 1), Blob(st.s, 2)};
}

absl::StatusOr<std::vector<StoredMission>> GoalStore::MissionsOf(const std::string& vehicle_id, int limit) const {
  absl::MutexLock lock(&mu_);
  return RowsOfVehicle<StoredMission>(
      db_, "SELECT mission_id, ended_ms, summary FROM missions WHERE vehicle_id = ? ORDER BY ended_ms DESC, rowid DESC"
           " LIMIT ?",
      vehicle_id, limit,
      [&](sqlite3_stmt* st) {
        return StoredMission{vehicle_id, Text(st, 0), sqlite3_column_int64(st, 1), Blob(st, 2), {}};
      },
      "listing the missions of ");
}

}  // namespace altpilot::goal_gateway

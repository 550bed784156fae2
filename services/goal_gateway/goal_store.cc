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
  for (const char* sql : {"PRAGMA journal_mode=WAL", "PRAGMA synchronous=FULL", kSchema}) {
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
  sqlite3_bind_text(st.s, 1, g.id.data(), static_cast<int>(g.id.size()), SQLITE_TRANSIENT);
  sqlite3_bind_text(st.s, 2, g.vehicle_id.data(), static_cast<int>(g.vehicle_id.size()), SQLITE_TRANSIENT);
  sqlite3_bind_text(st.s, 3, g.mission_id.data(), static_cast<int>(g.mission_id.size()), SQLITE_TRANSIENT);
  sqlite3_bind_int(st.s, 4, g.state);
  sqlite3_bind_int64(st.s, 5, g.created_ms);
  sqlite3_bind_blob(st.s, 6, g.payload.data(), static_cast<int>(g.payload.size()), SQLITE_TRANSIENT);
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
  sqlite3_bind_text(st.s, 1, id.data(), static_cast<int>(id.size()), SQLITE_TRANSIENT);
  const int rc = sqlite3_step(st.s);
  if (rc == SQLITE_DONE) return absl::NotFoundError(absl::StrCat("unknown goal '", id, "'"));
  if (rc != SQLITE_ROW) return Error(db_, absl::StrCat("reading goal ", id));
  const auto text = [&](int col) {
    return std::string(reinterpret_cast<const char*>(sqlite3_column_text(st.s, col)), sqlite3_column_bytes(st.s, col));
  };
  StoredGoal g;
  g.id = text(0);
  g.vehicle_id = text(1);
  g.mission_id = text(2);
  g.state = sqlite3_column_int(st.s, 3);
  g.created_ms = sqlite3_column_int64(st.s, 4);
  g.payload.assign(static_cast<const char*>(sqlite3_column_blob(st.s, 5)), sqlite3_column_bytes(st.s, 5));
  return g;
}

absl::StatusOr<int64_t> GoalStore::Count() const {
  absl::MutexLock lock(&mu_);
  Stmt st;
  if (sqlite3_prepare_v2(db_, "SELECT COUNT(*) FROM goals", -1, &st.s, nullptr) != SQLITE_OK) return Error(db_, "prepare");
  if (sqlite3_step(st.s) != SQLITE_ROW) return Error(db_, "count");
  return sqlite3_column_int64(st.s, 0);
}

}  // namespace altpilot::goal_gateway

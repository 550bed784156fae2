#ifndef ALTPILOT_SERVICES_MAP_INTERNAL_PG_CONNECTION_H_
#define ALTPILOT_SERVICES_MAP_INTERNAL_PG_CONNECTION_H_

// Thin helpers over libpq's C API for PostgresLandmarkStore and the test server: owned results,
// parameterized queries, SQLSTATE -> absl::Status, and connection strings without passwords.
// Not thread-safe by themselves: a PGconn is used by one thread at a time.

#include <charconv>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <libpq-fe.h>

#include "absl/functional/function_ref.h"
#include "absl/status/statusor.h"

namespace altpilot::map::internal {

struct PgResultDeleter {
  void operator()(PGresult* r) const { PQclear(r); }
};
using PgResult = std::unique_ptr<PGresult, PgResultDeleter>;

// Query parameters, sent apart from the SQL text (PQexecParams): text format, binary for bytea.
class PgParams {
 public:
  // A text value is passed as a C string: callers reject values holding NUL bytes.
  PgParams& Text(std::string v) { return Add(std::move(v), false, 0); }
  PgParams& OptionalText(const std::string& v) { return v.empty() ? Null() : Text(v); }  // "" -> NULL
  PgParams& Null() { return Add("", true, 0); }
  PgParams& Int(int64_t v) { return Text(std::to_string(v)); }
  PgParams& Double(double v);  // 17 significant digits: exact round trip
  PgParams& Bytes(const void* data, size_t bytes) {
    return Add(std::string(static_cast<const char*>(data), bytes), false, 1);
  }

  // result_format: 0 text, 1 binary (for all columns).
  PGresult* Exec(PGconn* conn, const char* sql, int result_format) const;

 private:
  PgParams& Add(std::string v, bool null, int format) {
    values_.push_back(std::move(v));
    null_.push_back(null);
    formats_.push_back(format);
    return *this;
  }
  std::vector<std::string> values_;
  std::vector<bool> null_;
  std::vector<int> formats_;
};

// libpq messages span lines and tabs; this makes them one line without trailing space.
std::string OneLine(const char* msg);

// The status for a failed statement (`res` may be null). Connection lost -> UNAVAILABLE;
// SQLSTATE 40001/40P01 (serialization failure, deadlock) -> ABORTED, which callers retry;
// 23505 -> ALREADY_EXISTS; class 22 -> INVALID_ARGUMENT; class 53 -> RESOURCE_EXHAUSTED;
// 25006 (read-only server) -> FAILED_PRECONDITION; 42501 -> PERMISSION_DENIED; else INTERNAL.
absl::Status PgErrorStatus(PGconn* conn, const PGresult* res);

// Runs one parameterized statement; OK for PGRES_COMMAND_OK / PGRES_TUPLES_OK.
absl::StatusOr<PgResult> PgQuery(PGconn* conn, const char* sql, const PgParams& params = PgParams(),
                                 int result_format = 0);
// Statements without values (transaction control, DDL); may hold several statements.
absl::Status PgExec(PGconn* conn, const char* sql);

inline std::string PgText(const PGresult* r, int row, int col) {
  return std::string(PQgetvalue(r, row, col), PQgetlength(r, row, col));
}
template <typename T>
T PgNum(const PGresult* r, int row, int col) {
  T v{};
  const char* p = PQgetvalue(r, row, col);
  std::from_chars(p, p + PQgetlength(r, row, col), v);
  return v;
}

// `msg` with every password found in `conninfo` (URI user:password@ or password=...) replaced by
// "***"; libpq's URI parse errors may quote the URI.
std::string RedactPassword(std::string msg, const std::string& conninfo);
// INVALID_ARGUMENT (password redacted) for a conninfo libpq cannot parse or whose port is not a
// number; libpq would only say so when connecting.
absl::Status ValidateConninfo(const std::string& conninfo);
// "host=... port=... dbname=... user=..." of a connection (also after a failed attempt).
std::string DescribeConnection(PGconn* conn);

// One libpq connection that reconnects and retries transactions. Session settings on every
// (re)connect: client_encoding UTF8, float8 text that round-trips exactly, synchronous_commit at
// least on (a commit is durable when COMMIT returns), NOTICEs dropped.
// Not thread-safe: the owner serializes calls. A reconnect blocks for up to connect_timeout.
class PgConnection {
 public:
  // INVALID_ARGUMENT for a malformed conninfo; UNAVAILABLE naming host, port, database and user
  // (never the password) when the server cannot be reached within `connect_timeout_s` (a
  // connect_timeout in the conninfo wins).
  static absl::StatusOr<std::unique_ptr<PgConnection>> Open(const std::string& conninfo, int connect_timeout_s);
  ~PgConnection();
  PgConnection(const PgConnection&) = delete;
  PgConnection& operator=(const PgConnection&) = delete;

  // Valid for the object's lifetime: PQreset reconnects in place.
  PGconn* get() const { return conn_; }
  const std::string& target() const { return target_; }

  // Runs `body` between BEGIN ISOLATION LEVEL READ COMMITTED and COMMIT. Again after a
  // serialization failure or deadlock (ABORTED; up to `max_attempts` in all, then ABORTED), and
  // once on a new connection when the connection broke before COMMIT; UNAVAILABLE when it broke
  // during COMMIT (the outcome is unknown). `body` must reset its outputs on entry.
  absl::Status InTransaction(int max_attempts, absl::FunctionRef<absl::Status()> body);
  // Runs the read-only `body`, again once on a new connection when the connection broke.
  absl::Status Read(absl::FunctionRef<absl::Status()> body);

 private:
  PgConnection(PGconn* conn, std::string target) : conn_(conn), target_(std::move(target)) {}
  // Reconnects a broken connection once; UNAVAILABLE naming the server when that fails.
  absl::Status EnsureConnected();

  PGconn* const conn_;
  const std::string target_;
};

}  // namespace altpilot::map::internal

#endif  // ALTPILOT_SERVICES_MAP_INTERNAL_PG_CONNECTION_H_

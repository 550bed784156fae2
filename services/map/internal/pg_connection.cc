#include "services/map/internal/pg_connection.h"

#include <chrono>
#include <cstring>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace altpilot::map::internal {

PgParams& PgParams::Double(double v) { return Text(absl::StrFormat("%.17g", v)); }

PGresult* PgParams::Exec(PGconn* conn, const char* sql, int result_format) const {
  std::vector<const char*> values(values_.size());
  std::vector<int> lengths(values_.size());
  for (size_t i = 0; i < values_.size(); ++i) {
    values[i] = null_[i] ? nullptr : values_[i].data();
    lengths[i] = static_cast<int>(values_[i].size());
  }
  return PQexecParams(conn, sql, static_cast<int>(values_.size()), nullptr, values.data(), lengths.data(),
                      formats_.data(), result_format);
}

std::string OneLine(const char* msg) {
  std::string out;
  for (const char* p = msg ? msg : ""; *p; ++p) {
    const bool space = *p == '\n' || *p == '\t' || *p == '\r' || *p == ' ';
    if (space && (out.empty() || out.back() == ' ')) continue;
    out.push_back(space ? ' ' : *p);
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

// SQLSTATE codes and classes: PostgreSQL manual, Appendix A.
absl::Status PgErrorStatus(PGconn* conn, const PGresult* res) {
  const std::string msg = OneLine(res ? PQresultErrorMessage(res) : PQerrorMessage(conn));
  if (PQstatus(conn) == CONNECTION_BAD) {
    return absl::UnavailableError(absl::StrCat("PostgreSQL connection lost: ", msg));
  }
  const char* field = res ? PQresultErrorField(res, PG_DIAG_SQLSTATE) : nullptr;
  const std::string state = field ? field : "";
  const std::string text =
      state.empty() ? absl::StrCat("PostgreSQL: ", msg) : absl::StrCat("PostgreSQL: ", msg, " [SQLSTATE ", state, "]");
  const std::string cls = state.substr(0, 2);
  if (state == "40001" || state == "40P01") return absl::AbortedError(text);
  if (state == "23505") return absl::AlreadyExistsError(text);
  if (state == "25006") return absl::FailedPreconditionError(text);
  if (state == "42501") return absl::PermissionDeniedError(text);
  if (cls == "22") return absl::InvalidArgumentError(text);
  if (cls == "53") return absl::ResourceExhaustedError(text);  // disk full, out of memory, too many connections
  if (cls == "08" || cls == "57") return absl::UnavailableError(text);  // connection, operator intervention
  return absl::InternalError(text);
}

absl::StatusOr<PgResult> PgQuery(PGconn* conn, const char* sql, const PgParams& params, int result_format) {
  PgResult res(params.Exec(conn, sql, result_format));
  const ExecStatusType st = res ? PQresultStatus(res.get()) : PGRES_FATAL_ERROR;
  if (st == PGRES_COMMAND_OK || st == PGRES_TUPLES_OK) return res;
  return PgErrorStatus(conn, res.get());
}

absl::Status PgExec(PGconn* conn, const char* sql) {
  PgResult res(PQexec(conn, sql));
  const ExecStatusType st = res ? PQresultStatus(res.get()) : PGRES_FATAL_ERROR;
  return st == PGRES_COMMAND_OK || st == PGRES_TUPLES_OK ? absl::OkStatus() : PgErrorStatus(conn, res.get());
}

std::string RedactPassword(std::string msg, const std::string& conninfo) {
  std::vector<std::string> secrets;
  if (const size_t scheme = conninfo.find("://"); scheme != std::string::npos) {
    const size_t begin = scheme + 3;
    const std::string authority = conninfo.substr(begin, conninfo.find_first_of("/?", begin) - begin);
    const size_t at = authority.rfind('@'), colon = authority.find(':');
    if (at != std::string::npos && colon < at) secrets.push_back(authority.substr(colon + 1, at - colon - 1));
  }
  for (size_t p = conninfo.find("password="); p != std::string::npos; p = conninfo.find("password=", p + 1)) {
    const size_t begin = p + std::strlen("password=");
    secrets.push_back(conninfo.substr(begin, conninfo.find_first_of("& \t", begin) - begin));
  }
  for (const std::string& s : secrets) {
    for (size_t p; !s.empty() && (p = msg.find(s)) != std::string::npos;) msg.replace(p, s.size(), "***");
  }
  return msg;
}

namespace {

// "5432" or a multi-host list "5432,5433"; empty entries mean the default port.
bool IsPortList(const char* ports) {
  int digits = 0;
  long value = 0;
  for (const char* p = ports;; ++p) {
    if (*p >= '0' && *p <= '9') {
      value = value * 10 + (*p - '0');
      if (++digits > 5 || value > 65535) return false;
    } else if (*p == ',' || *p == '\0') {
      digits = 0;
      value = 0;
      if (*p == '\0') return true;
    } else {
      return false;
    }
  }
}

}  // namespace

absl::Status ValidateConninfo(const std::string& conninfo) {
  char* err = nullptr;
  PQconninfoOption* options = PQconninfoParse(conninfo.c_str(), &err);
  if (options == nullptr) {
    const std::string msg = err ? OneLine(err) : "out of memory";
    PQfreemem(err);
    return absl::InvalidArgumentError(absl::StrCat("not a valid PostgreSQL connection URI (",
                                                   RedactPassword(msg, conninfo),
                                                   "); expected postgresql://user@host:port/dbname"));
  }
  absl::Status status;
  for (const PQconninfoOption* o = options; o->keyword != nullptr; ++o) {
    if (std::strcmp(o->keyword, "port") == 0 && o->val != nullptr && !IsPortList(o->val)) {
      status = absl::InvalidArgumentError(absl::StrCat("PostgreSQL port '", o->val, "' is not a port number"));
    }
  }
  PQconninfoFree(options);
  return status;
}

std::string DescribeConnection(PGconn* conn) {
  auto value = [](const char* v) { return v ? v : ""; };
  return absl::StrCat("host=", value(PQhost(conn)), " port=", value(PQport(conn)), " dbname=", value(PQdb(conn)),
                      " user=", value(PQuser(conn)));
}

namespace {

void IgnoreNotice(void*, const char*) {}  // "relation ... already exists, skipping"

absl::Status Configure(PGconn* conn) {
  PQsetNoticeProcessor(conn, IgnoreNotice, nullptr);
  // A server configured with synchronous_commit=off would acknowledge commits before they are on
  // disk; stronger settings (remote_apply, ...) are kept.
  return PgExec(conn,
                "SET extra_float_digits = 3; SELECT set_config('synchronous_commit', 'on', false) "
                "WHERE current_setting('synchronous_commit') = 'off'");
}

}  // namespace

absl::StatusOr<std::unique_ptr<PgConnection>> PgConnection::Open(const std::string& conninfo, int connect_timeout_s) {
  if (auto s = ValidateConninfo(conninfo); !s.ok()) return s;
  // Keywords apply in order: the conninfo (expanded from dbname) overrides the defaults before
  // it; the client encoding after it is forced, since all text is exchanged as UTF-8.
  const std::string timeout = std::to_string(connect_timeout_s);
  const char* keys[] = {"connect_timeout", "application_name", "dbname", "client_encoding", nullptr};
  const char* values[] = {timeout.c_str(), "altpilot", conninfo.c_str(), "UTF8", nullptr};
  PGconn* conn = PQconnectdbParams(keys, values, /*expand_dbname=*/1);
  if (conn == nullptr) return absl::ResourceExhaustedError("PostgreSQL: out of memory");
  std::unique_ptr<PgConnection> c(new PgConnection(conn, DescribeConnection(conn)));
  if (PQstatus(conn) != CONNECTION_OK) {
    return absl::UnavailableError(absl::StrCat("cannot connect to PostgreSQL (", c->target(),
                                               "): ", RedactPassword(OneLine(PQerrorMessage(conn)), conninfo)));
  }
  if (auto s = Configure(conn); !s.ok()) return s;
  return c;
}

PgConnection::~PgConnection() { PQfinish(conn_); }

absl::Status PgConnection::EnsureConnected() {
  if (PQstatus(conn_) == CONNECTION_OK) return absl::OkStatus();
  PQreset(conn_);
  if (PQstatus(conn_) == CONNECTION_OK && Configure(conn_).ok()) return absl::OkStatus();
  return absl::UnavailableError(
      absl::StrCat("PostgreSQL (", target_, ") is unreachable: ", OneLine(PQerrorMessage(conn_))));
}

absl::Status PgConnection::InTransaction(int max_attempts, absl::FunctionRef<absl::Status()> body) {
  bool reconnected = false;
  for (int attempt = 1;;) {
    if (auto s = EnsureConnected(); !s.ok()) return s;
    // READ COMMITTED whatever the server default: each statement sees every commit made before
    // it started, so checks made after taking a row lock are never stale.
    absl::Status s = PgExec(conn_, "BEGIN ISOLATION LEVEL READ COMMITTED");
    if (s.ok()) s = body();
    if (s.ok()) {
      if (s = PgExec(conn_, "COMMIT"); s.ok()) return s;
      if (PQstatus(conn_) == CONNECTION_BAD) {
        return absl::UnavailableError(absl::StrCat("PostgreSQL (", target_, "): connection lost during COMMIT; ",
                                                   "the write may or may not be stored: ", s.message()));
      }
    } else if (PQstatus(conn_) == CONNECTION_OK && PQtransactionStatus(conn_) != PQTRANS_IDLE) {
      PgExec(conn_, "ROLLBACK").IgnoreError();
    }
    if (PQstatus(conn_) == CONNECTION_BAD && !reconnected) {
      reconnected = true;  // nothing was committed: once more on a new connection
      continue;
    }
    if (!absl::IsAborted(s)) return s;
    if (attempt >= max_attempts) {
      return absl::AbortedError(absl::StrCat("gave up after ", max_attempts,
                                             " attempts (concurrent writers kept conflicting); retry: ", s.message()));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(attempt * attempt));
    ++attempt;
  }
}

absl::Status PgConnection::Read(absl::FunctionRef<absl::Status()> body) {
  absl::Status s = EnsureConnected();
  if (s.ok() && !(s = body()).ok() && PQstatus(conn_) == CONNECTION_BAD) {
    if (s = EnsureConnected(); s.ok()) s = body();
  }
  return s;
}

}  // namespace altpilot::map::internal

#ifndef ALTPILOT_SERVICES_MAP_TESTING_POSTGRES_SERVER_H_
#define ALTPILOT_SERVICES_MAP_TESTING_POSTGRES_SERVER_H_

#include <sys/types.h>

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace altpilot::map::testing {

// A throwaway PostgreSQL server for tests, from Debian's binaries (/usr/lib/postgresql/<v>/bin):
// initdb into a new directory under /tmp, then the postmaster as a child process on
// 127.0.0.1:<free port> with fsync=on, its unix socket in that directory, trust authentication
// for the superuser `postgres`, deadlock_timeout=200ms (deadlock tests stay quick). The destructor stops it and deletes
// the directory.
//
// PostgreSQL refuses to run as root; when the test runs as root (CI containers), initdb and the
// server run as the `postgres` system user (created by Debian's package), which owns the
// directory. The postmaster gets SIGQUIT when the thread that started it ends, so a crashed test
// leaves no server behind: start it from the main thread. Not thread-safe.
class PostgresServer {
 public:
  // NOT_FOUND, saying what to install, when the server binaries are missing (callers skip);
  // other errors (with the server's log) when they are present but the server does not start.
  static absl::StatusOr<std::unique_ptr<PostgresServer>> Start();
  ~PostgresServer();
  PostgresServer(const PostgresServer&) = delete;
  PostgresServer& operator=(const PostgresServer&) = delete;

  int port() const { return port_; }
  // libpq URI of database `db` as the superuser.
  std::string Uri(const std::string& db) const;
  // Creates an empty database; returns its URI.
  absl::StatusOr<std::string> CreateDatabase(const std::string& name);
  // Runs `sql` in `db` as the superuser; the rows as text ("" for NULL).
  absl::StatusOr<std::vector<std::vector<std::string>>> Query(const std::string& db, const std::string& sql);

  // Stops the server as a crash would: immediate shutdown (SIGQUIT), no checkpoint.
  absl::Status Crash();
  // Starts it again on the same port and data; the server replays its WAL first.
  absl::Status Restart();

 private:
  PostgresServer() = default;
  absl::Status Launch();
  absl::Status StopGracefully();
  std::string LogTail() const;

  std::string bin_dir_;
  std::string dir_;  // socket, data/ and logs
  int port_ = 0;
  pid_t pid_ = -1;
  bool drop_privileges_ = false;  // running as root: run the server as `postgres`
  uid_t uid_ = 0;
  gid_t gid_ = 0;
};

// A TCP port on 127.0.0.1 that was free a moment ago (bound to port 0 and released).
absl::StatusOr<int> PickFreePort();

}  // namespace altpilot::map::testing

#endif  // ALTPILOT_SERVICES_MAP_TESTING_POSTGRES_SERVER_H_

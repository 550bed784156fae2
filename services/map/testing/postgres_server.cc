#include "services/map/testing/postgres_server.h"

#include <fcntl.h>
#include <glob.h>
#include <grp.h>
#include <netinet/in.h>
#include <pwd.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "absl/strings/str_cat.h"
#include "services/map/internal/pg_connection.h"

namespace altpilot::map::testing {
namespace {

using Clock = std::chrono::steady_clock;

// The newest /usr/lib/postgresql/<version>/bin that has initdb and postgres; "" when none.
std::string FindBinDir() {
  glob_t g{};
  std::vector<std::string> dirs;
  if (glob("/usr/lib/postgresql/*/bin/postgres", 0, nullptr, &g) == 0) {
    for (size_t i = 0; i < g.gl_pathc; ++i) {
      const std::string dir = std::filesystem::path(g.gl_pathv[i]).parent_path();
      if (access((dir + "/postgres").c_str(), X_OK) == 0 && access((dir + "/initdb").c_str(), X_OK) == 0) {
        dirs.push_back(dir);
      }
    }
  }
  globfree(&g);
  auto version = [](const std::string& dir) { return std::atoi(dir.c_str() + std::strlen("/usr/lib/postgresql/")); };
  std::sort(dirs.begin(), dirs.end(), [&](const auto& a, const auto& b) { return version(a) < version(b); });
  return dirs.empty() ? "" : dirs.back();
}

// fork + exec `args` with stdout/stderr appended to `log`, as uid/gid when `drop` (root only).
// Everything the child needs is prepared before fork (only async-signal-safe calls after it).
absl::StatusOr<pid_t> Spawn(const std::vector<std::string>& args, const std::string& log, const std::string& cwd,
                            bool drop, uid_t uid, gid_t gid) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) return absl::InternalError(absl::StrCat("fork: ", std::strerror(errno)));
  if (pid == 0) {
    const int out = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0600);
    const int null = open("/dev/null", O_RDONLY);
    if (out < 0 || null < 0 || dup2(null, 0) < 0 || dup2(out, 1) < 0 || dup2(out, 2) < 0) _exit(126);
    close(out);
    close(null);
    if (drop && (setgroups(1, &gid) != 0 || setgid(gid) != 0 || setuid(uid) != 0)) _exit(126);
    // After setuid, which clears it; ends the server if the test process dies.
    if (prctl(PR_SET_PDEATHSIG, SIGQUIT) != 0 || getppid() != parent || chdir(cwd.c_str()) != 0) _exit(126);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// Waits up to `timeout` for `pid`; true when it exited (status in *status).
bool WaitFor(pid_t pid, std::chrono::milliseconds timeout, int* status) {
  const auto deadline = Clock::now() + timeout;
  do {
    if (waitpid(pid, status, WNOHANG) == pid) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  } while (Clock::now() < deadline);
  return false;
}

}  // namespace

absl::StatusOr<int> PickFreePort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return absl::InternalError(absl::StrCat("socket: ", std::strerror(errno)));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof(addr);
  const bool ok = bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0 &&
                  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0;
  close(fd);
  if (!ok) return absl::InternalError(absl::StrCat("cannot bind a port on 127.0.0.1: ", std::strerror(errno)));
  return ntohs(addr.sin_port);
}

absl::StatusOr<std::unique_ptr<PostgresServer>> PostgresServer::Start() {
  std::unique_ptr<PostgresServer> server(new PostgresServer());
  server->bin_dir_ = FindBinDir();
  if (server->bin_dir_.empty()) {
    return absl::NotFoundError(
        "PostgreSQL server binaries not found (/usr/lib/postgresql/*/bin/initdb and postgres): install Debian's "
        "'postgresql' package (apt-get install postgresql; scripts/bootstrap.sh test installs it)");
  }
  if (geteuid() == 0) {
    const passwd* pw = getpwnam("postgres");
    if (pw == nullptr) {
      return absl::FailedPreconditionError(
          "running as root, which PostgreSQL refuses, and there is no 'postgres' user to run the server as "
          "(Debian's postgresql package creates it)");
    }
    server->drop_privileges_ = true;
    server->uid_ = pw->pw_uid;
    server->gid_ = pw->pw_gid;
  }
  char dir[] = "/tmp/altpilot-pg-XXXXXX";
  if (mkdtemp(dir) == nullptr) return absl::InternalError(absl::StrCat("mkdtemp: ", std::strerror(errno)));
  server->dir_ = dir;  // from here on the destructor removes it
  if (server->drop_privileges_ && chown(dir, server->uid_, server->gid_) != 0) {
    return absl::InternalError(absl::StrCat("chown ", dir, " to postgres: ", std::strerror(errno)));
  }
  const std::string log = server->dir_ + "/initdb.log";
  auto pid = Spawn({server->bin_dir_ + "/initdb", "-D", server->dir_ + "/data", "-U", "postgres", "--auth=trust", "-E",
                    "UTF8", "--locale=C"},
                   log, server->dir_, server->drop_privileges_, server->uid_, server->gid_);
  if (!pid.ok()) return pid.status();
  int status = 0;
  if (!WaitFor(*pid, std::chrono::seconds(60), &status)) {
    kill(*pid, SIGKILL);
    waitpid(*pid, &status, 0);
    return absl::DeadlineExceededError("initdb took more than 60 s");
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    return absl::InternalError(absl::StrCat("initdb failed (status ", status, "): ", text.str()));
  }
  // A port picked now may be taken before the server binds it: try a few.
  absl::Status started;
  for (int attempt = 0; attempt < 3; ++attempt) {
    auto port = PickFreePort();
    if (!port.ok()) return port.status();
    server->port_ = *port;
    if ((started = server->Launch()).ok()) return server;
  }
  return started;
}

absl::Status PostgresServer::Launch() {
  auto pid = Spawn({bin_dir_ + "/postgres", "-D", dir_ + "/data", "-p", std::to_string(port_), "-k", dir_, "-c",
                    "listen_addresses=127.0.0.1", "-c", "fsync=on", "-c", "synchronous_commit=on", "-c",
                    "shared_buffers=16MB", "-c", "deadlock_timeout=200ms"},
                   dir_ + "/server.log", dir_, drop_privileges_, uid_, gid_);
  if (!pid.ok()) return pid.status();
  pid_ = *pid;
  const std::string ping =
      absl::StrCat("host=127.0.0.1 port=", port_, " dbname=postgres user=postgres connect_timeout=2");
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while (Clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return absl::InternalError(absl::StrCat("postgres exited during start-up (status ", status, "): ", LogTail()));
    }
    if (PQping(ping.c_str()) == PQPING_OK) return absl::OkStatus();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  StopGracefully().IgnoreError();
  return absl::DeadlineExceededError(absl::StrCat("postgres did not accept connections within 30 s: ", LogTail()));
}

absl::Status PostgresServer::StopGracefully() {
  if (pid_ < 0) return absl::OkStatus();
  int status = 0;
  // SIGINT: fast shutdown (disconnect clients, checkpoint); then immediate; then kill.
  for (const auto& [signal, wait] :
       {std::pair{SIGINT, std::chrono::milliseconds(10000)}, std::pair{SIGQUIT, std::chrono::milliseconds(5000)},
        std::pair{SIGKILL, std::chrono::milliseconds(5000)}}) {
    kill(pid_, signal);
    if (WaitFor(pid_, wait, &status)) {
      pid_ = -1;
      return signal == SIGINT ? absl::OkStatus() : absl::InternalError("postgres ignored fast shutdown");
    }
  }
  return absl::InternalError("postgres did not exit");
}

PostgresServer::~PostgresServer() {
  StopGracefully().IgnoreError();
  std::error_code ignored;
  if (!dir_.empty()) std::filesystem::remove_all(dir_, ignored);
}

absl::Status PostgresServer::Crash() {
  if (pid_ < 0) return absl::FailedPreconditionError("the server is not running");
  kill(pid_, SIGQUIT);
  int status = 0;
  if (!WaitFor(pid_, std::chrono::seconds(10), &status)) return absl::InternalError("postgres ignored SIGQUIT");
  pid_ = -1;
  return absl::OkStatus();
}

absl::Status PostgresServer::Restart() {
  if (pid_ >= 0) return absl::FailedPreconditionError("the server is running");
  return Launch();
}

std::string PostgresServer::LogTail() const {
  std::ifstream in(dir_ + "/server.log");
  std::stringstream text;
  text << in.rdbuf();
  const std::string all = text.str();
  return all.size() > 2000 ? all.substr(all.size() - 2000) : all;
}

std::string PostgresServer::Uri(const std::string& db) const {
  return absl::StrCat("postgresql://postgres@127.0.0.1:", port_, "/", db);
}

absl::StatusOr<std::string> PostgresServer::CreateDatabase(const std::string& name) {
  auto conn = internal::PgConnection::Open(Uri("postgres"), 5);
  if (!conn.ok()) return conn.status();
  // CREATE DATABASE takes no parameters: the name goes in as an escaped identifier.
  char* ident = PQescapeIdentifier((*conn)->get(), name.c_str(), name.size());
  if (ident == nullptr) return absl::InvalidArgumentError(internal::OneLine(PQerrorMessage((*conn)->get())));
  const std::string sql = absl::StrCat("CREATE DATABASE ", ident);
  PQfreemem(ident);
  if (auto s = internal::PgExec((*conn)->get(), sql.c_str()); !s.ok()) return s;
  return Uri(name);
}

absl::StatusOr<std::vector<std::vector<std::string>>> PostgresServer::Query(const std::string& db,
                                                                            const std::string& sql) {
  auto conn = internal::PgConnection::Open(Uri(db), 5);
  if (!conn.ok()) return conn.status();
  auto r = internal::PgQuery((*conn)->get(), sql.c_str());
  if (!r.ok()) return r.status();
  std::vector<std::vector<std::string>> rows(PQntuples(r->get()));
  for (int i = 0; i < PQntuples(r->get()); ++i) {
    for (int j = 0; j < PQnfields(r->get()); ++j) rows[i].push_back(internal::PgText(r->get(), i, j));
  }
  return rows;
}

}  // namespace altpilot::map::testing

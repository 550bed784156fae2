#include "common/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace altpilot {
namespace {

absl::Status WriteError(const std::string& what, const std::string& path, int err) {
  return absl::Status(absl::ErrnoToStatusCode(err), absl::StrCat("cannot ", what, " '", path, "': ", std::strerror(err)));
}

}  // namespace

absl::Status WriteFileAtomically(const std::string& path, std::string_view content) {
  const std::filesystem::path target(path);
  std::string tmp = (target.parent_path() / absl::StrCat(".", target.filename().string(), ".tmp-XXXXXX")).string();
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) return WriteError("create a temporary file for", path, errno);
  absl::Status status;
  while (status.ok() && !content.empty()) {
    const ssize_t n = ::write(fd, content.data(), content.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      status = WriteError("write", tmp, errno);
    } else {
      content.remove_prefix(static_cast<size_t>(n));
    }
  }
  if (status.ok() && ::fchmod(fd, 0644) != 0) status = WriteError("set permissions of", tmp, errno);
  if (status.ok() && ::fsync(fd) != 0) status = WriteError("flush", tmp, errno);
  if (::close(fd) != 0 && status.ok()) status = WriteError("close", tmp, errno);
  if (status.ok() && std::rename(tmp.c_str(), path.c_str()) != 0) status = WriteError("replace", path, errno);
  if (!status.ok()) ::unlink(tmp.c_str());
  return status;
}

}  // namespace altpilot

#ifndef ALTPILOT_COMMON_ATOMIC_FILE_H_
#define ALTPILOT_COMMON_ATOMIC_FILE_H_

#include <string>
#include <string_view>

#include "absl/status/status.h"

namespace altpilot {

// Writes `content` to a temporary file beside `path` (mode 0644, fsynced), then renames it over
// `path`: a reader sees the old file or the new one, never a partial one, also after a crash. The
// error (coded from errno) names the path that could not be written.
absl::Status WriteFileAtomically(const std::string& path, std::string_view content);

}  // namespace altpilot

#endif  // ALTPILOT_COMMON_ATOMIC_FILE_H_

#include "common/codec/zstd_frame.h"

#include <zstd.h>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace altpilot::codec {

std::string CompressFrame(std::string_view raw, int level) {
  std::string packed(ZSTD_compressBound(raw.size()), '\0');
  const size_t size = ZSTD_compress(packed.data(), packed.size(), raw.data(), raw.size(), level);
  // Into a buffer of ZSTD_compressBound bytes at a valid level it cannot fail.
  packed.resize(ZSTD_isError(size) ? 0 : size);
  return packed;
}

absl::StatusOr<std::string> DecompressFrame(std::string_view packed, uint64_t size, const std::string& what) {
  const unsigned long long declared = ZSTD_getFrameContentSize(packed.data(), packed.size());
  if (declared == ZSTD_CONTENTSIZE_ERROR || declared == ZSTD_CONTENTSIZE_UNKNOWN || declared != size) {
    return absl::InvalidArgumentError(absl::StrCat(what, ": not a zstd frame of ", size, " bytes"));
  }
  std::string raw(size, '\0');
  const size_t n = ZSTD_decompress(raw.data(), raw.size(), packed.data(), packed.size());
  if (ZSTD_isError(n) || n != raw.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, ": corrupt zstd data (", ZSTD_isError(n) ? ZSTD_getErrorName(n) : "short", ")"));
  }
  return raw;
}

}  // namespace altpilot::codec

#ifndef ALTPILOT_COMMON_CODEC_ZSTD_FRAME_H_
#define ALTPILOT_COMMON_CODEC_ZSTD_FRAME_H_

#include <cstdint>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"

namespace altpilot::codec {

// One zstd frame of `raw` (its size stated in the frame) at `level`.
std::string CompressFrame(std::string_view raw, int level);

// The `size` bytes that `packed`, one zstd frame, holds. INVALID_ARGUMENT naming `what` when the
// frame does not state exactly that size (checked before anything is allocated, so a hostile
// frame costs no more than `size` bytes) or does not decompress to it.
absl::StatusOr<std::string> DecompressFrame(std::string_view packed, uint64_t size, const std::string& what);

}  // namespace altpilot::codec

#endif  // ALTPILOT_COMMON_CODEC_ZSTD_FRAME_H_

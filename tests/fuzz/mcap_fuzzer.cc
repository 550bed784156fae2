// MCAP recordings as `altpilot replay` reads them (anyone can hand it a file): the reader answers
// with a status, never crashes, and allocates no more than its limits allow.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "common/mcap/mcap.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace altpilot;
  static const std::string path = "/tmp/altpilot_mcap_fuzz_" + std::to_string(::getpid()) + ".mcap";
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  mcap::ReaderLimits limits;
  limits.max_record_bytes = 1 << 20;
  limits.max_uncompressed_chunk = 1 << 22;
  uint64_t bytes = 0;
  (void)mcap::ReadFile(
      path,
      [&](const mcap::Message& m) {
        bytes += m.data.size();
        return absl::OkStatus();
      },
      limits);
  return 0;
}

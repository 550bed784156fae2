#ifndef ALTPILOT_CLIENTS_CLI_SERVING_FILE_H_
#define ALTPILOT_CLIENTS_CLI_SERVING_FILE_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "clients/cli/stack.h"

// What a running `altpilot up` serves, for `altpilot health` in another process (the image's
// HEALTHCHECK): the config and overrides it was started with (for their TLS settings) and the
// addresses its services got. JSON:
//   {"config": "/etc/altpilot/car.yaml", "set": ["services=[map]"],
//    "services": [{"name": "map", "address": "0.0.0.0:50051"}], "rest_url": "http://0.0.0.0:8080/v1/"}
namespace altpilot::cli {

struct ServingFile {
  std::string config;  // absolute path, or empty for the defaults
  std::vector<std::string> overrides;
  ConfiguredEndpoints endpoints;
};

// Written whole or not at all (a temporary file renamed over `path`).
absl::Status WriteServingFile(const std::string& path, const ServingFile& file);
// NOT_FOUND when absent (is `altpilot up` running?), INVALID_ARGUMENT naming what is malformed.
absl::StatusOr<ServingFile> ReadServingFile(const std::string& path);

}  // namespace altpilot::cli

#endif  // ALTPILOT_CLIENTS_CLI_SERVING_FILE_H_

#ifndef ALTPILOT_CLIENTS_CLI_FLAG_PARSING_H_
#define ALTPILOT_CLIENTS_CLI_FLAG_PARSING_H_

#include <string>
#include <utility>

#include "absl/status/statusor.h"
#include "common/geo/geodesy.h"

namespace altpilot::cli {

// "A,B" as two numbers; INVALID_ARGUMENT naming `flag` otherwise.
absl::StatusOr<std::pair<double, double>> ParsePair(const std::string& text, const char* flag);
// "LAT,LON" in degrees, range-checked.
absl::StatusOr<geo::LatLon> ParseLatLon(const std::string& text, const char* flag);

}  // namespace altpilot::cli

#endif  // ALTPILOT_CLIENTS_CLI_FLAG_PARSING_H_

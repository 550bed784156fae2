#include "clients/cli/flag_parsing.h"

#include <stdexcept>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace altpilot::cli {

absl::StatusOr<std::pair<double, double>> ParsePair(const std::string& text, const char* flag) {
  std::vector<std::string> parts = absl::StrSplit(text, ',');
  try {
    if (parts.size() != 2) throw std::invalid_argument(text);
    size_t a = 0, b = 0;
    const double x = std::stod(parts[0], &a), y = std::stod(parts[1], &b);
    if (a != parts[0].size() || b != parts[1].size()) throw std::invalid_argument(text);
    return std::make_pair(x, y);
  } catch (const std::exception&) {
    return absl::InvalidArgumentError(absl::StrCat(flag, " '", text, "' is not two numbers A,B"));
  }
}

absl::StatusOr<geo::LatLon> ParseLatLon(const std::string& text, const char* flag) {
  auto p = ParsePair(text, flag);
  if (!p.ok()) return p.status();
  const geo::LatLon ll{p->first, p->second};
  if (auto s = geo::ValidateLatLon(ll, flag); !s.ok()) return s;
  return ll;
}

}  // namespace altpilot::cli

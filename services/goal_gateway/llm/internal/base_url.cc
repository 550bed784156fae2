#include "services/goal_gateway/llm/internal/base_url.h"

#include <cctype>
#include <charconv>
#include <string>

#include "absl/status/status.h"

// std::string concatenation rather than absl::StrCat: Debian 12's abseil is built with
// ABSL_OPTION_USE_STD_STRING_VIEW 0, so its string functions do not take std::string_view.
namespace altpilot::goal_gateway::internal {

absl::StatusOr<Endpoint> ParseBaseUrl(std::string_view url) {
  if (url.empty()) return absl::InvalidArgumentError("base_url is empty");
  for (const char c : url) {
    if (static_cast<unsigned char>(c) <= 0x20 || c == 0x7F) {
      return absl::InvalidArgumentError("base_url contains whitespace or control characters");
    }
  }
  const size_t separator = url.find("://");
  if (separator == std::string_view::npos) {
    return absl::InvalidArgumentError("base_url '" + std::string(url) +
                                      "' must start with http:// or https://");
  }
  std::string scheme(url.substr(0, separator));
  for (char& c : scheme) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (scheme != "http" && scheme != "https") {
    return absl::InvalidArgumentError("base_url scheme '" + scheme +
                                      "' is not supported: use http or https");
  }
  // CPPHTTPLIB_OPENSSL_SUPPORT comes with PkgConfig::HTTPLIB's flags (Debian's build has it).
#ifndef CPPHTTPLIB_OPENSSL_SUPPORT
  if (scheme == "https") {
    return absl::InvalidArgumentError(
        "base_url is https, but cpp-httplib was built without OpenSSL "
        "(CPPHTTPLIB_OPENSSL_SUPPORT): use an http:// local server or an OpenSSL build");
  }
#endif
  const std::string_view rest = url.substr(separator + 3);
  if (rest.find_first_of("?#") != std::string_view::npos) {
    return absl::InvalidArgumentError("base_url must not have a query or a fragment");
  }
  const size_t slash = rest.find('/');
  const std::string_view authority = rest.substr(0, slash);
  std::string_view path = slash == std::string_view::npos ? "" : rest.substr(slash);
  if (authority.find('@') != std::string_view::npos) {
    return absl::InvalidArgumentError("base_url must not carry user info: use api_key");
  }
  // host is a name, an IPv4 address or a bracketed IPv6 address; then an optional ":port".
  const size_t host_end =
      authority.starts_with('[') ? authority.find(']') + 1 : authority.find(':');
  const std::string_view host = authority.substr(0, host_end);
  const std::string_view port = host_end >= authority.size() ? "" : authority.substr(host_end);
  if (host.empty() || host == "[]" || host_end == 0) {
    return absl::InvalidArgumentError("base_url '" + std::string(url) + "' has no host");
  }
  int port_number = 0;
  if (!port.empty()) {
    const char* const last = port.data() + port.size();
    const auto [end, error] = std::from_chars(port.data() + 1, last, port_number);
    if (!port.starts_with(':') || port.size() < 2 || error != std::errc() || end != last ||
        port_number < 1 || port_number > 65535) {
      return absl::InvalidArgumentError("base_url '" + std::string(url) +
                                        "' has a bad port: want :1..65535");
    }
  }
  while (path.ends_with('/')) path.remove_suffix(1);
  return Endpoint{.origin = scheme + "://" + std::string(authority), .path = std::string(path)};
}

}  // namespace altpilot::goal_gateway::internal

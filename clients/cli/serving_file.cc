#include "clients/cli/serving_file.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"

namespace altpilot::cli {
namespace {

constexpr std::uintmax_t kMaxBytes = 1 << 20;

}  // namespace

absl::Status WriteServingFile(const std::string& path, const ServingFile& file) {
  nlohmann::json j = {{"config", file.config.empty() ? "" : std::filesystem::absolute(file.config).string()},
                      {"set", file.overrides},
                      {"services", nlohmann::json::array()},
                      {"rest_url", file.endpoints.rest_url}};
  for (const ServiceEndpoint& e : file.endpoints.services) {
    j["services"].push_back({{"name", e.name}, {"address", e.address}});
  }
  const std::string tmp = absl::StrCat(path, ".tmp");
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << j.dump(2) << "\n";
    if (!out.flush()) return absl::UnavailableError(absl::StrCat("cannot write ", tmp));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) return absl::UnavailableError(absl::StrCat("cannot write ", path));
  return absl::OkStatus();
}

absl::StatusOr<ServingFile> ReadServingFile(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return absl::NotFoundError(absl::StrCat(path, ": no serving file (is `altpilot up` running?)"));
  if (size > kMaxBytes) return absl::InvalidArgumentError(absl::StrCat(path, ": larger than a serving file can be"));
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, /*allow_exceptions=*/false);
  const auto bad = [&path](const std::string& what) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": not a serving file (", what, ")"));
  };
  if (!j.is_object()) return bad("not a JSON object");
  ServingFile f;
  if (!j.contains("config") || !j["config"].is_string()) return bad("config");
  f.config = j["config"].get<std::string>();
  if (!j.contains("set") || !j["set"].is_array()) return bad("set");
  for (const auto& s : j["set"]) {
    if (!s.is_string()) return bad("set");
    f.overrides.push_back(s.get<std::string>());
  }
  if (!j.contains("services") || !j["services"].is_array()) return bad("services");
  for (const auto& s : j["services"]) {
    if (!s.is_object() || !s.contains("name") || !s["name"].is_string() || !s.contains("address") ||
        !s["address"].is_string()) {
      return bad("services");
    }
    f.endpoints.services.push_back({s["name"].get<std::string>(), s["address"].get<std::string>()});
  }
  if (j.contains("rest_url")) {
    if (!j["rest_url"].is_string()) return bad("rest_url");
    f.endpoints.rest_url = j["rest_url"].get<std::string>();
  }
  return f;
}

}  // namespace altpilot::cli

#include "common/config.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace altpilot {

struct Config::Impl {
  YAML::Node root = YAML::Node(YAML::NodeType::Map);
};

namespace {

// Walks a dotted path; returns an undefined node when any part is missing.
YAML::Node Find(const YAML::Node& root, const std::string& key) {
  YAML::Node node = YAML::Clone(root);
  for (const auto& part : absl::StrSplit(key, '.')) {
    if (!node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    YAML::Node next = node[std::string(part)];
    if (!next.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    node = next;
  }
  return node;
}

template <typename T>
absl::StatusOr<T> Get(const YAML::Node& root, const std::string& key, const T& fallback, const char* type) {
  YAML::Node node = Find(root, key);
  if (!node.IsDefined() || node.IsNull()) return fallback;
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    std::ostringstream value;
    value << node;
    return absl::InvalidArgumentError(absl::StrCat("config key '", key, "' must be ", type, ", got '", value.str(), "'"));
  }
}

}  // namespace

Config::Config() : impl_(std::make_shared<Impl>()) {}

absl::StatusOr<Config> Config::Load(const std::string& path) {
  Config config;
  if (path.empty()) return config;
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("config file '", path, "' cannot be opened"));
  std::stringstream text;
  text << in.rdbuf();
  auto parsed = FromYaml(text.str());
  if (!parsed.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("config file '", path, "': ", parsed.status().message()));
  }
  parsed->source_ = path;
  return parsed;
}

absl::StatusOr<Config> Config::FromYaml(const std::string& text) {
  Config config;
  try {
    YAML::Node root = YAML::Load(text);
    if (root.IsNull()) return config;
    if (!root.IsMap()) return absl::InvalidArgumentError("config must be a YAML mapping of keys to values");
    config.impl_->root = root;
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat("invalid YAML: ", e.what()));
  }
  return config;
}

void Config::Set(const std::string& key, const std::string& yaml_value) {
  YAML::Node value;
  try {
    value = YAML::Load(yaml_value);
  } catch (const YAML::Exception&) {
    value = YAML::Node(yaml_value);
  }
  std::vector<std::string> parts = absl::StrSplit(key, '.');
  // yaml-cpp nodes are handles: walking with operator[] on non-const nodes creates the path.
  std::vector<YAML::Node> chain{impl_->root};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (!next.IsMap()) next = YAML::Node(YAML::NodeType::Map);
    chain.back()[parts[i]] = next;
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
}

absl::Status Config::ApplyOverride(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    return absl::InvalidArgumentError(absl::StrCat("override '", assignment, "' is not key=value"));
  }
  Set(assignment.substr(0, eq), assignment.substr(eq + 1));
  return absl::OkStatus();
}

absl::Status Config::ApplyOverrides(const std::vector<std::string>& assignments) {
  for (const auto& a : assignments) {
    if (auto s = ApplyOverride(a); !s.ok()) return s;
  }
  return absl::OkStatus();
}

bool Config::Has(const std::string& key) const { return Find(impl_->root, key).IsDefined(); }

absl::StatusOr<std::string> Config::GetString(const std::string& key, const std::string& fallback) const {
  return Get<std::string>(impl_->root, key, fallback, "a string");
}

absl::StatusOr<double> Config::GetDouble(const std::string& key, double fallback) const {
  auto v = Get<double>(impl_->root, key, fallback, "a number");
  if (v.ok() && !std::isfinite(*v)) {
    return absl::InvalidArgumentError(absl::StrCat("config key '", key, "' must be a finite number"));
  }
  return v;
}

absl::StatusOr<int64_t> Config::GetInt(const std::string& key, int64_t fallback) const {
  return Get<int64_t>(impl_->root, key, fallback, "an integer");
}

absl::StatusOr<bool> Config::GetBool(const std::string& key, bool fallback) const {
  return Get<bool>(impl_->root, key, fallback, "true or false");
}

absl::StatusOr<std::vector<std::string>> Config::GetStringList(const std::string& key,
                                                               const std::vector<std::string>& fallback) const {
  return Get<std::vector<std::string>>(impl_->root, key, fallback, "a list of strings");
}

std::string Config::Dump() const {
  YAML::Emitter out;
  out << impl_->root;
  return out.c_str();
}

Config Config::Section(const std::string& key) const {
  Config out;
  const YAML::Node node = Find(impl_->root, key);
  if (node.IsDefined() && node.IsMap()) out.impl_->root = YAML::Clone(node);
  out.source_ = source_ + ":" + key;
  return out;
}

}  // namespace altpilot

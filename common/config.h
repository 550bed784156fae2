#ifndef ALTPILOT_COMMON_CONFIG_H_
#define ALTPILOT_COMMON_CONFIG_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace altpilot {

// Configuration: a YAML file, then `key.path=value` overrides (command-line flags win over the
// file). Keys are dotted paths into nested maps ("map.store.path"). Typed getters return the
// default when the key is absent and an INVALID_ARGUMENT naming the key when the value has the
// wrong type, so a typo'd value never silently becomes a default. Cheap to copy (shared, and
// copy-on-write is not needed: a Config is filled once at startup, then only read).
class Config {
 public:
  Config();
  // An empty path gives an empty config (all defaults).
  static absl::StatusOr<Config> Load(const std::string& path);
  static absl::StatusOr<Config> FromYaml(const std::string& text);

  // "a.b=value"; the value is parsed as YAML (numbers, bools, strings, [lists]).
  absl::Status ApplyOverride(const std::string& assignment);
  absl::Status ApplyOverrides(const std::vector<std::string>& assignments);
  void Set(const std::string& key, const std::string& yaml_value);

  bool Has(const std::string& key) const;
  absl::StatusOr<std::string> GetString(const std::string& key, const std::string& fallback) const;
  absl::StatusOr<double> GetDouble(const std::string& key, double fallback) const;
  absl::StatusOr<int64_t> GetInt(const std::string& key, int64_t fallback) const;
  absl::StatusOr<bool> GetBool(const std::string& key, bool fallback) const;
  absl::StatusOr<std::vector<std::string>> GetStringList(const std::string& key,
                                                         const std::vector<std::string>& fallback) const;
  // The subtree under `key` as a config of its own (empty when absent): one file can hold every
  // service's section (`altpilot up`).
  Config Section(const std::string& key) const;
  // The whole config as YAML (for --print-config and logs).
  std::string Dump() const;
  // Where the config came from (a path or "<defaults>").
  const std::string& source() const { return source_; }

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
  std::string source_ = "<defaults>";
};

}  // namespace altpilot

#endif  // ALTPILOT_COMMON_CONFIG_H_

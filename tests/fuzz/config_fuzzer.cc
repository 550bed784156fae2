// YAML configuration (every service's --config and --set): never a crash, typed getters answer
// a value or an error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto config = altpilot::Config::FromYaml(text);
  if (!config.ok()) return 0;
  for (const char* key : {"server.address", "map.osm", "a", "a.b", "rest.threads"}) {
    (void)config->GetString(key, "");
    (void)config->GetInt(key, 0);
    (void)config->GetDouble(key, 0);
    (void)config->GetBool(key, false);
    (void)config->GetStringList(key, {});
    (void)config->Section(key).Has("x");
  }
  (void)config->ApplyOverride("a.b=" + text.substr(0, 64));
  return 0;
}

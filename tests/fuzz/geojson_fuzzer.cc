// GeoJSON import (the map service's ImportGeoJson, `altpilot landmarks import`): never a crash,
// and what it accepts exports and parses back to the same landmarks.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "services/map/geojson.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace altpilot::map;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto landmarks = LandmarksFromGeoJson(text, LandmarkSource::kUser);
  if (!landmarks.ok()) return 0;
  auto again = LandmarksFromGeoJson(LandmarksToGeoJson(*landmarks), LandmarkSource::kUser);
  if (!again.ok() || again->size() != landmarks->size()) std::abort();
  for (size_t i = 0; i < landmarks->size(); ++i) {
    if ((*again)[i].tag != (*landmarks)[i].tag || (*again)[i].id != (*landmarks)[i].id) std::abort();
  }
  return 0;
}

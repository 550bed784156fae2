// OSM loading (LoadMap, `altpilot map info`): the file goes through libosmium, the road graph and
// the sampling index with the service's limits; never a crash, and the cost bounded by the limits.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "services/map/road_map.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/altpilot-osm-fuzz-" + std::to_string(getpid()) + ".osm";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  altpilot::map::MapOptions options;
  options.max_extent_km = 50;  // a city; keeps each input's sampling small
  options.max_segment_km = 5;
  (void)altpilot::map::RoadMap::Load(path, options);
  return 0;
}

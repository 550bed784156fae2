#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "clients/cli/commands.h"
#include "clients/cli/map_catalog.h"
#include "services/map/geojson.h"
#include "services/map/landmark_catalog.h"
#include "services/map/road_map.h"
#include "services/map/landmark_store_factory.h"

namespace altpilot::cli {
namespace {

using nlohmann::json;

struct Common {
  std::string store;
  std::string encoder = "wordnet";
};

json ToJson(const map::Landmark& lm) {
  json j = {{"id", lm.id},
            {"tag", lm.tag},
            {"lat", lm.position.lat},
            {"lon", lm.position.lon},
            {"source", std::string(map::LandmarkSourceName(lm.source))},
            {"revision", lm.revision}};
  if (!lm.osm_ref.empty()) j["osm_ref"] = lm.osm_ref;
  return j;
}

absl::StatusOr<map::LatLonBox> ParseBbox(const std::string& text) {
  std::vector<std::string> parts = absl::StrSplit(text, ',');
  double v[4];
  if (parts.size() != 4) return absl::InvalidArgumentError("--bbox must be min_lat,min_lon,max_lat,max_lon");
  for (int i = 0; i < 4; ++i) {
    try {
      size_t used = 0;
      v[i] = std::stod(parts[i], &used);
      if (used != parts[i].size()) throw std::invalid_argument(parts[i]);
    } catch (const std::exception&) {
      return absl::InvalidArgumentError(absl::StrCat("--bbox: '", parts[i], "' is not a number"));
    }
  }
  map::LatLonBox box{{v[0], v[1]}, {v[2], v[3]}};
  if (auto s = map::ValidateBox(box); !s.ok()) return s;
  return box;
}

absl::StatusOr<std::string> ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read '", path, "'"));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void AddStoreOption(CLI::App* cmd, Common& c, bool required) {
  auto* opt = cmd->add_option("--store", c.store, "SQLite landmark store (created if missing)");
  if (required) opt->required();
}

}  // namespace

void RegisterLandmarkCommands(CLI::App& app) {
  auto* lm = app.add_subcommand("landmarks", "Language landmarks: search, add, list, delete, import, export");
  lm->require_subcommand(1);
  auto common = std::make_shared<Common>();
  lm->add_option("--encoder", common->encoder, "Text encoder: wordnet (default) or hashing");

  // search
  {
    auto* cmd = lm->add_subcommand("search", "Landmarks whose tag best matches a phrase, best first (JSON)");
    auto map_file = std::make_shared<std::string>();
    auto phrase = std::make_shared<std::string>();
    auto k = std::make_shared<int>(5);
    cmd->add_option("--map", *map_file, "OSM file whose tagged nodes are searched")->required();
    AddStoreOption(cmd, *common, false);
    cmd->add_option("--k", *k, "How many results")->check(CLI::Range(1, 1000));
    cmd->add_option("phrase", *phrase, "What to look for, e.g. \"place where I can sit\"")->required();
    cmd->callback([common, map_file, phrase, k] {
      auto m = map::RoadMap::Load(*map_file);
      Exit(m.status());
      // An in-memory catalog over the map's OSM landmarks plus the store's: searching never writes.
      auto catalog = OpenSearchCatalog(**m, common->store, common->encoder);
      Exit(catalog.status());
      auto results = (*catalog)->Search(*phrase, *k);
      Exit(results.status());
      json out = json::array();
      for (const auto& r : *results) {
        json j = ToJson(r.landmark);
        j["score"] = r.score;
        out.push_back(j);
      }
      std::cout << out.dump() << "\n";
    });
  }
  // add
  {
    auto* cmd = lm->add_subcommand("add", "Add a landmark at a lat/lon (prints it as JSON)");
    auto tag = std::make_shared<std::string>();
    auto lat = std::make_shared<double>(), lon = std::make_shared<double>();
    auto source = std::make_shared<std::string>("user");
    AddStoreOption(cmd, *common, true);
    cmd->add_option("--tag", *tag, "1-3 words, e.g. \"bench\"")->required();
    cmd->add_option("--lat", *lat, "Latitude, degrees")->required();
    cmd->add_option("--lon", *lon, "Longitude, degrees")->required();
    cmd->add_option("--source", *source, "user (default), fleet or osm")->check(CLI::IsMember({"user", "fleet", "osm"}));
    cmd->callback([common, tag, lat, lon, source] {
      auto catalog = OpenCatalog(common->store, common->encoder);
      Exit(catalog.status());
      map::Landmark l;
      l.tag = *tag;
      l.position = {*lat, *lon};
      l.source = *map::ParseLandmarkSource(*source);
      auto c = (*catalog)->Add(l);
      Exit(c.status());
      std::cout << ToJson(c->landmark).dump() << "\n";
    });
  }
  // list
  {
    auto* cmd = lm->add_subcommand("list", "List landmarks (JSON array), optionally inside a box");
    auto bbox = std::make_shared<std::string>();
    auto limit = std::make_shared<size_t>(0);
    AddStoreOption(cmd, *common, true);
    cmd->add_option("--bbox", *bbox, "min_lat,min_lon,max_lat,max_lon");
    cmd->add_option("--limit", *limit, "At most this many (0 = all)");
    cmd->callback([common, bbox, limit] {
      auto store = map::OpenLandmarkStore(common->store);
      Exit(store.status());
      std::optional<map::LatLonBox> box;
      if (!bbox->empty()) {
        auto b = ParseBbox(*bbox);
        Exit(b.status());
        box = *b;
      }
      auto list = (*store)->List(box, *limit);
      Exit(list.status());
      json out = json::array();
      for (const auto& l : *list) out.push_back(ToJson(l));
      std::cout << out.dump() << "\n";
    });
  }
  // delete
  {
    auto* cmd = lm->add_subcommand("delete", "Delete a landmark by id");
    auto id = std::make_shared<std::string>();
    AddStoreOption(cmd, *common, true);
    cmd->add_option("id", *id, "Landmark id")->required();
    cmd->callback([common, id] {
      auto store = map::OpenLandmarkStore(common->store);
      Exit(store.status());
      auto c = (*store)->Delete(*id);
      Exit(c.status());
      std::cout << json{{"deleted", *id}, {"revision", c->revision}}.dump() << "\n";
    });
  }
  // import
  {
    auto* cmd = lm->add_subcommand("import", "Import landmarks from an OSM file's tagged nodes or a GeoJSON file");
    auto osm = std::make_shared<std::string>(), geojson = std::make_shared<std::string>();
    AddStoreOption(cmd, *common, true);
    auto* o1 = cmd->add_option("--map", *osm, "OSM file (idempotent: re-importing adds nothing)");
    auto* o2 = cmd->add_option("--geojson", *geojson, "GeoJSON FeatureCollection of Points (properties.tag)");
    o1->excludes(o2);
    cmd->callback([common, osm, geojson] {
      if (osm->empty() && geojson->empty()) Exit(absl::InvalidArgumentError("give --map FILE or --geojson FILE"));
      std::vector<map::Landmark> lms;
      if (!osm->empty()) {
        auto m = map::RoadMap::Load(*osm);
        Exit(m.status());
        lms = (*m)->osm_landmarks();
      } else {
        auto text = ReadFile(*geojson);
        Exit(text.status());
        auto parsed = map::LandmarksFromGeoJson(*text, map::LandmarkSource::kUser);
        Exit(parsed.status());
        lms = std::move(*parsed);
      }
      auto catalog = OpenCatalog(common->store, common->encoder);
      Exit(catalog.status());
      auto r = (*catalog)->Import(lms);
      Exit(r.status());
      std::cout << json{{"created", r->created}, {"updated", r->updated}, {"unchanged", r->unchanged}}.dump() << "\n";
    });
  }
  // export
  {
    auto* cmd = lm->add_subcommand("export", "Export landmarks as GeoJSON");
    auto out = std::make_shared<std::string>();
    AddStoreOption(cmd, *common, true);
    cmd->add_option("--out", *out, "Output file (default: stdout)");
    cmd->callback([common, out] {
      auto store = map::OpenLandmarkStore(common->store);
      Exit(store.status());
      auto list = (*store)->List(std::nullopt, 0);
      Exit(list.status());
      const std::string text = map::LandmarksToGeoJson(*list);
      if (out->empty()) {
        std::cout << text << "\n";
        return;
      }
      std::ofstream f(*out, std::ios::trunc);
      f << text << "\n";
      if (!f) Exit(absl::PermissionDeniedError(absl::StrCat("cannot write '", *out, "'")));
      std::cerr << list->size() << " landmarks written to " << *out << "\n";
    });
  }
}

}  // namespace altpilot::cli

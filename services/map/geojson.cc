#include "services/map/geojson.h"

#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "common/json/untrusted_json.h"

namespace altpilot::map {

using nlohmann::json;

std::string LandmarksToGeoJson(const std::vector<Landmark>& landmarks) {
  json features = json::array();
  for (const auto& lm : landmarks) {
    json props = {{"tag", lm.tag},
                  {"source", std::string(LandmarkSourceName(lm.source))},
                  {"created_ms", lm.created_ms},
                  {"updated_ms", lm.updated_ms}};
    if (!lm.osm_ref.empty()) props["osm_ref"] = lm.osm_ref;
    json f = {{"type", "Feature"},
              {"geometry", {{"type", "Point"}, {"coordinates", {lm.position.lon, lm.position.lat}}}},
              {"properties", props}};
    if (!lm.id.empty()) f["id"] = lm.id;
    features.push_back(std::move(f));
  }
  // Lenient: a store written before tags were checked strictly may hold invalid UTF-8; an export
  // must still answer (U+FFFD in its place), not throw.
  return altpilot::json::DumpLenient(json{{"type", "FeatureCollection"}, {"features", std::move(features)}}, 2);
}

absl::StatusOr<std::vector<Landmark>> LandmarksFromGeoJson(std::string_view text, LandmarkSource default_source) {
  // The document is walked by reference: a copy of an untrusted tree would be work (and, deep
  // enough, stack) proportional to what an attacker sends.
  auto parsed = altpilot::json::ParseUntrustedJson(text, "GeoJSON");
  if (!parsed.ok()) return parsed.status();
  const json& doc = *parsed;
  using altpilot::json::Member;
  const json* type = doc.is_object() ? Member(doc, "type") : nullptr;
  if (type == nullptr || !type->is_string()) {
    return absl::InvalidArgumentError("GeoJSON: expected an object with a \"type\"");
  }
  const json single = *type == "Feature" ? json::array({doc}) : json();
  const json* features = nullptr;
  if (*type == "FeatureCollection") {
    features = Member(doc, "features");
    if (features == nullptr || !features->is_array()) {
      return absl::InvalidArgumentError("GeoJSON: FeatureCollection without a \"features\" array");
    }
  } else if (*type == "Feature") {
    features = &single;
  } else {
    return absl::InvalidArgumentError("GeoJSON: type must be FeatureCollection or Feature");
  }
  std::vector<Landmark> out;
  for (size_t i = 0; i < features->size(); ++i) {
    const json& f = (*features)[i];
    auto fail = [&](const std::string& why) {
      return absl::InvalidArgumentError(absl::StrCat("GeoJSON feature ", i, ": ", why));
    };
    if (!f.is_object()) return fail("not an object");
    const json* g = Member(f, "geometry");
    if (g == nullptr || !g->is_object()) return fail("no geometry");
    const json* g_type = Member(*g, "type");
    if (g_type == nullptr || !g_type->is_string() || *g_type != "Point") return fail("geometry must be a Point");
    const json* coords = Member(*g, "coordinates");
    if (coords == nullptr || !coords->is_array() || coords->size() < 2 || !(*coords)[0].is_number() ||
        !(*coords)[1].is_number()) {
      return fail("coordinates must be [lon, lat]");
    }
    Landmark lm;
    lm.position = {(*coords)[1].get<double>(), (*coords)[0].get<double>()};
    lm.source = default_source;
    const json* props = Member(f, "properties");
    if (props != nullptr && !props->is_object()) props = nullptr;
    const auto string_property = [&](const char* key) -> const std::string* {
      const json* v = props == nullptr ? nullptr : Member(*props, key);
      return v != nullptr && v->is_string() ? &v->get_ref<const std::string&>() : nullptr;
    };
    if (const std::string* tag = string_property("tag")) {
      lm.tag = *tag;
    } else if (const std::string* name = string_property("name")) {
      lm.tag = *name;
    } else {
      return fail("properties.tag (a string) is missing");
    }
    for (const char* optional : {"source", "osm_ref"}) {
      const json* v = props == nullptr ? nullptr : Member(*props, optional);
      if (v != nullptr && !v->is_string() && !v->is_null()) return fail(absl::StrCat("properties.", optional, " must be a string"));
    }
    if (const std::string* source = string_property("source")) {
      auto src = ParseLandmarkSource(*source);
      if (!src.ok()) return fail(std::string(src.status().message()));
      lm.source = *src;
    }
    if (const std::string* osm_ref = string_property("osm_ref")) lm.osm_ref = *osm_ref;
    if (const json* id = Member(f, "id")) {
      if (id->is_string()) lm.id = id->get<std::string>();
      else if (id->is_number_integer()) lm.id = std::to_string(id->get<int64_t>());
      else if (!id->is_null()) return fail("id must be a string or an integer");
    }
    lm.tag = NormalizeTag(lm.tag);
    if (auto s = ValidateLandmark(lm); !s.ok()) return fail(std::string(s.message()));
    out.push_back(std::move(lm));
  }
  return out;
}

}  // namespace altpilot::map

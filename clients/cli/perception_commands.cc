#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "clients/cli/commands.h"
#include "clients/cli/sensor_files.h"
#include "services/perception/server/perception_server.h"
#include "services/perception/server/serialization.h"
#include "services/sim/server/serialization.h"
#include "services/sim/simulator.h"

namespace altpilot::cli {
namespace {

struct ShowFlags {
  std::string map, at, out;
  double heading_deg = 0.0;
  uint64_t seed = 1;
  double radius_m = 40.0;
};

// Landmarks to look for: every landmark kind of object (distractors are in no map) within `radius`
// of the car, plus kinds that are not there (their best similarity shows what a miss looks like).
std::vector<std::string> QueryTags(const sim::Simulator& s, double radius) {
  std::set<std::string> tags;
  const Eigen::Vector2d car = s.truth().pose.translation();
  for (const auto& o : s.world().objects()) {
    if (!o.distractor && (o.position - car).norm() <= radius) tags.insert(o.tag);
  }
  for (const char* absent : {"fountain", "telephone booth", "statue"}) tags.insert(absent);
  return {tags.begin(), tags.end()};
}

absl::Status Show(const ShowFlags& f) {
  std::vector<std::string> parts = absl::StrSplit(f.at, ',');
  if (parts.size() != 2) return absl::InvalidArgumentError("--at must be LAT,LON");
  sim::Scenario scenario;
  scenario.map_path = f.map;
  try {
    scenario.start_latlon = geo::LatLon{std::stod(parts[0]), std::stod(parts[1])};
  } catch (const std::exception&) {
    return absl::InvalidArgumentError("--at must be LAT,LON");
  }
  scenario.start_heading = f.heading_deg * M_PI / 180.0;
  scenario.seed = f.seed;
  scenario.world.placement.seed = f.seed;
  auto simulator = sim::Simulator::Create(scenario);
  if (!simulator.ok()) return simulator.status();
  const sim::SensorFrame frame = (*simulator)->Sense();

  // The same path as over the wire: simulator frame → SensorFrame proto → perception input.
  const v1::SensorFrame wire = sim::server::ToProto(frame, scenario);
  perception::server::PerceptionServerConfig config;
  auto text = text::MakeTextEncoder(config.text_encoder);
  if (!text.ok()) return text.status();
  std::shared_ptr<const text::TextEncoder> shared_text(std::move(*text));
  auto perception = perception::server::MakePerception(config, shared_text);
  if (!perception.ok()) return perception.status();
  auto input = perception::server::FromProto(wire, config.perception.max_points);
  if (!input.ok()) return input.status();
  auto out = (*perception)->Process(*input);
  if (!out.ok()) return out.status();

  const std::vector<std::string> tags = QueryTags(**simulator, f.radius_m);
  Eigen::MatrixXf queries(shared_text->dimension(), static_cast<Eigen::Index>(tags.size()));
  for (size_t k = 0; k < tags.size(); ++k) queries.col(k) = *shared_text->Encode(tags[k]);
  auto matches = (*perception)->Match(*input, *out, queries);
  if (!matches.ok()) return matches.status();

  std::error_code ec;
  std::filesystem::create_directories(f.out, ec);
  if (ec) return absl::PermissionDeniedError(absl::StrCat("cannot create ", f.out, ": ", ec.message()));
  if (auto s = WriteMaskPng(out->road_mask, f.out + "/bev.png"); !s.ok()) return s;
  if (auto s = WriteEsdfPng(out->esdf, f.out + "/esdf.png"); !s.ok()) return s;

  // Each match with the error to the nearest true object of that kind (vehicle frame).
  const geo::Pose2 pose = (*simulator)->truth().pose;
  nlohmann::json list = nlohmann::json::array();
  for (const auto& m : *matches) {
    nlohmann::json j = {{"tag", tags[m.landmark]},
                        {"similarity", m.similarity},
                        {"cosine", m.cosine},
                        {"found", m.point >= 0},
                        {"position", {m.position.x(), m.position.y(), m.position.z()}}};
    double best = 1e18;
    for (const auto& o : (*simulator)->world().objects()) {
      if (o.tag != tags[m.landmark]) continue;
      const Eigen::Vector2d rel = pose.inverse() * o.position;
      best = std::min(best, (rel - m.position.head<2>().cast<double>()).norm());
    }
    if (best < 1e17) j["error_to_nearest_true_m"] = best;
    list.push_back(j);
  }
  const nlohmann::json doc = {{"pose", {pose.x(), pose.y(), pose.theta()}},
                              {"points", input->scan.size()},
                              {"road_points", out->road_points},
                              {"feature_points", out->feature_points.size()},
                              {"timing_ms",
                               {{"segmentation", out->times.segmentation_ms},
                                {"bev", out->times.bev_ms},
                                {"esdf", out->times.esdf_ms},
                                {"features", out->times.features_ms}}},
                              {"matches", list}};
  std::ofstream(f.out + "/matches.json") << doc.dump(2) << "\n";
  std::cout << doc.dump() << "\n";
  return absl::OkStatus();
}

}  // namespace

void RegisterPerceptionCommands(CLI::App& app) {
  auto* cmd = app.add_subcommand("perception", "Road segmentation, BEV/ESDF and landmark matching on a frame");
  cmd->require_subcommand(1);
  auto flags = std::make_shared<ShowFlags>();
  auto* show = cmd->add_subcommand("show", "Simulate a frame at a pose and write bev.png, esdf.png, matches.json");
  show->add_option("--map", flags->map, "OSM file")->required();
  show->add_option("--at", flags->at, "LAT,LON of the vehicle, on a road")->required();
  show->add_option("--heading", flags->heading_deg, "Degrees counter-clockwise from east");
  show->add_option("--out", flags->out, "Output directory")->required();
  show->add_option("--seed", flags->seed, "Seed of the simulated world and sensor noise");
  show->add_option("--radius", flags->radius_m, "Look for the kinds of landmarks within this distance (m)");
  show->callback([flags] { Exit(Show(*flags)); });
}

}  // namespace altpilot::cli

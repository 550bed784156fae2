#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "clients/cli/commands.h"
#include "clients/cli/flag_parsing.h"
#include "clients/cli/sensor_files.h"
#include "common/logging.h"
#include "services/sim/feature_statistics.h"
#include "services/sim/server/sim_server.h"
#include "services/sim/simulator.h"

namespace altpilot::cli {
namespace {

struct RenderFlags {
  std::string map;
  std::string at;
  double heading_deg = 0.0;
  std::string out;
  uint64_t seed = 1;
  bool oracle_features = false;
};

// features.json: how the delivered features relate to the truth, per object in view.
nlohmann::json FeaturesJson(const sim::Simulator& simulator, const sim::SensorFrame& frame) {
  const auto& objects = simulator.world().objects();
  std::vector<bool> mapped(objects.size(), false);
  for (const auto& l : simulator.world_landmarks()) {
    if (l.world_object >= 0 && static_cast<size_t>(l.world_object) < mapped.size()) mapped[l.world_object] = l.mapped;
  }
  nlohmann::json out = {{"objects", nlohmann::json::array()}};
  sim::FrameFeatureStatistics stats;
  if (simulator.feature_encoder() != nullptr) {
    stats = sim::ComputeFeatureStatistics(frame.camera, frame.features, *simulator.feature_encoder(), objects, mapped,
                                          simulator.truth().pose.translation());
  }
  for (const auto& o : stats.objects) {
    out["objects"].push_back({{"tag", o.tag},
                              {"mapped", o.mapped},
                              {"distractor", o.distractor},
                              {"distance_m", o.distance_m},
                              {"pixels", o.pixels},
                              {"cos_own", o.cos_own},
                              {"cos_best_other", o.cos_best_other},
                              {"best_other_tag", o.best_other_tag},
                              {"cos_background", o.cos_background}});
  }
  out["landmark_objects"] = stats.landmark_objects;
  out["cos_own_mean"] = stats.cos_own_mean;
  out["cos_best_other_mean"] = stats.cos_best_other_mean;
  out["cos_background_mean"] = stats.cos_background_mean;
  return out;
}

absl::Status Render(const RenderFlags& f) {
  auto at = ParseLatLon(f.at, "--at");
  if (!at.ok()) return at.status();
  sim::Scenario scenario;
  scenario.map_path = f.map;
  scenario.start_latlon = *at;
  scenario.start_heading = f.heading_deg * M_PI / 180.0;
  scenario.seed = f.seed;
  scenario.world.placement.seed = f.seed;
  scenario.features.oracle = f.oracle_features;
  auto simulator = sim::Simulator::Create(scenario);
  if (!simulator.ok()) return simulator.status();
  const auto t0 = std::chrono::steady_clock::now();
  sim::SensorFrame frame = (*simulator)->Sense();
  const double sense_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  std::error_code ec;
  std::filesystem::create_directories(f.out, ec);
  if (ec) return absl::PermissionDeniedError(absl::StrCat("cannot create ", f.out, ": ", ec.message()));
  if (auto s = WritePcd(frame.lidar, f.out + "/scan.pcd"); !s.ok()) return s;
  if (auto s = WriteLabelPng(frame.camera, f.out + "/labels.png"); !s.ok()) return s;
  if (auto s = WriteCameraPng(frame.camera, f.out + "/camera.png"); !s.ok()) return s;
  const nlohmann::json features = FeaturesJson(**simulator, frame);
  {
    std::ofstream json(f.out + "/features.json");
    json << features.dump(2) << "\n";
    if (!json.good()) return absl::PermissionDeniedError(absl::StrCat("cannot write ", f.out, "/features.json"));
  }

  std::map<std::string, int> point_classes, pixel_classes;
  for (const auto& p : frame.lidar) point_classes[sim::SurfaceClassName(p.surface)]++;
  std::map<std::string, int> visible;
  for (sim::Label l : frame.camera.labels) {
    if (sim::IsLandmarkLabel(l)) {
      pixel_classes["landmark"]++;
      const size_t object = l - sim::kFirstLandmarkLabel;
      const auto& objects = (*simulator)->world().objects();
      visible[object < objects.size() ? objects[object].tag : "object"]++;
    } else {
      pixel_classes[sim::SurfaceClassName(static_cast<sim::SurfaceClass>(l))]++;
    }
  }
  const auto truth = (*simulator)->truth();
  std::cout << nlohmann::json{{"out", f.out},
                              {"pose", {truth.pose.x(), truth.pose.y(), truth.pose.theta()}},
                              {"points", frame.lidar.size()},
                              {"point_classes", point_classes},
                              {"pixel_classes", pixel_classes},
                              {"landmark_pixels", visible},
                              {"landmark_objects", (*simulator)->world().objects().size()},
                              {"cos_own_mean", features["cos_own_mean"]},
                              {"cos_best_other_mean", features["cos_best_other_mean"]},
                              {"cos_background_mean", features["cos_background_mean"]},
                              {"world_build_ms", (*simulator)->build_ms()},
                              {"sense_ms", sense_ms}}
                   .dump()
            << "\n";
  return absl::OkStatus();
}

}  // namespace

void RegisterSimCommands(CLI::App& app) {
  auto* sim_cmd = app.add_subcommand("sim", "The simulator: a world built from OSM with LiDAR, camera, odometry");
  sim_cmd->require_subcommand(1);
  auto flags = std::make_shared<RenderFlags>();
  auto* render = sim_cmd->add_subcommand("render", "Write what the car sees at a pose: scan.pcd, labels.png, camera.png, features.json");
  render->add_option("--map", flags->map, "OSM file")->required();
  render->add_option("--at", flags->at, "LAT,LON of the vehicle (rear axle), on a road")->required();
  render->add_option("--heading", flags->heading_deg,
                     "Direction the vehicle faces, degrees counter-clockwise from east (0 = east, 90 = north)");
  render->add_option("--out", flags->out, "Output directory")->required();
  render->add_option("--seed", flags->seed, "Seed of sensor noise and landmark placement");
  render->add_flag("--oracle-features", flags->oracle_features,
                   "Near-oracle vision-language features (the ablation model) instead of the realistic one");
  render->callback([flags] { Exit(Render(*flags)); });
}

}  // namespace altpilot::cli

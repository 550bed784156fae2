// `altpilot replay FILE.mcap`: localization re-run on a recorded drive's sensor frames.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "altpilot/v1/map.pb.h"
#include "clients/cli/commands.h"
#include "clients/cli/mission_runner.h"
#include "clients/eval/run_backend.h"
#include "common/mcap/mcap.h"
#include "foxglove/foxglove.pb.h"
#include "services/localization/observation_model.h"
#include "services/map/road_map.h"

namespace altpilot::cli {
namespace {

struct ReplayFlags {
  std::string file, method;
  bool json = false;
  bool trace = false;
  std::vector<std::string> overrides;  // localization config on top of the recorded drive's
};

// The first pass: the drive's settings, its map and the channels' topics.
struct Recording {
  std::map<std::string, std::string> settings;
  std::string given_map;
  std::map<uint16_t, std::string> topics;
};

absl::StatusOr<Recording> ReadRecording(const std::string& path) {
  auto info = mcap::ReadFile(path, [](const mcap::Message&) { return absl::OkStatus(); });
  if (!info.ok()) return info.status();
  Recording r;
  for (const auto& [name, m] : info->metadata) {
    if (name == "altpilot.drive") r.settings = m;
  }
  for (const auto& a : info->attachments) {
    if (a.name == "given_map.osm") r.given_map = a.data;
  }
  for (const auto& [id, ch] : info->channels) r.topics[id] = ch.topic;
  if (r.given_map.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(path, " has no given_map.osm attachment: not a drive recording"));
  }
  return r;
}

// The scan's arrays back from the /lidar point cloud the recorder wrote (drive_recorder.cc).
absl::Status FillScan(const foxglove::PointCloud& cloud, v1::LidarScan* scan) {
  std::map<std::string, uint32_t> offset;
  for (const auto& f : cloud.fields()) offset[f.name()] = f.offset();
  const uint32_t stride = cloud.point_stride();
  if (stride == 0 || cloud.data().size() % stride != 0 || !offset.count("x") || !offset.count("y") ||
      !offset.count("z")) {
    return absl::DataLossError("replay: a /lidar point cloud is not laid out as recorded (x, y, z, stride)");
  }
  for (const auto& [name, off] : offset) {
    if (off + 4 > stride) return absl::DataLossError(absl::StrCat("replay: /lidar field ", name, " beyond the stride"));
  }
  const size_t n = cloud.data().size() / stride;
  const char* d = cloud.data().data();
  auto f32 = [&](size_t i, uint32_t off) {
    float v;
    std::memcpy(&v, d + i * stride + off, 4);
    return v;
  };
  for (size_t i = 0; i < n; ++i) {
    scan->add_x(f32(i, offset["x"]));
    scan->add_y(f32(i, offset["y"]));
    scan->add_z(f32(i, offset["z"]));
    if (offset.count("intensity")) scan->add_intensity(f32(i, offset["intensity"]));
    if (offset.count("ring")) {
      uint32_t r;
      std::memcpy(&r, d + i * stride + offset["ring"], 4);
      scan->add_ring(r);
    }
    if (offset.count("azimuth")) scan->add_azimuth(f32(i, offset["azimuth"]));
  }
  return absl::OkStatus();
}

template <typename M>
absl::Status Parse(const mcap::Message& m, const std::string& topic, M* out) {
  if (!out->ParseFromArray(m.data.data(), static_cast<int>(m.data.size()))) {
    return absl::DataLossError(absl::StrCat("replay: the ", topic, " message at ", m.log_time, " ns does not parse"));
  }
  return absl::OkStatus();
}

absl::Status Run(const ReplayFlags& f) {
  const auto wall0 = std::chrono::steady_clock::now();
  auto rec = ReadRecording(f.file);
  if (!rec.ok()) return rec.status();
  const std::string recorded_method = rec->settings.count("method") ? rec->settings.at("method") : "altpilot";
  const std::string method = f.method.empty() ? recorded_method : f.method;
  std::vector<std::string> overrides;
  if (auto it = rec->settings.find("localization_overrides"); it != rec->settings.end() && !it->second.empty()) {
    overrides = absl::StrSplit(it->second, '\n');
  }
  for (const std::string& o : f.overrides) {
    if (o.rfind("localization.", 0) != 0) {
      return absl::InvalidArgumentError(absl::StrCat("replay --set ", o, ": replay re-runs localization only; "
                                                     "its keys start with localization."));
    }
  }
  for (const std::string& o : LocalizationOverrides(f.overrides)) overrides.push_back(o);
  if (auto s = eval::ValidateLocalizationOverrides(overrides); !s.ok()) return s;
  auto backend = eval::MakeInProcessBackend(overrides);
  if (!backend.ok()) return backend.status();
  // The car's map, as the drive's services loaded it: from a file.
  const std::string map_path =
      (std::filesystem::temp_directory_path() / absl::StrCat("altpilot-replay-", getpid(), ".osm")).string();
  {
    std::ofstream out(map_path, std::ios::binary | std::ios::trunc);
    out << rec->given_map;
    if (!out) return absl::PermissionDeniedError(absl::StrCat("replay: cannot write ", map_path));
  }
  struct Cleanup {
    std::string path;
    ~Cleanup() { std::filesystem::remove(path); }
  } cleanup{map_path};
  if (auto s = (*backend)->LoadMap(map_path); !s.ok()) return s;
  auto road_map = map::RoadMap::Load(map_path);
  if (!road_map.ok()) return road_map.status();

  v1::ListLandmarksResponse landmarks;
  v1::SensorFrame frame;
  bool have_frame = false, frame_perceived = false, initialized = false;
  v1::PoseEstimate estimate;
  EstimateScore score;
  double distance_m = 0, max_difference_m = 0;
  int frames = 0, compared = 0;
  auto replay = [&](const mcap::Message& m) -> absl::Status {
    const std::string& topic = rec->topics.at(m.channel_id);
    if (topic == "/map/landmarks") return Parse(m, topic, &landmarks);
    if (topic == "/localization/initialize") {
      v1::InitializeRequest init;
      if (auto s = Parse(m, topic, &init); !s.ok()) return s;
      init.mutable_config()->set_method(method);
      init.mutable_config()->set_use_given_landmarks(true);
      init.mutable_config()->clear_landmarks();
      for (const v1::Landmark& l : landmarks.landmarks()) {
        auto* e = init.mutable_config()->add_landmarks();
        e->set_id(l.id());
        const Eigen::Vector2d p = (*road_map)->projection().ToMap({l.position().lat(), l.position().lon()});
        e->mutable_position_map()->set_x(p.x());
        e->mutable_position_map()->set_y(p.y());
        e->set_tag(l.tag());
      }
      initialized = true;
      return (*backend)->Initialize(init, &estimate);
    }
    if (topic == "/vehicle/frame") {
      have_frame = true;
      frame_perceived = false;
      ++frames;
      return Parse(m, topic, &frame);
    }
    if (topic == "/lidar" && have_frame && frame.lidar().x_size() == 0) {
      foxglove::PointCloud cloud;
      if (auto s = Parse(m, topic, &cloud); !s.ok()) return s;
      return FillScan(cloud, frame.mutable_lidar());
    }
    if (topic == "/perception/result") {
      frame_perceived = true;  // the drive's perception answered for this frame: replay's runs too
      return absl::OkStatus();
    }
    if (topic == "/localization/update") {
      if (!initialized || !have_frame) return absl::OkStatus();
      v1::UpdateRequest up;
      if (auto s = Parse(m, topic, &up); !s.ok()) return s;
      if (frame_perceived) {
        v1::ProcessRequest preq;
        *preq.mutable_frame() = frame;
        *preq.mutable_landmarks() = estimate.landmark_queries();
        preq.set_ground_samples(estimate.ground_samples());
        if (auto s = (*backend)->Process(preq, up.mutable_perception()); !s.ok()) return s;
      }
      return (*backend)->Update(up, &estimate);
    }
    if (topic == "/localization/estimate" && method == recorded_method && initialized) {
      v1::PoseEstimate recorded;
      if (auto s = Parse(m, topic, &recorded); !s.ok()) return s;
      const auto& a = recorded.pose().pose();
      const auto& b = estimate.pose().pose();
      max_difference_m = std::max(max_difference_m, std::hypot(a.x() - b.x(), a.y() - b.y()));
      ++compared;
      return absl::OkStatus();
    }
    if (topic == "/mission/status" && initialized) {
      v1::MissionStatus st;
      if (auto s = Parse(m, topic, &st); !s.ok()) return s;
      if (st.tick() > 0 && st.has_truth()) {
        score.Add(estimate, st.truth_pose(), st.truth_distance_m());
        distance_m = st.truth_distance_m();
        if (f.trace) {
          const auto& e = estimate.pose().pose();
          const auto& g = st.truth_pose();
          std::fprintf(stderr, "trace tick=%llu d=%.1f err=%.2f var=%.2f scale=%.3f health=%s rec=%d n=%u\n",
                       static_cast<unsigned long long>(st.tick()), st.truth_distance_m(),
                       std::hypot(e.x() - g.x(), e.y() - g.y()), estimate.position_variance_m2(),
                       estimate.odometry_scale(), v1::LocalizationHealth_Name(estimate.health()).c_str(),
                       estimate.recovering() ? 1 : 0, estimate.particle_count());
        }
      }
    }
    return absl::OkStatus();
  };
  auto info = mcap::ReadFile(f.file, replay);
  if (!info.ok()) return info.status();
  if (!initialized) return absl::InvalidArgumentError(absl::StrCat(f.file, " has no /localization/initialize message"));
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  nlohmann::json j;
  j["file"] = f.file;
  j["method"] = method;
  j["recorded_method"] = recorded_method;
  j["ape_mean_m"] = score.ape_mean_m();
  j["distance_m"] = distance_m;
  j["converged_after_m"] =
      score.converged_after_m() < 0 ? nlohmann::json(nullptr) : nlohmann::json(score.converged_after_m());
  j["ticks"] = score.ticks();
  j["frames"] = frames;
  j["wall_s"] = wall_s;
  // Against the drive's own estimates, tick by tick (same method only).
  j["max_estimate_difference_m"] = compared > 0 ? nlohmann::json(max_difference_m) : nlohmann::json(nullptr);
  std::ostream& log = f.json ? std::cerr : std::cout;
  log << "replay   " << f.file << ": " << frames << " frames, " << method
      << (method == recorded_method ? "" : " (recorded: " + recorded_method + ")") << ", mean position error "
      << score.ape_mean_m() << " m over " << distance_m << " m";
  if (compared > 0) log << ", largest difference from the drive's estimates " << max_difference_m << " m";
  log << ", " << wall_s << " s\n";
  if (f.json) std::cout << j.dump() << std::endl;
  return absl::OkStatus();
}

}  // namespace

void RegisterReplayCommand(CLI::App& app) {
  auto f = std::make_shared<ReplayFlags>();
  auto* cmd = app.add_subcommand("replay", "Re-run localization on a recorded drive (drive|demo --record FILE.mcap)");
  cmd->add_option("file", f->file, "The MCAP recording")->required();
  cmd->add_option("--method", f->method, "Localization method (default: the recorded drive's)")
      ->check(CLI::IsMember(localization::MethodNames()));
  cmd->add_flag("--json", f->json,
                "Print one JSON object (the last line): ape_mean_m, distance_m, converged_after_m, "
                "ticks, wall_s, max_estimate_difference_m");
  cmd->add_option("--set", f->overrides,
                  "Localization config override key.path=value on top of the recorded drive's (repeatable), "
                  "e.g. --set localization.filter.motion_scale_walk_sd=0.005: the same frames under other settings");
  cmd->add_flag("--trace", f->trace,
                "One stderr line per tick: distance driven, error against the truth, spread, odometry scale, "
                "health, recovering, particles");
  cmd->callback([f] { Exit(Run(*f)); });
}

}  // namespace altpilot::cli

// Perception benchmarks on real maps (never run by ctest):
//   perception_bench --maps DIR [google benchmark flags]
// DIR holds krems.osm.gz and carla-town01.osm (scripts/bench.sh passes the shared maps folder).
// VLP-16 scans are simulated once at poses on the road centerlines; the benchmarks time road
// segmentation, the BEV road mask and the ESDF per scan, one thread. The baseline in the same
// process is the segmentation as a bare plane fit (no curb cues, no level or step tests), so the
// summary's ratio is the price of the curb and star-search stages. The accuracy against the
// simulator's truth on the same frames is printed after the timings: point precision/recall of
// kRoad, and the BEV IoU and ESDF sign (cells > 0.5 m from the true edge) within 12 m of the
// sensor, on cells the sensor sees.
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <random>

#include <benchmark/benchmark.h>

#include "tests/bench/bench_support.h"

#include "services/map/road_map.h"
#include "services/perception/bev.h"
#include "services/perception/feature_points.h"
#include "services/perception/landmark_matcher.h"
#include "services/perception/sim_camera.h"
#include "services/perception/feature_image_encoder.h"
#include "services/sim/sim_feature_encoder.h"
#include "services/perception/internal/road_evaluation.h"
#include "services/perception/road_segmentation.h"
#include "services/sim/sensors.h"
#include "services/sim/world.h"

namespace altpilot::perception {
namespace {

std::string g_maps_dir;
constexpr int kPoses = 8;
constexpr double kRegionRadiusM = 12.0;
constexpr double kEdgeMarginM = 0.5;

struct Frame {
  geo::Pose2 pose;
  std::vector<sim::LidarPoint> points;  // sensor frame, with truth
  std::vector<ScanPoint> scan;          // vehicle frame
};

struct Scene {
  std::shared_ptr<const map::RoadMap> map;
  std::unique_ptr<sim::World> world;
  std::vector<Frame> frames;
};

// One scene per map: the world and the frames at kPoses centerline poses, simulated once.
Scene& SceneFor(const std::string& name) {
  static std::map<std::string, Scene> scenes;
  Scene& s = scenes[name];
  if (s.world) return s;
  auto m = map::RoadMap::Load(g_maps_dir + "/" + name);
  if (!m.ok()) {
    std::cerr << m.status() << "\n";
    std::exit(2);
  }
  s.map = *m;
  auto w = sim::World::Build(s.map, {});
  if (!w.ok()) {
    std::cerr << w.status() << "\n";
    std::exit(2);
  }
  s.world = std::move(*w);
  const sim::LidarOptions lidar;
  std::mt19937_64 rng(1);
  for (const auto& pose : internal::CenterlinePoses(*s.map, kPoses, 3)) {
    Frame f{pose, sim::SimulateLidar(*s.world, pose, lidar, rng), {}};
    f.scan = internal::ToVehicleScan(f.points, lidar);
    s.frames.push_back(std::move(f));
  }
  return s;
}

// The set L and its features for every frame of a scene (camera rendered, LiDAR projected, pixels
// encoded by the simulator's feature model), and K = 20 landmark text features: the matching
// benchmark's inputs.
struct MatchData {
  std::vector<std::vector<FeaturePoint>> points;
  std::vector<Eigen::MatrixXf> features;
  Eigen::MatrixXf landmarks;
};

MatchData& MatchDataFor(const std::string& name) {
  static std::map<std::string, MatchData> cache;
  MatchData& d = cache[name];
  if (!d.points.empty()) return d;
  Scene& s = SceneFor(name);
  std::shared_ptr<const text::TextEncoder> text(std::move(*text::MakeTextEncoder({})));
  auto sim_encoder = sim::SimFeatureEncoder::Create(text, s.world->objects(), 7, sim::SimFeatureOptions{});
  const FeatureImageEncoder encoder(text->dimension());
  const sim::CameraOptions camera;
  const CameraModel model = CameraModelOf(camera);
  for (const Frame& f : s.frames) {
    const sim::LabelImage image = sim::RenderCamera(*s.world, f.pose, camera);
    const sim::QuantizedFeatureImage q = sim::Quantize(*(*sim_encoder)->Encode(image, 7));
    const CameraImage in{image.width, image.height, {q.grid_width, q.grid_height, q.patch_px, q.dimension, q.scale, q.values}};
    auto pts = FilterOccludedPoints(ProjectIntoImage(f.scan, model), model);
    std::vector<Eigen::Vector2i> pixels;
    for (const auto& p : pts) pixels.emplace_back(p.u, p.v);
    d.features.push_back(*encoder.EncodePixels(in, pixels, 7));
    d.points.push_back(std::move(pts));
  }
  const char* tags[] = {"bench", "street lamp", "stop sign", "traffic signals", "bus stop", "fountain", "mailbox",
                        "fire hydrant", "trash can", "atm", "information board", "bicycle parking", "tree",
                        "telephone booth", "cafe", "restaurant", "pharmacy", "yield sign", "crosswalk", "kiosk"};
  d.landmarks.resize(text->dimension(), 20);
  for (int k = 0; k < 20; ++k) d.landmarks.col(k) = *text->Encode(tags[k]);
  return d;
}

void BM_Match(benchmark::State& state, const std::string& name, bool loop) {
  MatchData& d = MatchDataFor(name);
  size_t i = 0, points = 0;
  for (auto _ : state) {
    const size_t f = i++ % d.points.size();
    points += d.points[f].size();
    auto m = loop ? MatchLandmarksLoop(d.points[f], d.features[f], d.landmarks)
                  : MatchLandmarks(d.points[f], d.features[f], d.landmarks);
    benchmark::DoNotOptimize(m);
  }
  state.counters["points"] = static_cast<double>(points) / static_cast<double>(state.iterations());
}

RoadSegmentationOptions PlaneOnly() {
  RoadSegmentationOptions o;
  o.curb_min_step_m = 10.0;
  o.curb_min_angle_deg = 179.0;
  o.road_max_height_m = o.ground_band_m;
  return o;
}

std::vector<PointLabel> SegmentOrDie(const std::vector<ScanPoint>& scan, const RoadSegmentationOptions& o,
                                     internal::ScanSectors* sectors = nullptr) {
  auto labels = SegmentRoad(scan, o, 500000, sectors);
  if (!labels.ok()) {
    std::cerr << labels.status() << "\n";
    std::exit(2);
  }
  return std::move(*labels);
}

void BM_Segment(benchmark::State& state, const std::string& name, const RoadSegmentationOptions& o) {
  const Scene& s = SceneFor(name);
  size_t i = 0, points = 0;
  for (auto _ : state) {
    const Frame& f = s.frames[i++ % s.frames.size()];
    benchmark::DoNotOptimize(SegmentRoad(f.scan, o));
    points += f.scan.size();
  }
  state.counters["points"] = static_cast<double>(points) / state.iterations();
}

void BM_RoadMask(benchmark::State& state, const std::string& name) {
  const Scene& s = SceneFor(name);
  std::vector<std::vector<PointLabel>> labels;
  for (const auto& f : s.frames) labels.push_back(SegmentOrDie(f.scan, {}));
  size_t i = 0;
  for (auto _ : state) {
    const size_t k = i++ % s.frames.size();
    benchmark::DoNotOptimize(BuildRoadMask(s.frames[k].scan, labels[k], {}));
  }
}

void BM_Esdf(benchmark::State& state, const std::string& name) {
  const Scene& s = SceneFor(name);
  std::vector<Grid> masks;
  for (const auto& f : s.frames) masks.push_back(*BuildRoadMask(f.scan, SegmentOrDie(f.scan, {}), {}));
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(ComputeEsdf(masks[i++ % masks.size()]));
}

// Segmentation, mask and ESDF of one scan: the perception LiDAR path of a tick.
// Segmentation + BEV mask + ESDF as Perception::Process runs them (`shared`: the scan sorted into
// star sectors once, for both), or with the BEV mask sorting the scan again.
void BM_Pipeline(benchmark::State& state, const std::string& name, bool shared) {
  const Scene& s = SceneFor(name);
  size_t i = 0;
  for (auto _ : state) {
    const Frame& f = s.frames[i++ % s.frames.size()];
    internal::ScanSectors sectors;
    const std::vector<PointLabel> labels = SegmentOrDie(f.scan, {}, shared ? &sectors : nullptr);
    benchmark::DoNotOptimize(ComputeEsdf(*BuildRoadMask(f.scan, labels, {}, shared ? &sectors : nullptr)));
  }
}

void PrintAccuracy(const std::string& name, const std::string& variant, const RoadSegmentationOptions& o) {
  const Scene& s = SceneFor(name);
  internal::SegmentationCounts points;
  internal::MaskCounts mask;
  internal::SignCounts sign;
  const sim::LidarOptions lidar;
  for (const auto& f : s.frames) {
    const auto labels = SegmentOrDie(f.scan, o);
    points.Add(internal::ScoreSegmentation(f.points, labels));
    const Grid m = *BuildRoadMask(f.scan, labels, {});
    const Grid truth = internal::TrueRoadMask(*s.world, f.pose, m);
    const Grid region = internal::VisibleRegion(*s.world, f.pose, lidar, m, kRegionRadiusM);
    const auto c = internal::CompareMasks(m, truth, region);
    const auto e = internal::CompareEsdfSign(ComputeEsdf(m), truth, region, kEdgeMarginM);
    mask.intersection += c.intersection;
    mask.uni += c.uni;
    sign.cells += e.cells;
    sign.right += e.right;
  }
  std::printf("accuracy %-18s %-10s %zu scans: road precision %.3f recall %.3f, BEV IoU %.3f, ESDF sign %.4f\n",
              name.c_str(), variant.c_str(), s.frames.size(), points.precision(), points.recall(), mask.iou(),
              sign.accuracy());
}

}  // namespace
}  // namespace altpilot::perception

int main(int argc, char** argv) {
  using namespace altpilot::perception;
  g_maps_dir = altpilot::bench::MapsDirFromArgs(argc, argv, "perception_bench");
  if (g_maps_dir.empty()) return 2;
  const std::vector<std::string> files = {"krems.osm.gz", "carla-town01.osm"};
  std::vector<std::string> shortnames;
  for (const std::string& name : files) {
    const std::string s = name.substr(0, name.find('.'));
    shortnames.push_back(s);
    benchmark::RegisterBenchmark(("Segment/" + s).c_str(), BM_Segment, name, RoadSegmentationOptions{})
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("SegmentPlaneOnly/" + s).c_str(), BM_Segment, name, PlaneOnly())
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("RoadMask/" + s).c_str(), BM_RoadMask, name)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("Esdf/" + s).c_str(), BM_Esdf, name)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("Pipeline/" + s).c_str(), BM_Pipeline, name, true)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("PipelineSortTwice/" + s).c_str(), BM_Pipeline, name, false)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("Match20/" + s).c_str(), BM_Match, name, false)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("Match20Loop/" + s).c_str(), BM_Match, name, true)->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  altpilot::bench::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  for (const auto& m : shortnames) {
    reporter.PrintRatio("Segment/" + m, "SegmentPlaneOnly/" + m);
    reporter.PrintRatio("Pipeline/" + m, "Segment/" + m);
    reporter.PrintRatio("PipelineSortTwice/" + m, "Pipeline/" + m);
    reporter.PrintRatio("Match20Loop/" + m, "Match20/" + m);
  }
  for (const std::string& name : files) {
    PrintAccuracy(name, "method", RoadSegmentationOptions{});
    PrintAccuracy(name, "plane-only", PlaneOnly());
  }
  benchmark::Shutdown();
  return 0;
}

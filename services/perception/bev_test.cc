// BEV road mask and ESDF: exact values on synthetic masks, and IoU / ESDF sign against the
// simulator's truth on a generated town.
//
// Truth region: IoU and the ESDF sign are scored on cells within 12 m of the sensor whose ground
// point the sensor sees (internal::VisibleRegion): farther, or behind buildings, a scan says
// nothing about the road, and the mask is rightly empty there.
#include "services/perception/bev.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "services/map/testing/osm_fixtures.h"
#include "services/map/town_generator.h"
#include "services/perception/internal/road_evaluation.h"
#include "services/perception/road_segmentation.h"

namespace altpilot::perception {
namespace {

constexpr double kRegionRadiusM = 12.0;
constexpr double kEdgeMarginM = 0.5;

Grid MaskOf(int rows, int cols, double res) {
  Grid g;
  g.x_min = 0;
  g.y_min = 0;
  g.resolution_m = res;
  g.rows = rows;
  g.cols = cols;
  g.data.assign(static_cast<size_t>(rows) * cols, 0.0f);
  return g;
}

TEST(EsdfTest, SignedDistanceOfABand) {
  Grid m = MaskOf(40, 60, 0.1);
  for (int r = 0; r < m.rows; ++r) {
    for (int c = 20; c < 40; ++c) m.at(r, c) = 1.0f;  // road columns 20..39
  }
  const Grid e = ComputeEsdf(m);
  ASSERT_EQ(e.data.size(), m.data.size());
  EXPECT_NEAR(e.at(20, 20), 0.1, 1e-4);   // road cell next to the edge: one cell to off-road
  EXPECT_NEAR(e.at(20, 29), 1.0, 1e-3);   // 10 cells from the left edge
  EXPECT_NEAR(e.at(20, 19), -0.1, 1e-4);  // off-road cell next to the road
  EXPECT_NEAR(e.at(20, 5), -1.5, 1e-3);   // 15 cells from the nearest road cell
  // Diagonal distances are exact Euclidean, not chamfer.
  Grid dot = MaskOf(50, 50, 0.1);
  dot.at(10, 10) = 1.0f;
  EXPECT_NEAR(ComputeEsdf(dot).at(40, 50 - 10), -std::hypot(30, 30) * 0.1, 2e-3);
}

TEST(EsdfTest, SingleClassGrids) {
  Grid all = MaskOf(10, 10, 0.1);
  EXPECT_LT(ComputeEsdf(all).at(5, 5), 0.0f);
  std::fill(all.data.begin(), all.data.end(), 1.0f);
  EXPECT_GT(ComputeEsdf(all).at(5, 5), 0.0f);
}

TEST(BuildRoadMaskTest, RejectsBadInput) {
  const std::vector<ScanPoint> scan(3);
  const std::vector<PointLabel> labels(3, PointLabel::kRoad);
  BevOptions o;
  EXPECT_TRUE(BuildRoadMask(scan, labels, o).ok());
  EXPECT_EQ(BuildRoadMask(scan, std::vector<PointLabel>(2), o).status().code(), absl::StatusCode::kInvalidArgument);
  for (double res : {0.0, -0.1, std::nan(""), std::numeric_limits<double>::infinity()}) {
    o.resolution_m = res;
    EXPECT_EQ(BuildRoadMask(scan, labels, o).status().code(), absl::StatusCode::kInvalidArgument) << res;
  }
  o = {};
  o.resolution_m = 0.005;  // 6000 × 3000 cells
  const auto big = BuildRoadMask(scan, labels, o);
  EXPECT_EQ(big.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(big.status().message().find("cells"), std::string::npos);
  o = {};
  o.length_m = std::numeric_limits<double>::infinity();
  EXPECT_EQ(BuildRoadMask(scan, labels, o).status().code(), absl::StatusCode::kInvalidArgument);
  o = {};
  std::vector<ScanPoint> bad = scan;
  bad[0].xyz.x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(BuildRoadMask(bad, labels, o).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(BuildRoadMaskTest, GridGeometry) {
  const auto m = BuildRoadMask({}, {}, BevOptions{});
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m->rows, 300);
  EXPECT_EQ(m->cols, 150);
  EXPECT_DOUBLE_EQ(m->x_min, -10.0);
  EXPECT_DOUBLE_EQ(m->y_min, -7.5);
  EXPECT_EQ(std::count(m->data.begin(), m->data.end(), 1.0f), 0);
}

TEST(BuildRoadMaskTest, AnObstacleInTheBlindCircleIsNotRoad) {
  // Road returns on a circle of 8 m around the star origin (the first ring beyond the blind
  // circle), and a parked car's side 2 m right of the car from x = 0 to 4.5 m, seen by no ring
  // below it: its sectors hold no road return before it. With blind_obstacle_depth_m its body is
  // not road.
  const BevOptions o;
  std::vector<ScanPoint> scan;
  std::vector<PointLabel> labels;
  for (int k = 0; k < 1440; ++k) {
    const double a = 2 * M_PI * k / 1440;
    ScanPoint p;
    p.xyz = Eigen::Vector3f(o.star_origin_x_m + 8 * std::cos(a), o.star_origin_y_m + 8 * std::sin(a), 0.0f);
    scan.push_back(p);
    labels.push_back(PointLabel::kRoad);
  }
  const auto open = BuildRoadMask(scan, labels, o);
  ASSERT_TRUE(open.ok()) << open.status();
  const auto at = [](const Grid& g, double x, double y) { return g.at(g.Row(x), g.Col(y)); };
  EXPECT_EQ(at(*open, 2.0, -2.5), 1.0f) << "without the car, the blind circle is road";
  for (double x = 0.0; x <= 4.5; x += 0.05) {
    ScanPoint p;
    p.xyz = Eigen::Vector3f(x, -2.0f, 1.2f);
    scan.push_back(p);
    labels.push_back(PointLabel::kObstacle);
  }
  EXPECT_EQ(at(*BuildRoadMask(scan, labels, o), 2.0, -2.5), 1.0f) << "off by default: the chord";
  BevOptions body = o;
  body.blind_obstacle_depth_m = 1.0;
  const auto parked = BuildRoadMask(scan, labels, body);
  ASSERT_TRUE(parked.ok()) << parked.status();
  EXPECT_EQ(at(*parked, 2.0, -1.0), 1.0f) << "road up to the car's side";
  EXPECT_EQ(at(*parked, 2.0, -2.5), 0.0f) << "not in it";
  EXPECT_EQ(at(*parked, 2.0, -2.8), 0.0f) << "nor in its body";
  EXPECT_EQ(at(*parked, 3.0, -5.0), 1.0f) << "what it hides is the neighbours' (no shadow wall)";
  EXPECT_EQ(at(*parked, 2.0, 3.0), 1.0f) << "the other side is untouched";
}

struct Scores {
  internal::MaskCounts mask;
  internal::SignCounts sign;
};

// Segments and rasterizes one scan per pose; sums IoU and ESDF-sign counts over the visible region.
Scores Evaluate(const sim::World& world, const std::vector<geo::Pose2>& poses, const RoadSegmentationOptions& seg,
                const BevOptions& bev) {
  Scores s;
  const sim::LidarOptions lidar;
  std::mt19937_64 rng(5);
  for (const auto& pose : poses) {
    const auto scan = internal::ToVehicleScan(sim::SimulateLidar(world, pose, lidar, rng), lidar);
    const auto labels = SegmentRoad(scan, seg);
    EXPECT_TRUE(labels.ok()) << labels.status();
    if (!labels.ok()) continue;
    const auto mask = BuildRoadMask(scan, *labels, bev);
    EXPECT_TRUE(mask.ok()) << mask.status();
    if (!mask.ok()) continue;
    const Grid truth = internal::TrueRoadMask(world, pose, *mask);
    const Grid region = internal::VisibleRegion(world, pose, lidar, *mask, kRegionRadiusM);
    const auto m = internal::CompareMasks(*mask, truth, region);
    const auto e = internal::CompareEsdfSign(ComputeEsdf(*mask), truth, region, kEdgeMarginM);
    s.mask.intersection += m.intersection;
    s.mask.uni += m.uni;
    s.sign.cells += e.cells;
    s.sign.right += e.right;
  }
  return s;
}

class TownBevTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string path = map::testing::TempPath("bev_town.osm");
    map::TownOptions o;
    o.seed = 6;
    o.size_m = 400;
    ASSERT_TRUE(map::WriteTown(o, path).ok());
    auto m = map::RoadMap::Load(path);
    std::remove(path.c_str());
    ASSERT_TRUE(m.ok()) << m.status();
    auto w = sim::World::Build(*m, sim::WorldOptions{});
    ASSERT_TRUE(w.ok()) << w.status();
    world_ = w->release();
    poses_ = new std::vector<geo::Pose2>(internal::CenterlinePoses(**m, 8, 21));
  }
  static void TearDownTestSuite() {
    delete world_;
    delete poses_;
  }
  static sim::World* world_;
  static std::vector<geo::Pose2>* poses_;
};
sim::World* TownBevTest::world_ = nullptr;
std::vector<geo::Pose2>* TownBevTest::poses_ = nullptr;

TEST_F(TownBevTest, MaskAndEsdfMatchTheTruth) {
  const Scores s = Evaluate(*world_, *poses_, RoadSegmentationOptions{}, BevOptions{});
  std::printf("town: IoU %.4f (%ld / %ld cells), ESDF sign %.4f of %ld cells\n", s.mask.iou(), s.mask.intersection,
              s.mask.uni, s.sign.accuracy(), s.sign.cells);
  EXPECT_GT(s.mask.uni, 10000);
  EXPECT_GE(s.mask.iou(), 0.9);
  EXPECT_GE(s.sign.accuracy(), 0.98);
}

// The star sectors sorted once by the segmentation give the BEV mask cell for cell what it
// builds when it sorts the scan itself; sectors built around another origin or for another scan
// are not used.
TEST_F(TownBevTest, SharedSectorsGiveTheSameMask) {
  const sim::LidarOptions lidar;
  std::mt19937_64 rng(5);
  int compared = 0;
  for (const auto& pose : *poses_) {
    const auto scan = internal::ToVehicleScan(sim::SimulateLidar(*world_, pose, lidar, rng), lidar);
    internal::ScanSectors sectors;
    const auto labels = SegmentRoad(scan, RoadSegmentationOptions{}, 500000, &sectors);
    ASSERT_TRUE(labels.ok()) << labels.status();
    EXPECT_EQ(sectors.order.size(), scan.size());
    EXPECT_EQ(*labels, *SegmentRoad(scan, RoadSegmentationOptions{}));
    const auto own = BuildRoadMask(scan, *labels, BevOptions{});
    const auto shared = BuildRoadMask(scan, *labels, BevOptions{}, &sectors);
    ASSERT_TRUE(own.ok() && shared.ok());
    EXPECT_EQ(own->data, shared->data);
    BevOptions moved;
    moved.star_origin_x_m = 0.5;
    internal::ScanSectors wrong = sectors;
    wrong.range.assign(wrong.range.size(), 1.0f);  // would change the mask if it were read
    const auto refused = BuildRoadMask(scan, *labels, moved, &wrong);
    ASSERT_TRUE(refused.ok());
    EXPECT_EQ(refused->data, BuildRoadMask(scan, *labels, moved)->data);
    ++compared;
  }
  EXPECT_GT(compared, 5);
}

// Road points alone (no star fill, no closing) leave the blind circle and the gaps between rings
// empty: the IoU bound fails.
TEST_F(TownBevTest, PointsWithoutStarFillFailTheBounds) {
  BevOptions bev;
  bev.max_chord_gap_deg = 1e-3;  // every vertex joined through the origin: thin spokes only
  bev.max_edge_extension_m = 0;
  bev.closing_diameter_m = 0;
  const Scores s = Evaluate(*world_, *poses_, RoadSegmentationOptions{}, bev);
  std::printf("town, no star fill: IoU %.4f, ESDF sign %.4f\n", s.mask.iou(), s.sign.accuracy());
  EXPECT_LT(s.mask.iou(), 0.9);
}

// A plane fit without curb detection spills the mask onto the sidewalks.
TEST_F(TownBevTest, PlaneFitWithoutCurbsFailsTheBounds) {
  RoadSegmentationOptions seg;
  seg.curb_min_step_m = 10.0;
  seg.curb_min_angle_deg = 179.0;
  seg.road_max_height_m = seg.ground_band_m;
  const Scores s = Evaluate(*world_, *poses_, seg, BevOptions{});
  std::printf("town, plane only: IoU %.4f, ESDF sign %.4f\n", s.mask.iou(), s.sign.accuracy());
  EXPECT_LT(s.mask.iou(), 0.9);
}

}  // namespace
}  // namespace altpilot::perception

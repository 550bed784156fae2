#include "services/sim/distractors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "common/random.h"
#include "services/sim/internal/landmark_shapes.h"
#include "services/sim/landmark_objects.h"

namespace altpilot::sim {
namespace {

constexpr double kMinCarRoadWidthM = 6.0;
// What parked cars leave free of the road's width: one lane's width, so every street stays passable
// (a 6 m street with cars on both sides would leave 2.1 m, narrower than a car with any margin).
constexpr double kThroughLaneM = 3.0;
constexpr double kMaxBendRad = 0.1;  // the road's turn under a car (chord against the edge there)
constexpr double kCarSlotM = 6.5;
constexpr double kJunctionClearM = 12.0;
constexpr double kCarHalfLengthM = 2.25, kCarHalfWidthM = 0.9, kCarHeightM = 1.5;
constexpr double kCurbGapM = 0.15;
constexpr double kPi = 3.14159265358979323846;

// A 4.5 × 1.8 × 1.5 m car: the body (0.15–1.0 m, over the wheels' clearance) and the cabin.
std::vector<Primitive> CarParts() {
  Primitive body;
  body.shape = Primitive::Shape::kBox;
  body.z_min = 0.15;
  body.z_max = 1.0;
  body.half_extent = {kCarHalfLengthM, kCarHalfWidthM};
  Primitive cabin = body;
  cabin.offset = {-0.2, 0.0};
  cabin.z_min = 1.0;
  cabin.z_max = kCarHeightM;
  cabin.half_extent = {1.3, 0.8};
  return {body, cabin};
}

double PolylineDistance(const std::vector<Eigen::Vector2d>& line, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    const Eigen::Vector2d ab = line[i + 1] - line[i], ap = p - line[i];
    const double l2 = ab.squaredNorm();
    const double t = l2 > 0 ? std::clamp(ap.dot(ab) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, (ap - t * ab).norm());
  }
  return best;
}

// True when no corner of a car at `position` with `yaw`, parked on edge `e`, lies on or within
// 0.5 m of another road's surface (a car near a junction must not stand in the crossing road).
bool ClearOfOtherRoads(const map::RoadMap& map, int e, const Eigen::Vector2d& position, double yaw) {
  const Eigen::Vector2d ax(std::cos(yaw), std::sin(yaw)), ay(-ax.y(), ax.x());
  constexpr double kReachM = 30.0;  // beyond any road's half width + margin
  const map::Box box{position.array() - kReachM, position.array() + kReachM};
  const auto& edges = map.graph().edges;
  for (int other : map.index().EdgesInBox(box)) {
    if (other == e) continue;
    for (double sx : {-1.0, 1.0}) {
      for (double sy : {-1.0, 1.0}) {
        const Eigen::Vector2d corner = position + sx * kCarHalfLengthM * ax + sy * kCarHalfWidthM * ay;
        if (PolylineDistance(edges[other].polyline, corner) < edges[other].width_m / 2 + 0.5) return false;
      }
    }
  }
  return true;
}

bool KindUsedBy(internal::ShapeKind kind, const std::vector<LandmarkObject>& landmarks) {
  for (const LandmarkObject& o : landmarks) {
    if (internal::ShapeKindForTag(o.tag) == kind) return true;
  }
  return false;
}

void AddParkedCars(const map::RoadMap& map, const WorldOptions& options, std::vector<LandmarkObject>* out) {
  if (options.parked_car_share <= 0) return;
  std::mt19937_64 rng(random::SplitMix64(options.seed ^ 0x7061726b6564ULL));  // "parked"
  const std::vector<Primitive> parts = CarParts();
  const auto& edges = map.graph().edges;
  for (int k = 0; k < static_cast<int>(edges.size()); ++k) {
    const map::RoadEdge& e = edges[k];
    if (!(e.width_m >= kMinCarRoadWidthM)) continue;
    // Both sides where two rows of cars leave a through lane; else one side, drawn per street.
    const bool both = e.width_m >= 2 * (2 * kCarHalfWidthM + kCurbGapM) + kThroughLaneM;
    const double only = random::Uniform01(rng) < 0.5 ? 1.0 : -1.0;
    for (double side : {1.0, -1.0}) {
      if (!both && side != only) continue;
      for (double s = kJunctionClearM + kCarSlotM / 2; s + kCarSlotM / 2 <= e.length_m - kJunctionClearM;
           s += kCarSlotM) {
        const double u_park = random::Uniform01(rng), u_jitter = random::Uniform01(rng);
        if (u_park >= options.parked_car_share) continue;
        // The heading of the road over the car's length.
        const double station = s + (u_jitter - 0.5);
        double local = 0.0, back = 0.0, front = 0.0;
        const Eigen::Vector2d c = map::PointAtStation(e, station, &local);
        const Eigen::Vector2d chord = map::PointAtStation(e, station + kCarHalfLengthM, &front) -
                                      map::PointAtStation(e, station - kCarHalfLengthM, &back);
        const double heading = std::atan2(chord.y(), chord.x());
        // No car at a bend: along a chord the car would stand up to a meter into the road.
        const auto bend = [heading](double h) { return std::abs(std::remainder(h - heading, 2 * kPi)); };
        if (std::max({bend(local), bend(back), bend(front)}) > kMaxBendRad) continue;
        const Eigen::Vector2d left(-std::sin(heading), std::cos(heading));
        LandmarkObject car;
        car.tag = "car";
        car.distractor = true;
        car.position = c + side * (e.width_m / 2 - kCurbGapM - kCarHalfWidthM) * left;
        car.yaw = side > 0 ? heading + kPi : heading;  // parked with the traffic of its side
        car.parts = parts;
        if (!ClearOfOtherRoads(map, k, car.position, car.yaw)) continue;
        out->push_back(std::move(car));
      }
    }
  }
}

void AddRoadside(const map::RoadMap& map, const WorldOptions& options, const std::string& kind, double density,
                 uint64_t salt, std::vector<LandmarkObject>* out) {
  if (density <= 0) return;
  PlacementOptions p;
  p.seed = random::SplitMix64(options.seed ^ salt);
  p.density_per_km = density;
  p.tags = {kind};
  for (LandmarkObject& o : PlaceLandmarkObjects(map, p)) {
    o.distractor = true;
    out->push_back(std::move(o));
  }
}

}  // namespace

std::vector<LandmarkObject> PlaceDistractors(const map::RoadMap& map, const WorldOptions& options,
                                             const std::vector<LandmarkObject>& landmarks) {
  std::vector<LandmarkObject> out;
  AddParkedCars(map, options, &out);
  if (!KindUsedBy(internal::ShapeKind::kPole, landmarks)) {
    AddRoadside(map, options, "pole", options.pole_density_per_km, 0x706f6c65ULL, &out);  // "pole"
  }
  if (!KindUsedBy(internal::ShapeKind::kTree, landmarks)) {
    AddRoadside(map, options, "tree", options.tree_density_per_km, 0x74726565ULL, &out);  // "tree"
  }
  return out;
}

}  // namespace altpilot::sim

#ifndef ALTPILOT_SERVICES_PILOT_OBSTACLE_MEMORY_H_
#define ALTPILOT_SERVICES_PILOT_OBSTACLE_MEMORY_H_

#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "absl/status/status.h"
#include "common/geo/se2.h"
#include "services/perception/perception_types.h"

namespace altpilot::pilot {

// What the car has seen of the obstacles around it, carried along by odometry. A roof LiDAR's
// lowest beam meets the ground meters from the car: once beside a parked car it sees at most the
// cabin's top edge, and a frame's road region runs through the body it saw a second ago. The
// memory keeps the obstacle points of past frames (perception's obstacle samples) in the frame of
// the first odometry pose, one per cell, and puts those near the car back into the frame's
// ESDF before the car is driven by it (the creep and the planner; localization keeps the frame's
// own geometry).
struct ObstacleMemoryOptions {
  double cell_m = 0.2;          // one point per cell of the odometry frame
  double max_age_s = 30.0;      // a point not seen again for this long is forgotten
  double max_range_m = 20.0;    // ... and one this far from the car
  double apply_range_m = 9.0;   // only points this near the LiDAR are put into the frame's grid
  double lidar_x_m = 1.2;       // the LiDAR's position ahead of the rear axle (vehicle frame)
  size_t max_cells = 50000;     // beyond this the oldest are forgotten first
};

absl::Status ValidateObstacleMemoryOptions(const ObstacleMemoryOptions& options);

class ObstacleMemory {
 public:
  explicit ObstacleMemory(const ObstacleMemoryOptions& options = {}) : options_(options) {}

  // The car moved by `delta`: the new vehicle frame's pose in the previous one (the frame's
  // odometry delta). A non-finite delta forgets everything (the chain of poses is broken).
  void Move(const geo::Pose2& delta);
  // This frame's obstacle points (vehicle frame, x, y) at time_s. Points older than max_age_s or
  // farther than max_range_m from the car are forgotten.
  void Add(const std::vector<Eigen::Vector2f>& points, double time_s);
  void Clear();

  // The ESDF of `esdf`'s road (cells > 0) less the cells of remembered points within
  // apply_range_m of the LiDAR; none when no such point falls on its road (`esdf` stands).
  std::optional<perception::Grid> Apply(const perception::Grid& esdf) const;

  size_t size() const { return cells_.size(); }

 private:
  struct Cell {
    Eigen::Vector2f point;  // odometry frame
    double time_s;
  };
  static int64_t Key(int x, int y) { return (static_cast<int64_t>(x) << 32) ^ static_cast<uint32_t>(y); }
  void Forget(double now_s);

  ObstacleMemoryOptions options_;
  geo::Pose2 pose_;  // the vehicle in the odometry frame
  std::unordered_map<int64_t, Cell> cells_;
};

}  // namespace altpilot::pilot

#endif  // ALTPILOT_SERVICES_PILOT_OBSTACLE_MEMORY_H_

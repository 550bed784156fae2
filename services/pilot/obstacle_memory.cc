#include "services/pilot/obstacle_memory.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "services/perception/bev.h"

namespace altpilot::pilot {

absl::Status ValidateObstacleMemoryOptions(const ObstacleMemoryOptions& o) {
  for (const auto& [name, v] : {std::pair{"cell_m", o.cell_m}, {"max_age_s", o.max_age_s},
                                {"max_range_m", o.max_range_m}, {"apply_range_m", o.apply_range_m}}) {
    if (!(std::isfinite(v) && v > 0)) {
      return absl::InvalidArgumentError(absl::StrCat("obstacle memory ", name, " = ", v, " must be > 0"));
    }
  }
  if (!std::isfinite(o.lidar_x_m)) return absl::InvalidArgumentError("obstacle memory lidar_x_m must be finite");
  if (o.max_cells == 0) return absl::InvalidArgumentError("obstacle memory max_cells must be > 0");
  return absl::OkStatus();
}

void ObstacleMemory::Move(const geo::Pose2& delta) {
  if (!delta.IsFinite()) {
    Clear();
    return;
  }
  pose_ = pose_ * delta;
}

void ObstacleMemory::Clear() {
  cells_.clear();
  pose_ = geo::Pose2();
}

void ObstacleMemory::Add(const std::vector<Eigen::Vector2f>& points, double time_s) {
  for (const Eigen::Vector2f& p : points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector2d q = pose_ * p.cast<double>();
    const int64_t key = Key(static_cast<int>(std::floor(q.x() / options_.cell_m)),
                            static_cast<int>(std::floor(q.y() / options_.cell_m)));
    cells_[key] = Cell{q.cast<float>(), time_s};
  }
  Forget(time_s);
}

void ObstacleMemory::Forget(double now_s) {
  const Eigen::Vector2d car = pose_.translation();
  const double r2 = options_.max_range_m * options_.max_range_m;
  for (auto it = cells_.begin(); it != cells_.end();) {
    const bool old = now_s - it->second.time_s > options_.max_age_s;
    const bool far = (it->second.point.cast<double>() - car).squaredNorm() > r2;
    it = old || far ? cells_.erase(it) : std::next(it);
  }
  if (cells_.size() <= options_.max_cells) return;
  std::vector<std::pair<double, int64_t>> by_age;
  by_age.reserve(cells_.size());
  for (const auto& [key, cell] : cells_) by_age.emplace_back(cell.time_s, key);
  const size_t excess = cells_.size() - options_.max_cells;
  std::nth_element(by_age.begin(), by_age.begin() + excess, by_age.end());
  for (size_t i = 0; i < excess; ++i) cells_.erase(by_age[i].second);
}

std::optional<perception::Grid> ObstacleMemory::Apply(const perception::Grid& esdf) const {
  if (esdf.rows <= 0 || esdf.cols <= 0 || esdf.data.size() != static_cast<size_t>(esdf.rows) * esdf.cols) {
    return std::nullopt;
  }
  perception::Grid mask = esdf;
  for (float& v : mask.data) v = v > 0 ? 1.0f : 0.0f;
  const geo::Pose2 to_vehicle = pose_.inverse();
  const double r2 = options_.apply_range_m * options_.apply_range_m;
  bool changed = false;
  for (const auto& [key, cell] : cells_) {
    const Eigen::Vector2d v = to_vehicle * cell.point.cast<double>();
    if ((v - Eigen::Vector2d(options_.lidar_x_m, 0.0)).squaredNorm() > r2 || !mask.Contains(v.x(), v.y())) continue;
    float& m = mask.at(mask.Row(v.x()), mask.Col(v.y()));
    changed = changed || m > 0;
    m = 0.0f;
  }
  if (!changed) return std::nullopt;
  return perception::ComputeEsdf(mask);
}

}  // namespace altpilot::pilot

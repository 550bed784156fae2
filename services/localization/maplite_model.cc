#include "services/localization/maplite_model.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "services/localization/internal/model_checks.h"

namespace altpilot::localization {

namespace {
constexpr int kTile = 16;
}  // namespace

MapLiteModel::MapLiteModel(const ObservationOptions& options, std::shared_ptr<const map::RoadMap> map,
                           double tolerance_m)
    : options_(options), map_(std::move(map)), tolerance_m_(std::max(0.0, tolerance_m)) {
  const map::Box& box = map_->stats().bbox_map;
  const Eigen::Vector2d margin(30.0, 30.0);
  tiles_ = std::make_unique<internal::LazyTiles<Tile>>(box.min - margin, box.max + margin, options.maplite_grid_m,
                                                       kTile, [this](int tx, int ty) { return BuildTile(tx, ty); });
}

double MapLiteModel::ExactEdgeDistance(const Eigen::Vector2d& position) const {
  const auto hit = map_->index().Nearest(position);
  if (!hit) return 1e6;  // an empty network: everything is far off-road
  return hit->distance_m - 0.5 * map_->graph().edges[hit->edge].width_m;
}

MapLiteModel::Tile MapLiteModel::BuildTile(int tx, int ty) const {
  Tile tile;
  tile.nodes.resize((kTile + 1) * (kTile + 1));
  const double half = 0.5 * tiles_->cell_m();
  for (int i = 0; i <= kTile; ++i) {
    for (int j = 0; j <= kTile; ++j) {
      // Lattice node = lower-left corner of cell (tx·kTile + i, ty·kTile + j).
      const Eigen::Vector2d corner =
          tiles_->CellCenter(tx * kTile + i, ty * kTile + j) - Eigen::Vector2d(half, half);
      tile.nodes[i * (kTile + 1) + j] = static_cast<float>(ExactEdgeDistance(corner));
    }
  }
  return tile;
}

double MapLiteModel::EdgeDistance(const Eigen::Vector2d& p) const {
  int cx = 0, cy = 0;
  if (!tiles_->Cell(p.x(), p.y(), &cx, &cy)) return ExactEdgeDistance(p);
  const Tile& tile = tiles_->TileOf(cx, cy);
  const double g = tiles_->cell_m();
  const Eigen::Vector2d corner = tiles_->CellCenter(cx, cy) - Eigen::Vector2d(0.5 * g, 0.5 * g);
  const double fx = std::clamp((p.x() - corner.x()) / g, 0.0, 1.0);
  const double fy = std::clamp((p.y() - corner.y()) / g, 0.0, 1.0);
  const int i = cx % kTile, j = cy % kTile;
  const float* n = tile.nodes.data();
  const double v00 = n[i * (kTile + 1) + j], v01 = n[i * (kTile + 1) + j + 1];
  const double v10 = n[(i + 1) * (kTile + 1) + j], v11 = n[(i + 1) * (kTile + 1) + j + 1];
  return (1 - fx) * ((1 - fy) * v00 + fy * v01) + fx * ((1 - fy) * v10 + fy * v11);
}

absl::Status MapLiteModel::LogWeights(const std::vector<Particle>& particles, const Observation& observation,
                                      std::vector<double>* log_weights) const {
  if (absl::Status s = internal::CheckParticles(particles); !s.ok()) return s;
  for (const auto* set : {&observation.road_points, &observation.offroad_points}) {
    for (const Eigen::Vector2f& q : *set) {
      if (!q.allFinite()) return absl::InvalidArgumentError("maplite: non-finite LiDAR point");
    }
  }
  // Evenly strided subsample, the same points for every particle.
  auto subsample = [&](const std::vector<Eigen::Vector2f>& in) {
    std::vector<Eigen::Vector2d> out;
    const size_t max_n = static_cast<size_t>(options_.maplite_max_points);
    const size_t stride = in.size() > max_n ? (in.size() + max_n - 1) / max_n : 1;
    for (size_t i = 0; i < in.size(); i += stride) out.emplace_back(in[i].cast<double>());
    return out;
  };
  const std::vector<Eigen::Vector2d> road = subsample(observation.road_points);
  const std::vector<Eigen::Vector2d> off = subsample(observation.offroad_points);
  const double rho = options_.maplite_outlier;
  const double inv_2s2 = 1.0 / (2.0 * options_.maplite_sigma_m * options_.maplite_sigma_m);
  auto log_p = [&](double s) { return std::log(rho + (1.0 - rho) * std::exp(-s * s * inv_2s2)); };

  // The scan's evidence counted as maplite_effective_points independent points (see
  // ObservationOptions); 0 keeps the untempered sum.
  const size_t scored = road.size() + off.size();
  const double tempering = options_.maplite_effective_points > 0 && scored > 0
                               ? options_.maplite_effective_points / static_cast<double>(scored)
                               : 1.0;
  log_weights->resize(particles.size());
  for (size_t i = 0; i < particles.size(); ++i) {
    const geo::Pose2 pose = particles[i].pose();
    // Unscaled (see ParticleFrame): a sum over road points rewards shrinking them toward the car.
    const Eigen::Matrix2d r = pose.rotation();
    double sum = 0.0;
    for (const Eigen::Vector2d& q : road) {
      const double s = EdgeDistance(r * q + pose.translation()) - tolerance_m_;
      sum += s <= 0.0 ? 0.0 : log_p(s);  // log(ρ + (1−ρ)·1) = 0 on the surface
    }
    for (const Eigen::Vector2d& q : off) {
      const double s = EdgeDistance(r * q + pose.translation()) + tolerance_m_;
      sum += s >= 0.0 ? 0.0 : log_p(s);
    }
    (*log_weights)[i] = tempering * sum;
  }
  return absl::OkStatus();
}

}  // namespace altpilot::localization

#ifndef ALTPILOT_SERVICES_LOCALIZATION_MAPLITE_MODEL_H_
#define ALTPILOT_SERVICES_LOCALIZATION_MAPLITE_MODEL_H_

#include <memory>
#include <string>
#include <vector>

#include "services/localization/internal/model_tiles.h"
#include "services/localization/observation_model.h"

namespace altpilot::localization {

// "maplite": the road-segmentation likelihood of MapLite (Ort, Paull, Rus, ICRA 2018; MapLite 2.0,
// Ort et al. 2022) as a particle-filter observation model. MapLite registers the LiDAR points its
// segmentation labels road against the road surface implied by the OSM network (centerlines with
// a width); here each particle is scored by that registration instead of optimizing it.
// For a vehicle-frame point q put in the map frame by the particle, s = dist(p∘q, nearest
// centerline) − width/2 of that edge (m; < 0 on the road surface). With σ = maplite_sigma_m and
// floor ρ = maplite_outlier:
//   road point:     P = ρ + (1−ρ)·(s ≤ 0 ? 1 : exp(−s²/2σ²))
//   off-road point: P = ρ + (1−ρ)·(s ≥ 0 ? 1 : exp(−s²/2σ²))
//   log_weight = (n_eff / n)·Σ log P over an evenly strided subsample of n ≤ 2·maplite_max_points
//   points (≤ maplite_max_points per class), n_eff = maplite_effective_points (the scan's points
//   are correlated: counted as n_eff independent ones; 0 = the untempered sum).
// Like MapLite it only sees the road's geometry: it pins the car laterally and in heading but is
// nearly flat along a straight road. s comes from a lazily built raster (maplite_grid_m, bilinear
// between lattice nodes; exact RoadIndex::Nearest outside the map's box + 30 m).
class MapLiteModel : public ObservationModel {
 public:
  // `tolerance_m` ≥ 0: s is taken as max(0, |s| − tolerance) on the side that costs (0: MapLite's
  // own model). ALT-Pilot's two-sided road term uses ObservationOptions::road_edge_tolerance_m.
  MapLiteModel(const ObservationOptions& options, std::shared_ptr<const map::RoadMap> map, double tolerance_m = 0);
  MapLiteModel(const MapLiteModel&) = delete;  // the tile builder refers to this object
  MapLiteModel& operator=(const MapLiteModel&) = delete;

  std::string name() const override { return "maplite"; }
  bool uses_observations() const override { return true; }
  // Road geometry alone does not tell one street from another (see ObservationModel).
  bool supports_relocalization() const override { return false; }
  absl::Status LogWeights(const std::vector<Particle>& particles, const Observation& observation,
                          std::vector<double>* log_weights) const override;

  // s at a map-frame position (m), as used by LogWeights.
  double EdgeDistance(const Eigen::Vector2d& position) const;

 private:
  struct Tile {
    std::vector<float> nodes;  // (kTile+1)² lattice values, row-major along x
  };
  Tile BuildTile(int tx, int ty) const;
  double ExactEdgeDistance(const Eigen::Vector2d& position) const;

  ObservationOptions options_;
  std::shared_ptr<const map::RoadMap> map_;
  double tolerance_m_ = 0;
  std::unique_ptr<internal::LazyTiles<Tile>> tiles_;
};

}  // namespace altpilot::localization

#endif  // ALTPILOT_SERVICES_LOCALIZATION_MAPLITE_MODEL_H_

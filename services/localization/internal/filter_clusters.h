#ifndef ALTPILOT_SERVICES_LOCALIZATION_INTERNAL_FILTER_CLUSTERS_H_
#define ALTPILOT_SERVICES_LOCALIZATION_INTERNAL_FILTER_CLUSTERS_H_

#include <random>
#include <vector>

#include "common/geo/se2.h"
#include "services/localization/localization_types.h"

// The hypotheses of a particle set: its modes in (x, y, θ), for the mixture-preserving resampling of
// ParticleFilter (Vermaak, Doucet and Pérez, "Maintaining multimodality through mixture tracking",
// ICCV 2003: each mode is resampled on its own and keeps its posterior mass, so a tight wrong mode
// cannot take the particles of a right one before the evidence tells them apart).
namespace altpilot::localization::internal {

struct ClusterOptions {
  double cell_m = 5.0;   // square cells in x, y (m)
  int heading_bins = 8;  // sectors of θ; opposite headings on one street never share a cluster
};

struct Cluster {
  double mass = 0;    // Σ weights of the members
  int count = 0;      // members
  geo::Pose2 mean;    // weighted mean (circular in θ)
  std::vector<int> members;  // particle indices
};

// Connected components of the occupied (x, y, θ) cells, cells adjacent when they differ by at most
// one in each index (θ wrapping around). Sorted by mass, largest first; ties by lowest member.
std::vector<Cluster> ClusterParticles(const std::vector<Particle>& particles, const ClusterOptions& options);

// Low-variance resampling that keeps the mixture: each of the first `protected_count` clusters
// (which must be sorted by mass, as ClusterParticles returns them) gets
// floor_count + its mass share of the remaining (count − protected_count·floor_count) particles,
// drawn from its own members; the particles of all other clusters share the rest, drawn from them
// together. Each drawn particle carries (its group's mass) / (its group's count), so every group
// keeps the posterior mass it had. Requires protected_count·floor_count ≤ count.
std::vector<Particle> MixtureResample(const std::vector<Particle>& particles, const std::vector<Cluster>& clusters,
                                      int protected_count, int floor_count, int count, std::mt19937_64& rng);

}  // namespace altpilot::localization::internal

#endif  // ALTPILOT_SERVICES_LOCALIZATION_INTERNAL_FILTER_CLUSTERS_H_

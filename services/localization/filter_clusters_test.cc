// The hypotheses of a particle set (internal/filter_clusters): clustering in (x, y, θ) and the
// mixture-preserving resampling of ParticleFilter.
#include "services/localization/internal/filter_clusters.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "services/localization/internal/filter_resampling.h"

namespace altpilot::localization::internal {
namespace {

// `n` particles of total weight `mass` around (x, y, θ), spread ±1 m and ±0.05 rad.
void AddMode(std::vector<Particle>* ps, double x, double y, double theta, int n, double mass, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < n; ++i) ps->push_back({x + u(rng), y + u(rng), theta + 0.05 * u(rng), mass / n});
}

TEST(FilterClusters, SeparatesPlacesAndOppositeHeadingsOfOneStreet) {
  std::mt19937_64 rng(3);
  std::vector<Particle> ps;
  AddMode(&ps, 0, 0, 0.0, 300, 0.6, rng);        // heading east
  AddMode(&ps, 0, 0, M_PI, 100, 0.3, rng);       // the same place, heading west
  AddMode(&ps, 120, 40, 0.0, 50, 0.1, rng);      // elsewhere
  const std::vector<Cluster> c = ClusterParticles(ps, {});
  ASSERT_EQ(c.size(), 3u);
  EXPECT_NEAR(c[0].mass, 0.6, 1e-9);
  EXPECT_EQ(c[0].count, 300);
  EXPECT_NEAR(std::cos(c[0].mean.theta()), 1.0, 1e-2);
  EXPECT_NEAR(c[1].mass, 0.3, 1e-9);
  EXPECT_NEAR(std::cos(c[1].mean.theta()), -1.0, 1e-2);
  EXPECT_NEAR(c[2].mean.x(), 120, 0.5);
  EXPECT_NEAR(c[2].mean.y(), 40, 0.5);
}

TEST(FilterClusters, JoinsAModeSpreadAcrossHeadingSectorsAndTheWrapAround) {
  std::mt19937_64 rng(4);
  std::vector<Particle> ps;
  AddMode(&ps, 10, 10, M_PI - 0.02, 100, 0.5, rng);  // straddles θ = ±π
  AddMode(&ps, 10, 12, M_PI / 4, 100, 0.5, rng);     // straddles a sector edge (8 sectors)
  const std::vector<Cluster> c = ClusterParticles(ps, {});
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].count + c[1].count, 200);
  EXPECT_EQ(c[0].count, 100);
}

TEST(FilterClusters, MixtureResampleKeepsEachHypothesisAndItsMass) {
  std::mt19937_64 rng(5);
  std::vector<Particle> ps;
  AddMode(&ps, 0, 0, 0.0, 1000, 1.0 - 1e-4 - 1e-9, rng);  // the dominant mode
  AddMode(&ps, 300, 0, M_PI, 5, 1e-4, rng);                // a weak one, few particles
  AddMode(&ps, -300, 0, 0.0, 5, 1e-9, rng);                // unprotected: below the mass bound
  const std::vector<Cluster> c = ClusterParticles(ps, {});
  ASSERT_EQ(c.size(), 3u);
  const std::vector<Particle> out = MixtureResample(ps, c, /*protected_count=*/2, /*floor_count=*/80, 1000, rng);
  ASSERT_EQ(out.size(), 1000u);
  int weak = 0, dropped = 0;
  double weak_mass = 0, total = 0;
  for (const Particle& p : out) {
    total += p.weight;
    if (p.x > 200) ++weak, weak_mass += p.weight;
    if (p.x < -200) ++dropped;
  }
  EXPECT_NEAR(total, 1.0, 1e-9);
  EXPECT_EQ(weak, 80);                      // the floor, not 1000 · 1e-4 ≈ 0
  EXPECT_NEAR(weak_mass, 1e-4, 1e-9);       // and its posterior mass
  EXPECT_EQ(dropped, 0);                    // plain resampling for the rest: 1000 · 1e-9 ≈ 0
  // Plain low-variance resampling of the same set leaves the weak mode next to nothing.
  int plain_weak = 0;
  for (const Particle& p : LowVarianceResample(ps, 1000, rng)) plain_weak += p.x > 200;
  EXPECT_LE(plain_weak, 1);  // its proportional share, 0.1 particle, rounded either way
}

}  // namespace
}  // namespace altpilot::localization::internal

#include "services/localization/internal/filter_clusters.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>

#include "common/random.h"

namespace altpilot::localization::internal {
namespace {

constexpr int64_t kOffset = int64_t{1} << 23;  // cell indices in [−2²³, 2²³): ±42,000 km at 5 m

uint64_t CellKey(int64_t ix, int64_t iy, int ih) {
  return (static_cast<uint64_t>(ix + kOffset) << 40) | (static_cast<uint64_t>(iy + kOffset) << 16) |
         static_cast<uint64_t>(ih);
}

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

std::vector<Cluster> ClusterParticles(const std::vector<Particle>& particles, const ClusterOptions& o) {
  struct Cell {
    int64_t ix, iy;
    int ih;
  };
  std::unordered_map<uint64_t, int> index;
  std::vector<Cell> cells;
  std::vector<int> cell_of(particles.size());
  const double sector = 2 * M_PI / o.heading_bins;
  for (size_t i = 0; i < particles.size(); ++i) {
    const Particle& p = particles[i];
    const int64_t ix = static_cast<int64_t>(std::floor(p.x / o.cell_m));
    const int64_t iy = static_cast<int64_t>(std::floor(p.y / o.cell_m));
    const int ih = std::clamp(static_cast<int>(std::floor((geo::WrapAngle(p.theta) + M_PI) / sector)), 0,
                              o.heading_bins - 1);
    const auto [it, inserted] = index.try_emplace(CellKey(ix, iy, ih), static_cast<int>(cells.size()));
    if (inserted) cells.push_back({ix, iy, ih});
    cell_of[i] = it->second;
  }
  std::vector<int> parent(cells.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (size_t c = 0; c < cells.size(); ++c) {
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dh = -1; dh <= 1; ++dh) {
          const int ih = (cells[c].ih + dh + o.heading_bins) % o.heading_bins;
          const auto it = index.find(CellKey(cells[c].ix + dx, cells[c].iy + dy, ih));
          if (it == index.end()) continue;
          const int a = Find(parent, static_cast<int>(c)), b = Find(parent, it->second);
          if (a != b) parent[std::max(a, b)] = std::min(a, b);
        }
      }
    }
  }
  std::unordered_map<int, int> cluster_of_root;
  std::vector<Cluster> clusters;
  for (size_t i = 0; i < particles.size(); ++i) {
    const int root = Find(parent, cell_of[i]);
    const auto [it, inserted] = cluster_of_root.try_emplace(root, static_cast<int>(clusters.size()));
    if (inserted) clusters.emplace_back();
    clusters[it->second].members.push_back(static_cast<int>(i));
  }
  for (Cluster& c : clusters) {
    double sx = 0, sy = 0, ss = 0, sc = 0, sw = 0;
    for (int i : c.members) {
      const Particle& p = particles[i];
      sw += p.weight, sx += p.weight * p.x, sy += p.weight * p.y;
      ss += p.weight * std::sin(p.theta), sc += p.weight * std::cos(p.theta);
    }
    c.mass = sw;
    c.count = static_cast<int>(c.members.size());
    if (sw > 0) c.mean = geo::Pose2(sx / sw, sy / sw, std::atan2(ss, sc));
  }
  std::stable_sort(clusters.begin(), clusters.end(), [](const Cluster& a, const Cluster& b) { return a.mass > b.mass; });
  return clusters;
}

std::vector<Particle> MixtureResample(const std::vector<Particle>& particles, const std::vector<Cluster>& clusters,
                                      int protected_count, int floor_count, int count, std::mt19937_64& rng) {
  protected_count = std::min<int>(protected_count, static_cast<int>(clusters.size()));
  // Groups: the protected clusters, then everything else together.
  std::vector<std::vector<int>> members(protected_count + 1);
  std::vector<double> mass(protected_count + 1, 0.0);
  for (int g = 0; g < protected_count; ++g) members[g] = clusters[g].members;
  for (size_t c = protected_count; c < clusters.size(); ++c) {
    members.back().insert(members.back().end(), clusters[c].members.begin(), clusters[c].members.end());
  }
  double total = 0;
  for (size_t g = 0; g < members.size(); ++g) {
    for (int i : members[g]) mass[g] += particles[i].weight;
    total += mass[g];
  }
  std::vector<Particle> out;
  if (!(total > 0) || count <= 0) return out;
  // Allocation by largest remainder, so the counts sum to `count` exactly.
  const int free_count = count - protected_count * floor_count;
  std::vector<double> share(members.size(), 0.0);
  std::vector<int> n(members.size(), 0);
  int assigned = 0;
  for (size_t g = 0; g < members.size(); ++g) {
    if (!(mass[g] > 0) || members[g].empty()) continue;
    share[g] = (static_cast<int>(g) < protected_count ? floor_count : 0) + free_count * mass[g] / total;
    n[g] = static_cast<int>(std::floor(share[g]));
    assigned += n[g];
  }
  std::vector<int> order(members.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return share[a] - n[a] > share[b] - n[b]; });
  for (size_t k = 0; assigned < count && k < order.size(); ++k) {
    if (share[order[k]] > 0) ++n[order[k]], ++assigned;
  }
  out.reserve(count);
  double kept = 0;
  for (size_t g = 0; g < members.size(); ++g) {
    if (n[g] == 0) continue;
    kept += mass[g];
    // Table 4.4 within the group, on its weights normalized by its mass.
    const double step = mass[g] / n[g];
    const double r = random::Uniform01(rng) * step;
    size_t i = 0;
    double c = particles[members[g][0]].weight;
    for (int m = 0; m < n[g]; ++m) {
      const double u = r + m * step;
      while (u > c && i + 1 < members[g].size()) c += particles[members[g][++i]].weight;
      out.push_back(particles[members[g][i]]);
      out.back().weight = step;
    }
  }
  for (Particle& p : out) p.weight /= kept;
  return out;
}

}  // namespace altpilot::localization::internal

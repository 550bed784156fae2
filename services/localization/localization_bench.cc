#include "services/localization/localization_bench.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "services/localization/altpilot_model.h"
#include "services/perception/landmark_matcher.h"
#include "services/map/road_map.h"
#include "services/map/town_generator.h"

namespace altpilot::localization {

namespace {

constexpr int kPoints = 4000;
constexpr int kDim = 512;

double Ms(std::chrono::steady_clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

// Normalized weights of log weights (max-shifted softmax).
std::vector<double> Normalize(const std::vector<double>& lw) {
  const double m = *std::max_element(lw.begin(), lw.end());
  std::vector<double> w(lw.size());
  double sum = 0.0;
  for (size_t i = 0; i < lw.size(); ++i) sum += (w[i] = std::exp(lw[i] - m));
  for (double& x : w) x /= sum;
  return w;
}

double MaxRelDiff(const std::vector<double>& a_log, const std::vector<double>& b_log) {
  const std::vector<double> a = Normalize(a_log), b = Normalize(b_log);
  double worst = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    // Weights below 1e-200 are zero for any resampling, and subnormal doubles carry only a few
    // significant bits: a relative difference there measures the floating-point format, not the
    // algorithm.
    const double scale = std::max(std::abs(a[i]), std::abs(b[i]));
    if (scale > 1e-200) worst = std::max(worst, std::abs(a[i] - b[i]) / scale);
  }
  return worst;
}

Eigen::VectorXf UnitVector(std::mt19937_64& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  Eigen::VectorXf v(kDim);
  for (int d = 0; d < kDim; ++d) v[d] = n(rng);
  return v.normalized();
}

struct Scene {
  std::shared_ptr<const map::RoadMap> map;
  geo::Pose2 truth;
  perception::Grid esdf;
  Eigen::MatrixXf landmark_features, point_features;
  std::vector<Eigen::Vector3f> point_positions;
  std::vector<Eigen::Vector2d> landmark_positions;
  Observation observation;
};

absl::StatusOr<Scene> BuildScene(int landmarks, uint64_t seed) {
  Scene s;
  map::TownOptions town;
  town.seed = seed;
  const std::string path = absl::StrCat("/tmp/altpilot_bench_town_", getpid(), "_", seed, ".osm");
  if (auto st = map::WriteTown(town, path); !st.ok()) return st.status();
  auto loaded = map::RoadMap::Load(path);
  std::remove(path.c_str());
  if (!loaded.ok()) return loaded.status();
  s.map = *loaded;
  s.truth = s.map->SamplePoses(1, seed, /*both_directions=*/true)[0];

  // ESDF of the true frame: E = width/2 − distance to the centerline (m, positive on road), ±5 m.
  s.esdf.x_min = -10, s.esdf.y_min = -20, s.esdf.resolution_m = 0.25, s.esdf.rows = 240, s.esdf.cols = 160;
  s.esdf.data.resize(static_cast<size_t>(s.esdf.rows) * s.esdf.cols);
  for (int r = 0; r < s.esdf.rows; ++r) {
    for (int c = 0; c < s.esdf.cols; ++c) {
      const auto hit = s.map->index().Nearest(s.truth * s.esdf.CellCenter(r, c));
      const double e = hit ? 0.5 * s.map->graph().edges[hit->edge].width_m - hit->distance_m : -5.0;
      s.esdf.at(r, c) = static_cast<float>(std::clamp(e, -5.0, 5.0));
    }
  }

  std::mt19937_64 rng(seed * 7919 + 17);
  std::uniform_real_distribution<double> ux(2.0, 45.0), uy(-25.0, 25.0);
  std::normal_distribution<float> noise(0.0f, 1.0f);
  s.landmark_features.resize(kDim, landmarks);
  s.point_features.resize(kDim, kPoints);
  s.point_positions.resize(kPoints);
  for (int n = 0; n < kPoints; ++n) {
    s.point_features.col(n) = UnitVector(rng);
    s.point_positions[n] = Eigen::Vector3f(static_cast<float>(ux(rng)), static_cast<float>(uy(rng)), 0.5f);
  }
  for (int j = 0; j < landmarks; ++j) {
    const Eigen::Vector2d k_vehicle(ux(rng), uy(rng));
    s.landmark_positions.push_back(s.truth * k_vehicle);
    s.landmark_features.col(j) = UnitVector(rng);
    // A planted point: the landmark seen with 0.3 m position noise and a similar feature.
    const int n = j * (kPoints / std::max(landmarks, 1)) % kPoints;
    Eigen::VectorXf f = s.landmark_features.col(j) + 0.5f * UnitVector(rng);
    s.point_features.col(n) = f.normalized();
    s.point_positions[n] = Eigen::Vector3f(static_cast<float>(k_vehicle.x()) + 0.3f * noise(rng),
                                           static_cast<float>(k_vehicle.y()) + 0.3f * noise(rng), 0.5f);
  }
  // Perception's matching (not timed): the same brute force the direct form repeats per particle.
  for (int j = 0; j < landmarks; ++j) {
    const perception::LandmarkMatch m = BruteForceMatch(s.landmark_features, j, s.point_features, s.point_positions);
    LandmarkObservation lo;
    lo.map_position = s.landmark_positions[j];
    lo.matched = m.point >= 0;
    lo.similarity = m.similarity;
    lo.matched_point = m.position.head<2>();
    s.observation.landmarks.push_back(lo);
  }
  return s;
}

std::vector<Particle> Particles(const geo::Pose2& truth, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> pos(0.0, 15.0), yaw(0.0, 0.3);
  std::vector<Particle> out(n);
  for (Particle& p : out) {
    p.x = truth.x() + pos(rng), p.y = truth.y() + pos(rng), p.theta = geo::WrapAngle(truth.theta() + yaw(rng));
    p.weight = 1.0 / n;
  }
  return out;
}

}  // namespace

absl::StatusOr<std::vector<BenchRow>> RunLocalizationBench(const std::vector<int>& particle_counts, int landmarks,
                                                           uint64_t seed, int direct_subset) {
  if (landmarks < 1 || landmarks > 10000) return absl::InvalidArgumentError("landmarks must be in [1, 10000]");
  if (direct_subset < 1) return absl::InvalidArgumentError("direct_subset must be >= 1");
  for (int n : particle_counts) {
    if (n < 1 || n > 10000000) return absl::InvalidArgumentError(absl::StrCat("particle count ", n, " not in [1, 1e7]"));
  }
  auto scene = BuildScene(landmarks, seed);
  if (!scene.ok()) return scene.status();
  Scene& s = *scene;
  s.observation.esdf = &s.esdf;  // set here: the scene was moved out of BuildScene
  ObservationOptions options;
  auto made = MakeObservationModel("altpilot", options, s.map);
  if (!made.ok()) return made.status();
  const auto* model = static_cast<const AltPilotModel*>(made->get());

  std::vector<BenchRow> rows;
  for (int n : particle_counts) {
    const std::vector<Particle> particles = Particles(s.truth, n, seed + static_cast<uint64_t>(n));
    std::vector<double> fast;
    if (auto st = model->LogWeights(particles, s.observation, &fast); !st.ok()) return st;  // warm-up
    double best = 1e300;
    const int reps = std::clamp(2000000 / n, 3, 50);
    for (int r = 0; r < reps; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      if (auto st = model->LogWeights(particles, s.observation, &fast); !st.ok()) return st;
      best = std::min(best, Ms(std::chrono::steady_clock::now() - t0));
    }
    // The per-frame matching the fast path needs before its weights: perception's own matcher
    // (one K × N matrix product and a column-wise max, once per frame), warm, best of 5.
    std::vector<perception::FeaturePoint> points(s.point_positions.size());
    for (size_t i = 0; i < points.size(); ++i) points[i].position = s.point_positions[i];
    double match_best = 1e300;
    for (int r = 0; r < 6; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      auto matches = perception::MatchLandmarks(points, s.point_features, s.landmark_features);
      const double ms = Ms(std::chrono::steady_clock::now() - t0);
      if (!matches.ok()) return matches.status();
      if (r > 0) match_best = std::min(match_best, ms);
    }
    const int m = std::min(n, direct_subset);
    const std::vector<Particle> subset(particles.begin(), particles.begin() + m);
    // Warm on both sides: the better of two runs.
    double direct_subset_ms = 1e300;
    absl::StatusOr<std::vector<double>> direct;
    for (int r = 0; r < 2; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      direct = DirectAlgorithm1(subset, s.landmark_features, s.point_features, s.point_positions,
                                s.landmark_positions, s.observation.camera, &s.esdf, *s.map, options,
                                &model->road_points());
      direct_subset_ms = std::min(direct_subset_ms, Ms(std::chrono::steady_clock::now() - t0));
      if (!direct.ok()) return direct.status();
    }
    auto exact = DirectAlgorithm1(subset, s.landmark_features, s.point_features, s.point_positions,
                                  s.landmark_positions, s.observation.camera, &s.esdf, *s.map, options, nullptr);
    if (!exact.ok()) return exact.status();
    const std::vector<double> fast_subset(fast.begin(), fast.begin() + m);

    BenchRow row;
    row.particles = n, row.landmarks = landmarks, row.points = kPoints;
    row.fast_ms = best;
    row.direct_ms = direct_subset_ms * n / m;
    row.speedup = row.direct_ms / std::max(best, 1e-9);
    row.match_ms = match_best;
    row.weights_ms = best;
    row.total_ms = match_best + best;
    row.speedup_total = row.direct_ms / std::max(row.total_ms, 1e-9);
    row.max_rel_diff = MaxRelDiff(fast_subset, *direct);
    row.max_rel_diff_exact_roads = MaxRelDiff(fast_subset, *exact);
    row.direct_scaled_from = m;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace altpilot::localization

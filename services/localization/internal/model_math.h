#ifndef ALTPILOT_SERVICES_LOCALIZATION_INTERNAL_MODEL_MATH_H_
#define ALTPILOT_SERVICES_LOCALIZATION_INTERNAL_MODEL_MATH_H_

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "services/localization/localization_types.h"
#include "services/localization/observation_model.h"
#include "services/perception/perception_types.h"

// The per-particle terms of Algorithm 1 (docs/localization.md), shared by the fast path and the direct
// reference so that both evaluate the same floating-point expressions.
namespace altpilot::localization::internal {

// A particle pose with its rotation evaluated once: maps map-frame points into the vehicle frame.
struct ParticleFrame {
  double x, y, c, s;
  // With `scaled` the rotation carries 1/scale: map meters become the vehicle's (world) meters, in
  // which perception measures landmarks. The road terms (ESDF, MapLite) stay unscaled: their sums
  // over road points reward shrinking the points toward the car, which would bias the scale up;
  // a few percent of scale hardly moves a road edge a few meters away anyway.
  ParticleFrame(const Particle& p, bool scaled)
      : x(p.x), y(p.y), c(std::cos(p.theta) / (scaled ? p.scale : 1.0)), s(std::sin(p.theta) / (scaled ? p.scale : 1.0)) {}
  // p⁻¹ ∘ (mx, my) (/ scale): vehicle-frame coordinates of a map-frame point.
  Eigen::Vector2d ToVehicle(double mx, double my) const {
    const double dx = mx - x, dy = my - y;
    return {c * dx + s * dy, -s * dx + c * dy};
  }
};

// The weight-averaged odometry scale of a set (weights as the filter left them; uniform when they
// sum to nothing). ObservationOptions::shared_sensor_scale.
inline double MeanScale(const std::vector<Particle>& particles) {
  double w = 0.0, ws = 0.0;
  for (const Particle& p : particles) w += p.weight, ws += p.weight * p.scale;
  if (w > 0.0 && std::isfinite(ws)) return ws / w;
  double sum = 0.0;
  for (const Particle& p : particles) sum += p.scale;
  return particles.empty() ? 1.0 : sum / static_cast<double>(particles.size());
}

// The camera view with its trigonometry evaluated once per frame.
struct CameraFrame {
  double px, py, c, s, cos_half_fov, max_range_sq;
  explicit CameraFrame(const CameraView& v)
      : px(v.position.x()), py(v.position.y()), c(std::cos(v.yaw)), s(std::sin(v.yaw)),
        cos_half_fov(std::cos(0.5 * std::min(v.horizontal_fov_rad, 2 * M_PI))),
        max_range_sq(v.max_range_m * v.max_range_m) {}
  // Step 1 of Algorithm 1: is a vehicle-frame point inside the field of view and range?
  // Angle test without atan2: the bearing φ satisfies |φ| ≤ fov/2 ⇔ x_cam ≥ cos(fov/2)·r.
  bool Sees(const Eigen::Vector2d& q) const {
    const double ux = q.x() - px, uy = q.y() - py;
    const double cx = c * ux + s * uy, cy = -s * ux + c * uy;
    const double r2 = cx * cx + cy * cy;
    if (r2 > max_range_sq) return false;
    if (cos_half_fov >= 0.0) return cx >= 0.0 && cx * cx >= cos_half_fov * cos_half_fov * r2;
    return cx >= cos_half_fov * std::sqrt(r2);
  }
};

// Is a vehicle-frame point (perception's match l̃) within the camera's range? A match beyond it
// is no evidence for any particle (beyond the paper): K̃(p) holds only landmarks within range of
// p, so a landmark matched 47 m ahead rewarded only the particles that put it within 40 m, a few
// meters ahead of the truth, and none that put it where it was: a pull ahead on every such frame
// (on demo seed 6 a confirmed set was 8 m ahead of the truth after 160 m, with matches at
// 41–48 m in most frames).
inline bool WithinCameraRange(const CameraView& camera, const Eigen::Vector2d& point) {
  return (point - camera.position).squaredNorm() <= camera.max_range_m * camera.max_range_m;
}

// Step 3: d = α + σ(β d̃), d̃ = 1/(dist + ε). σ(β d̃) ∈ (0.5, 1) for β, d̃ > 0, and the options
// require α ∈ [-0.5, 0], so d ∈ [0, 1] without clamping; the clamp only guards rounding.
inline double DistanceFactor(double dist_m, const ObservationOptions& o) {
  const double d_tilde = 1.0 / (dist_m + o.epsilon);
  const double d = o.alpha + 1.0 / (1.0 + std::exp(-o.beta * d_tilde));
  return std::clamp(d, 0.0, 1.0);
}

// Steps 1-4 for one landmark: c·d when k_j is visible from the particle, else 0. The distance
// ‖p∘l − k‖ is evaluated as ‖l − p⁻¹∘k‖ in the vehicle frame (equal for a rigid transform).
// `view`: the frame in which visibility is judged (ObservationOptions::scale_free_visibility).
inline double LandmarkTerm(const ParticleFrame& pf, const ParticleFrame& view, const CameraFrame& cam, double kx,
                           double ky, double lx, double ly, double similarity, const ObservationOptions& o) {
  if (!cam.Sees(view.ToVehicle(kx, ky))) return 0.0;
  const Eigen::Vector2d q = pf.ToVehicle(kx, ky);
  const double ex = q.x() - lx, ey = q.y() - ly;
  return similarity * DistanceFactor(std::sqrt(ex * ex + ey * ey), o);
}

// The mixture landmark term of ObservationOptions::mixture_landmarks for one landmark, in nats:
// ln(1 − π + π·A·N(r; 0, σ²)) when k_j is visible from the particle, else 0. `pi` = π(c) and
// `area` = A are per match and per frame; sigma2 = σ² at the match's range.
inline double MixtureLandmarkTerm(const ParticleFrame& pf, const ParticleFrame& view, const CameraFrame& cam, double kx,
                                  double ky, double lx, double ly, double pi, double area_over_2pi, double sigma2) {
  if (!cam.Sees(view.ToVehicle(kx, ky))) return 0.0;
  const Eigen::Vector2d q = pf.ToVehicle(kx, ky);
  const double ex = q.x() - lx, ey = q.y() - ly;
  return std::log(1.0 - pi + pi * area_over_2pi / sigma2 * std::exp(-0.5 * (ex * ex + ey * ey) / sigma2));
}

// π(c) of ObservationOptions::mixture_landmarks.
inline double MatchProbability(double similarity, const ObservationOptions& o) {
  return o.match_max_probability / (1.0 + std::exp(-o.match_logit_slope * (similarity - o.match_logit_center)));
}

// The frame's evidence factor of ObservationOptions::evidence_length_m.
inline double EvidenceFactor(double displacement_m, const ObservationOptions& o) {
  if (!(o.evidence_length_m > 0.0) || !std::isfinite(displacement_m)) return 1.0;
  return std::clamp(displacement_m / o.evidence_length_m, 0.0, 1.0);
}

// The negative-information test of ObservationOptions::miss_penalty: is map landmark k inside the
// camera's field of view and within sqrt(range_sq) of the camera, seen from the particle?
inline bool ExpectedInView(const ParticleFrame& pf, const CameraFrame& cam, double kx, double ky, double range_sq) {
  const Eigen::Vector2d q = pf.ToVehicle(kx, ky);
  const double ux = q.x() - cam.px, uy = q.y() - cam.py;
  return ux * ux + uy * uy <= range_sq && cam.Sees(q);
}

// The frame's ESDF prepared for look-ups (the grid must outlive the view).
// `clamp_m` > 0 bounds every look-up to [−clamp_m, clamp_m] (ObservationOptions::esdf_clamp_m).
struct EsdfView {
  double x_min, y_min, inv_res;
  int rows, cols;
  const float* data;
  double lo, hi;
  // `road_cap_m` > 0 bounds the positive side further (ObservationOptions::esdf_road_cap_m).
  explicit EsdfView(const perception::Grid& g, double clamp_m = 0.0, double road_cap_m = 0.0)
      : EsdfView(g, g.data.data()) {
    lo = clamp_m > 0.0 ? -clamp_m : -HUGE_VAL;
    hi = std::min(clamp_m > 0.0 ? clamp_m : HUGE_VAL, road_cap_m > 0.0 ? road_cap_m : HUGE_VAL);
  }
  // The grid's geometry over other per-cell values (`values` has the grid's size and layout), read
  // unbounded: the calibrated likelihood ratio of ObservationOptions::esdf_likelihood.
  EsdfView(const perception::Grid& g, const float* values)
      : x_min(g.x_min), y_min(g.y_min), inv_res(1.0 / g.resolution_m), rows(g.rows), cols(g.cols), data(values),
        lo(-HUGE_VAL), hi(HUGE_VAL) {}
};

// ρ(E) of ObservationOptions::esdf_likelihood: how much more often a map road point lands on ESDF
// value E (m) at the true pose than at a pose drawn over the map's roads (legal heading). Measured
// at 0 % map noise on the development drives (seed 7, scenarios 0–1 of carla-town01, carla-town02,
// bautzen, berlin-siegessaeule, krems, monaco, known start; 3,888 frames, the 8 random poses per
// frame from RoadIndex::SamplePose): every road point of the v nearest that falls inside the
// frame's grid, histogrammed at the truth and at the random poses (docs/localization.md, "The yaw
// term as a likelihood ratio"). Off the seen road (E < 0) 0.6 % of the truth's points and 12.6 %
// of the random poses' (the ratio 0.05 on every map: 0.02–0.08); then the ratio rises with the
// depth, made monotone where two neighbouring bins crossed (0.5–1 m and 1–1.5 m), and is held flat
// beyond 6 m (a plaza or a junction says no more).
inline double EsdfLikelihoodRatio(double e) {
  static constexpr double kE[] = {0.0, 0.25, 1.0, 1.75, 2.25, 3.0, 4.0, 6.0};
  static constexpr double kRho[] = {0.05, 0.33, 0.58, 0.82, 1.0, 1.22, 1.5, 1.8};
  constexpr int n = sizeof(kE) / sizeof(kE[0]);
  if (!(e > kE[0])) return kRho[0];  // NaN reads as off the road
  for (int i = 1; i < n; ++i) {
    if (e < kE[i]) return kRho[i - 1] + (kRho[i] - kRho[i - 1]) * (e - kE[i - 1]) / (kE[i] - kE[i - 1]);
  }
  return kRho[n - 1];
}

// The frame's ESDF turned into per-point log likelihood ratios, ln((1 − ε)·ρ(E) + ε), cell by cell
// (same layout), so the per-particle loop reads one value per road point as before.
// Through a table at 1 cm steps over [0, 6] m, where ρ is not constant (a logarithm per table entry
// instead of one per cell: 601 against the grid's ~45,000).
inline void EsdfLogRatios(const perception::Grid& esdf, double outlier, std::vector<float>* out) {
  constexpr int kSteps = 600;
  constexpr double kTop = 6.0;
  float table[kSteps + 1];
  for (int k = 0; k <= kSteps; ++k) {
    table[k] = static_cast<float>(std::log((1.0 - outlier) * EsdfLikelihoodRatio(kTop * k / kSteps) + outlier));
  }
  out->resize(esdf.data.size());
  for (size_t i = 0; i < esdf.data.size(); ++i) {
    const double e = esdf.data[i];
    const int k = e > 0.0 ? static_cast<int>(std::min(e, kTop) * (kSteps / kTop) + 0.5) : 0;  // NaN: off the road
    (*out)[i] = table[k];
  }
}

// Ẽ(r) = E(p⁻¹ ∘ r), nearest cell of the vehicle-frame ESDF; 0 outside the grid (no evidence).
// Branch-free (the in/out pattern of road points is unpredictable): an outside point reads cell 0
// and the select discards it.
inline double EsdfAt(const EsdfView& e, const ParticleFrame& pf, const Eigen::Vector2d& r) {
  if (e.rows == 0 || e.cols == 0) return 0.0;  // an empty grid: nothing to read (predictable)
  const double dx = r.x() - pf.x, dy = r.y() - pf.y;
  const double fr = (pf.c * dx + pf.s * dy - e.x_min) * e.inv_res;
  const double fc = (-pf.s * dx + pf.c * dy - e.y_min) * e.inv_res;
  const bool in = (fr >= 0.0) & (fc >= 0.0) & (fr < e.rows) & (fc < e.cols);
  const int ir = in ? static_cast<int>(fr) : 0, ic = in ? static_cast<int>(fc) : 0;
  const double v = std::clamp(static_cast<double>(e.data[static_cast<size_t>(ir) * e.cols + ic]), e.lo, e.hi);
  return in ? v : 0.0;
}

// Step 5 over a set of map-frame road points (4 partial sums: independent add chains).
inline double YawTerm(const EsdfView& e, const ParticleFrame& pf, const Eigen::Vector2d* points, int count) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  int i = 0;
  for (; i + 4 <= count; i += 4) {
    s0 += EsdfAt(e, pf, points[i]);
    s1 += EsdfAt(e, pf, points[i + 1]);
    s2 += EsdfAt(e, pf, points[i + 2]);
    s3 += EsdfAt(e, pf, points[i + 3]);
  }
  for (; i < count; ++i) s0 += EsdfAt(e, pf, points[i]);
  return (s0 + s1) + (s2 + s3);
}

}  // namespace altpilot::localization::internal

#endif  // ALTPILOT_SERVICES_LOCALIZATION_INTERNAL_MODEL_MATH_H_

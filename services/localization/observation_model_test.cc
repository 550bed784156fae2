// Observation models on a straight-road fixture with a synthetic ESDF and landmarks.
#include "services/localization/observation_model.h"

#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "services/localization/altpilot_model.h"
#include "services/localization/internal/model_math.h"
#include "services/localization/road_point_cache.h"
#include "services/map/road_map.h"
#include "services/map/testing/osm_fixtures.h"
#include "services/map/town_generator.h"

namespace altpilot::localization {
namespace {

using map::testing::OsmFixture;

class ObservationModelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    OsmFixture f;
    f.Road(-300, 0, 300, 0, {{"highway", "residential"}});
    const std::string path = map::testing::TempPath("obs_straight.osm");
    ASSERT_TRUE(f.Write(path).ok());
    auto m = map::RoadMap::Load(path);
    std::remove(path.c_str());
    ASSERT_TRUE(m.ok()) << m.status();
    map_ = *m;
    const map::RoadEdge& e = map_->graph().edges.front();
    width_ = e.width_m;
    ASSERT_GT(width_, 2.0);
    const Eigen::Vector2d mid = 0.5 * (map_->stats().bbox_map.min + map_->stats().bbox_map.max);
    const auto hit = map_->index().Nearest(mid);
    ASSERT_TRUE(hit);
    truth_ = geo::Pose2(hit->point, hit->heading);
    // ESDF at the truth: width/2 − distance to the centerline (m, positive on road), clamped ±5.
    esdf_.x_min = -10, esdf_.y_min = -20, esdf_.resolution_m = 0.25, esdf_.rows = 240, esdf_.cols = 160;
    esdf_.data.resize(static_cast<size_t>(esdf_.rows) * esdf_.cols);
    for (int r = 0; r < esdf_.rows; ++r) {
      for (int c = 0; c < esdf_.cols; ++c) {
        const auto h = map_->index().Nearest(truth_ * esdf_.CellCenter(r, c));
        esdf_.at(r, c) = static_cast<float>(std::clamp(0.5 * width_ - h->distance_m, -5.0, 5.0));
      }
    }
    for (const Eigen::Vector2d& v : {Eigen::Vector2d(10, 6), Eigen::Vector2d(20, -6), Eigen::Vector2d(30, 7),
                                     Eigen::Vector2d(15, -8)}) {
      obs_.landmarks.push_back(Landmark(v));
    }
    obs_.esdf = &esdf_;
  }

  // A landmark at vehicle-frame `v` of the truth, matched exactly with c = 0.9.
  LandmarkObservation Landmark(const Eigen::Vector2d& v) const {
    LandmarkObservation l;
    l.map_position = truth_ * v;
    l.matched_point = v.cast<float>();
    l.similarity = 0.9f;
    l.matched = true;
    return l;
  }
  Particle At(double forward, double left, double dtheta) const {
    const Eigen::Vector2d p = truth_ * Eigen::Vector2d(forward, left);
    return Particle{p.x(), p.y(), truth_.theta() + dtheta, 1.0};
  }
  std::vector<double> Weights(const std::string& name, const std::vector<Particle>& ps, const Observation& o,
                              const ObservationOptions& opt = {}) const {
    auto model = MakeObservationModel(name, opt, map_);
    EXPECT_TRUE(model.ok()) << model.status();
    std::vector<double> lw;
    EXPECT_TRUE((*model)->LogWeights(ps, o, &lw).ok());
    EXPECT_EQ(lw.size(), ps.size());
    return lw;
  }

  std::shared_ptr<const map::RoadMap> map_;
  double width_ = 0;
  geo::Pose2 truth_;
  perception::Grid esdf_;
  Observation obs_;
};

TEST_F(ObservationModelTest, TruePoseBeatsDisplacedAndRotatedPoses) {
  const std::vector<Particle> ps = {At(0, 0, 0),  At(3, 0, 0),  At(-3, 0, 0),         At(0, 3, 0),
                                    At(0, -3, 0), At(0, 0, 0.35), At(0, 0, -0.35)};
  for (const char* name : {"altpilot", "altpilot-l"}) {
    const std::vector<double> lw = Weights(name, ps, obs_);
    for (size_t i = 1; i < ps.size(); ++i) EXPECT_GT(lw[0], lw[i] + 1.0) << name << " pose " << i;
  }
}

TEST_F(ObservationModelTest, AltPilotLIgnoresTheEsdf) {
  const std::vector<Particle> ps = {At(0, 0, 0), At(2, 1, 0.1), At(-4, -2, -0.2)};
  Observation no_esdf = obs_;
  no_esdf.esdf = nullptr;
  EXPECT_EQ(Weights("altpilot-l", ps, obs_), Weights("altpilot-l", ps, no_esdf));
  EXPECT_NE(Weights("altpilot", ps, obs_), Weights("altpilot", ps, no_esdf));
}

TEST_F(ObservationModelTest, YawTermPrefersTheRightHeading) {
  Observation only_esdf;
  only_esdf.esdf = &esdf_;
  const std::vector<Particle> ps = {At(0, 0, 0), At(0, 0, 0.35), At(0, 0, -0.35), At(0, 0, 0.1)};
  const std::vector<double> lw = Weights("altpilot", ps, only_esdf);
  EXPECT_GT(lw[0], lw[1] + 1.0);
  EXPECT_GT(lw[0], lw[2] + 1.0);
  EXPECT_GT(lw[0], lw[3]);
  EXPECT_GT(lw[3], lw[1]);
}

// The yaw term as a calibrated likelihood ratio (ObservationOptions::esdf_likelihood) keeps the
// heading order of the linear term on the same frame.
TEST_F(ObservationModelTest, YawTermAsALikelihoodRatioPrefersTheRightHeading) {
  Observation only_esdf;
  only_esdf.esdf = &esdf_;
  ObservationOptions opt;
  opt.esdf_likelihood = true;
  const std::vector<Particle> ps = {At(0, 0, 0), At(0, 0, 0.35), At(0, 0, -0.35), At(0, 0, 0.1), At(0, 2.5, 0)};
  const std::vector<double> lw = Weights("altpilot", ps, only_esdf, opt);
  EXPECT_GT(lw[0], lw[1] + 1.0);
  EXPECT_GT(lw[0], lw[2] + 1.0);
  EXPECT_GT(lw[0], lw[3]);
  EXPECT_GT(lw[3], lw[1]);
  EXPECT_GT(lw[0], lw[4]);  // beside the centerline, nearer the edge
}

// Each road point's log ratio is bounded: off the seen road it costs ln((1 − ε)·ρ(E < 0) + ε)
// however far off, so a pose whose road points fall 40 m from the road costs what one 1 m off
// does (the linear term: 40 times as much), and the whole term moves a log weight by at most
// esdf_effective_points × the largest per-point ratio.
TEST_F(ObservationModelTest, EsdfLikelihoodBoundsWhatOneRoadPointCosts) {
  perception::Grid near_off = esdf_, far_off = esdf_;
  std::fill(near_off.data.begin(), near_off.data.end(), -1.0f);
  std::fill(far_off.data.begin(), far_off.data.end(), -40.0f);
  Observation a, b;
  a.esdf = &near_off, b.esdf = &far_off;
  ObservationOptions opt;
  opt.esdf_likelihood = true;
  const std::vector<Particle> ps = {At(0, 0, 0)};
  const double near_lw = Weights("altpilot", ps, a, opt)[0], far_lw = Weights("altpilot", ps, b, opt)[0];
  EXPECT_DOUBLE_EQ(near_lw, far_lw);
  const double per_point = std::log((1 - opt.esdf_outlier) * internal::EsdfLikelihoodRatio(-1.0) + opt.esdf_outlier);
  EXPECT_LT(near_lw, 0.0);
  EXPECT_GE(near_lw, opt.esdf_effective_points * per_point - 1e-9);
  EXPECT_GT(Weights("altpilot", ps, a)[0], Weights("altpilot", ps, b)[0] + 1.0);  // linear: far off costs more
  // ρ rises with the depth inside the road and is flat past the table's end; NaN reads as off the road.
  EXPECT_LT(internal::EsdfLikelihoodRatio(0.1), internal::EsdfLikelihoodRatio(1.5));
  EXPECT_LT(internal::EsdfLikelihoodRatio(1.5), internal::EsdfLikelihoodRatio(3.5));
  EXPECT_DOUBLE_EQ(internal::EsdfLikelihoodRatio(7.0), internal::EsdfLikelihoodRatio(70.0));
  EXPECT_DOUBLE_EQ(internal::EsdfLikelihoodRatio(std::nan("")), internal::EsdfLikelihoodRatio(-5.0));
  ObservationOptions bad = opt;
  bad.esdf_outlier = 0.0;
  EXPECT_FALSE(MakeObservationModel("altpilot", bad, map_).ok());
  bad = opt;
  bad.esdf_effective_points = 0.0;
  EXPECT_FALSE(MakeObservationModel("altpilot", bad, map_).ok());
}

// A frame inside a plaza or a wide junction: the observed road reaches far beyond the mapped one,
// and the ESDF (distance to the nearest non-road cell) keeps growing across it, here toward the
// left. Uncapped, the yaw term rewards a particle for putting the map's road points deeper into
// that area (a particle to the right of the truth sees them farther left); capped at
// esdf_road_cap_m every road point inside the road counts the same, and the poses tie.
TEST_F(ObservationModelTest, WideRoadAreaPullsNoPose) {
  perception::Grid plaza = esdf_;
  for (int r = 0; r < plaza.rows; ++r) {
    for (int c = 0; c < plaza.cols; ++c) plaza.at(r, c) = static_cast<float>(4.0 + 0.5 * (plaza.CellCenter(r, c).y() + 20.0));
  }
  Observation only_esdf;
  only_esdf.esdf = &plaza;
  const std::vector<Particle> ps = {At(0, 0, 0), At(0, -3, 0), At(0, -6, 0)};
  ObservationOptions paper;
  paper.esdf_road_cap_m = 0;
  const std::vector<double> uncapped = Weights("altpilot", ps, only_esdf, paper);
  EXPECT_GT(uncapped[1], uncapped[0] + 1.0);
  EXPECT_GT(uncapped[2], uncapped[1] + 1.0);
  const std::vector<double> capped = Weights("altpilot", ps, only_esdf);
  EXPECT_DOUBLE_EQ(capped[1], capped[0]);
  EXPECT_DOUBLE_EQ(capped[2], capped[0]);
  // Off the road the term is unchanged: a pose whose road points fall off the observed road
  // still loses by their full negative distance.
  perception::Grid edge = esdf_;
  for (float& v : edge.data) v = std::min(v, 3.0f);
  Observation beside;
  beside.esdf = &edge;
  const std::vector<double> lw = Weights("altpilot", {At(0, 0, 0), At(0, 8, 0)}, beside);
  EXPECT_GT(lw[0], lw[1] + 1.0);
}

TEST_F(ObservationModelTest, LandmarkOutsideTheFovContributesNothing) {
  Observation none;
  Observation behind;
  behind.landmarks.push_back(Landmark({-10, 0}));   // behind the camera
  behind.landmarks.push_back(Landmark({30, 40}));   // 90° to the left, outside a 90° FOV
  behind.landmarks.push_back(Landmark({60, 0}));    // beyond the 40 m range
  Observation ahead;
  ahead.landmarks.push_back(Landmark({10, 2}));
  const std::vector<Particle> ps = {At(0, 0, 0)};
  EXPECT_EQ(Weights("altpilot-l", ps, behind)[0], Weights("altpilot-l", ps, none)[0]);
  EXPECT_EQ(Weights("altpilot-l", ps, none)[0], 0.0);
  // A visible perfectly placed landmark adds c·(α + σ(β/ε)) / T (Algorithm 1) ...
  ObservationOptions o;
  o.mixture_landmarks = false;
  EXPECT_NEAR(Weights("altpilot-l", ps, ahead, o)[0],
              0.9 * (o.alpha + 1.0 / (1.0 + std::exp(-o.beta / o.epsilon))) / o.temperature, 1e-5);
  // ... or ln(1 − π + π·A/(2πσ²)) nats (the mixture), A the camera's view, σ² at its range.
  const ObservationOptions m;
  const double pi = m.match_max_probability / (1.0 + std::exp(-m.match_logit_slope * (0.9 - m.match_logit_center)));
  const double range = (Eigen::Vector2d(10, 2) - CameraView().position).norm();
  const double s2 = m.landmark_sigma_m * m.landmark_sigma_m + std::pow(m.landmark_sigma_per_m * range, 2);
  const double area = 0.5 * (M_PI / 2) * 40.0 * 40.0;
  EXPECT_NEAR(Weights("altpilot-l", ps, ahead, m)[0], std::log(1 - pi + pi * area / (2 * M_PI * s2)), 1e-9);
}

TEST_F(ObservationModelTest, MixtureBoundsWhatAWrongLandmarkCostsAndIgnoresPoorMatches) {
  // One landmark 20 m ahead; the particles put it from 0 to 12 m away from the match.
  Observation o;
  o.landmarks.push_back(Landmark({20, 0}));
  std::vector<Particle> ps;
  for (double back = 0; back <= 12; back += 1) ps.push_back(At(-back, 0, 0));
  ObservationOptions m;
  m.miss_penalty = 0;
  const double pi = m.match_max_probability / (1.0 + std::exp(-m.match_logit_slope * (0.9 - m.match_logit_center)));
  const std::vector<double> lw = Weights("altpilot-l", ps, o, m);
  for (size_t i = 1; i < lw.size(); ++i) {
    EXPECT_LT(lw[i], lw[i - 1]) << i;                 // the farther, the less likely
    EXPECT_GE(lw[i], std::log(1 - pi) - 1e-12) << i;  // but never below the clutter bound
  }
  EXPECT_NEAR(lw.back(), std::log(1 - pi), 0.05);
  // A poor match (cosine 0.2: π ≈ 0.002) is nearly clutter wherever the particle is, while
  // Algorithm 1 rewards it by its cosine.
  o.landmarks[0].similarity = 0.2f;
  const std::vector<double> poor = Weights("altpilot-l", ps, o, m);
  for (double w : poor) EXPECT_LT(std::abs(w), 0.1);
  ObservationOptions a1 = m;
  a1.mixture_landmarks = false;
  EXPECT_GT(Weights("altpilot-l", ps, o, a1)[0], 0.5);
}

TEST_F(ObservationModelTest, EsdfClampBoundsEachRoadPoint) {
  // Every cell of this frame says "far from any road": unbounded, 32 road points cost 32 × 50 m.
  perception::Grid off = esdf_;
  std::fill(off.data.begin(), off.data.end(), -50.0f);
  Observation o;
  o.esdf = &off;
  ObservationOptions m;
  const std::vector<Particle> ps = {At(0, 0, 0)};
  const double unbounded = Weights("altpilot", ps, o, m)[0];
  m.esdf_clamp_m = 2.0;
  const double bounded = Weights("altpilot", ps, o, m)[0];
  // The road points inside the grid (those outside add nothing either way), each −50 or −2.
  EXPECT_LT(unbounded, -10.0);
  EXPECT_NEAR(bounded, unbounded * 2.0 / 50.0, 1e-9);
}

TEST_F(ObservationModelTest, EvidenceLengthCountsOverlappingFramesOnce) {
  const std::vector<Particle> ps = {At(0, 0, 0), At(3, 1, 0.1), At(-4, -2, -0.2)};
  ObservationOptions m;
  m.evidence_length_m = 2.0;
  Observation o = obs_;
  const std::vector<double> whole = Weights("altpilot", ps, o, m);  // displacement unknown: in full
  o.displacement_m = 0.2;
  const std::vector<double> tenth = Weights("altpilot", ps, o, m);
  o.displacement_m = 5.0;
  const std::vector<double> beyond = Weights("altpilot", ps, o, m);
  for (size_t i = 0; i < ps.size(); ++i) {
    EXPECT_NEAR(tenth[i], 0.1 * whole[i], 1e-9 * std::abs(whole[i]) + 1e-12) << i;
    EXPECT_EQ(beyond[i], whole[i]) << i;
  }
}

// A particle's odometry scale places the landmarks it sees but does not decide which it sees: a
// scale of 0.85 makes a map landmark 22 m ahead look 25.9 m away, and judged in that scaled frame
// it fell outside the miss term's 25 m and beyond the camera's 40 m for one 36 m ahead, so a low
// scale escaped the cost of landmarks nobody detects.
TEST_F(ObservationModelTest, TheOdometryScaleDoesNotChooseWhichLandmarksAreInView) {
  Observation o;
  for (const Eigen::Vector2d& v : {Eigen::Vector2d(22, 3), Eigen::Vector2d(36, -3)}) {
    LandmarkObservation l = Landmark(v);
    l.similarity = 0.45f;                  // a confident match (π ≈ 0.48) ...
    l.matched_point = Eigen::Vector2f(5, -30);  // ... of something else, far to the side
    o.landmarks.push_back(l);
  }
  Particle low = At(0, 0, 0);
  low.scale = 0.85;
  const std::vector<Particle> ps = {At(0, 0, 0), low};
  ObservationOptions own;  // each particle places landmarks with its own scale (not the set's)
  own.shared_sensor_scale = false;
  ObservationOptions scaled = own;
  scaled.scale_free_visibility = false;
  const std::vector<double> map_scale = Weights("altpilot-l", ps, o, own),
                            particle_scale = Weights("altpilot-l", ps, o, scaled);
  EXPECT_LT(map_scale[0], 0.0);  // both landmarks in view, neither explained: a cost
  EXPECT_DOUBLE_EQ(map_scale[1], map_scale[0]);
  EXPECT_DOUBLE_EQ(particle_scale[0], map_scale[0]);
  EXPECT_GT(particle_scale[1], particle_scale[0] + 0.3);  // the low scale saw neither
  // Where a landmark is seen still depends on the scale: matched where the truth puts it, the
  // low-scale particle (which puts it 15 % farther) gains less.
  Observation right = o;
  for (LandmarkObservation& l : right.landmarks) l.matched_point = (truth_.inverse() * l.map_position).cast<float>();
  const std::vector<double> lw = Weights("altpilot-l", ps, right, own);
  EXPECT_GT(lw[0], lw[1] + 0.1);
}

TEST_F(ObservationModelTest, AnExpectedLandmarkPerceptionDoesNotSeeCountsAgainstThePose) {
  // The map has a landmark 15 m ahead of the truth and one 35 m ahead; perception's best point for
  // their query is a poor match far to the side (nothing of the kind in the frame).
  Observation o;
  for (const Eigen::Vector2d& v : {Eigen::Vector2d(15, 4), Eigen::Vector2d(35, -3)}) {
    LandmarkObservation l = Landmark(v);
    l.similarity = 0.2f;
    l.matched_point = Eigen::Vector2f(5, -30);
    o.landmarks.push_back(l);
  }
  // The truth expects both in view, a pose facing the other way expects nothing.
  const std::vector<Particle> ps = {At(0, 0, 0), At(0, 0, M_PI)};
  ObservationOptions on;
  on.mixture_landmarks = false;  // Algorithm 1's landmark term (the mixture's is below)
  ObservationOptions off = on;
  off.miss_penalty = 0;
  const std::vector<double> with = Weights("altpilot-l", ps, o, on), without = Weights("altpilot-l", ps, o, off);
  EXPECT_EQ(with[1], 0.0);
  EXPECT_EQ(without[1], 0.0);
  EXPECT_GE(without[0], 0.0);  // Algorithm 1 alone: no cost for what it expected and did not get
  // Only the landmark within miss_range_m (25 m) counts: one miss_penalty, in log-weight units.
  EXPECT_NEAR(with[0] - without[0], -on.miss_penalty / on.temperature, 1e-9);
  EXPECT_LT(with[0], with[1] - 0.5);
  // Detected (similarity ≥ agreement_min_similarity, at the right place): no cost.
  Observation seen = o;
  for (auto& l : seen.landmarks) l.similarity = 0.9f, l.matched_point = (truth_.inverse() * l.map_position).cast<float>();
  EXPECT_GT(Weights("altpilot-l", ps, seen, on)[0], 0.5);
  EXPECT_EQ(Weights("altpilot-l", ps, seen, on), Weights("altpilot-l", ps, seen, off));
}

TEST_F(ObservationModelTest, AgreementRadiusGrowsWithTheDetectionsRange) {
  // A detection 33 m from the camera, its landmark on the map 3.6 m beyond it (the near side of an
  // object): within 3 m + 0.05 · 33 m.
  Observation o;
  o.detections.push_back({0.9f, Eigen::Vector2f(34, -5), true});
  LandmarkObservation l = Landmark({37.5, -6});
  l.matched_point = Eigen::Vector2f(34, -5);
  l.detection = 0;
  o.landmarks.push_back(l);
  ObservationOptions fixed;
  fixed.agreement_radius_per_m = 0;
  for (const auto& [opt, agrees] : {std::pair{ObservationOptions{}, true}, std::pair{fixed, false}}) {
    auto model = MakeObservationModel("altpilot", opt, map_);
    ASSERT_TRUE(model.ok());
    const auto a = (*model)->Agreement(At(0, 0, 0), o, false);
    ASSERT_TRUE(a.has_value());
    EXPECT_EQ(a->fraction, agrees ? 1.0 : 0.0);
    EXPECT_EQ(a->explained.size(), agrees ? 1u : 0u);
  }
  // Near the car the radius stays close to agreement_radius_m: 3.8 m off at 7 m contradicts.
  Observation near;
  near.detections.push_back({0.9f, Eigen::Vector2f(8, 2), true});
  LandmarkObservation k = Landmark({11.8, 2});
  k.detection = 0;
  near.landmarks.push_back(k);
  auto model = MakeObservationModel("altpilot", {}, map_);
  ASSERT_TRUE(model.ok());
  const auto a = (*model)->Agreement(At(0, 0, 0), near, false);
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->fraction, 0.0);
}

TEST_F(ObservationModelTest, MapLiteIsSharpAcrossAndFlatAlongAStraightRoad) {
  Observation o;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> along(-10, 30), across(-0.45 * width_, 0.45 * width_), off(2, 6);
  for (int i = 0; i < 300; ++i) {
    o.road_points.emplace_back(along(rng), across(rng));
    const double side = i % 2 ? 1.0 : -1.0;
    o.offroad_points.emplace_back(along(rng), side * (0.5 * width_ + off(rng)));
  }
  const std::vector<Particle> ps = {At(0, 0, 0), At(0, 2, 0), At(0, -2, 0), At(5, 0, 0), At(-5, 0, 0)};
  ObservationOptions untempered;
  untempered.maplite_effective_points = 0;
  const std::vector<double> lw = Weights("maplite", ps, o, untempered);
  const double across_drop = std::min(lw[0] - lw[1], lw[0] - lw[2]);
  EXPECT_GT(across_drop, 10.0);
  for (int i : {3, 4}) {
    EXPECT_NEAR(std::exp(lw[i] - lw[0]), 1.0, 0.05);  // along-track weight ratio ≈ 1
    EXPECT_LT(std::abs(lw[i] - lw[0]), 0.01 * across_drop);
  }
}

TEST_F(ObservationModelTest, MapLiteCountsAScanAsEffectivePointsWhateverItsSize) {
  // The same scan geometry sampled with 100 and with 400 points per class: untempered, the
  // evidence grows with the count; tempered, it is the effective count's whatever the sampling.
  auto scan = [&](int n) {
    Observation o;
    for (int i = 0; i < n; ++i) {
      const double along = -10 + 40.0 * i / n;
      o.road_points.emplace_back(along, 0.4 * width_ * std::sin(i));
      o.offroad_points.emplace_back(along, (i % 2 ? 1.0 : -1.0) * (0.5 * width_ + 3.0));
    }
    return o;
  };
  const std::vector<Particle> ps = {At(0, 0, 0), At(0, 2.5, 0)};
  ObservationOptions untempered, tempered;
  untempered.maplite_effective_points = 0;
  untempered.maplite_max_points = tempered.maplite_max_points = 1000;
  tempered.maplite_effective_points = 8;
  const auto drop = [&](int n, const ObservationOptions& o) {
    const std::vector<double> lw = Weights("maplite", ps, scan(n), o);
    return lw[0] - lw[1];
  };
  EXPECT_GT(drop(400, untempered), 3.0 * drop(100, untempered));
  EXPECT_NEAR(drop(400, tempered), drop(400, untempered) * 8.0 / 800.0, 1e-9);
  EXPECT_NEAR(drop(400, tempered), drop(100, tempered), 0.25 * drop(100, tempered));
  EXPECT_GT(drop(400, tempered), 0.5);  // still prefers the lane
  ObservationOptions bad;
  bad.maplite_effective_points = -1;
  EXPECT_EQ(ValidateObservationOptions(bad).code(), absl::StatusCode::kInvalidArgument);
}

// Within one frame a particle's own odometry scale moves where it expects each landmark (1.25: a
// landmark 30 m away on the map is expected at 24 m), so the frame's range errors choose among
// scales. With shared_sensor_scale every particle places landmarks with the set's weight-averaged
// scale, and particles that differ only in scale score alike.
TEST_F(ObservationModelTest, SharedSensorScaleLeavesTheScaleToTheDistanceDriven) {
  Particle base = At(0, 0, 0), fast = At(0, 0, 0);
  base.weight = 0.75, fast.weight = 0.25;
  fast.scale = 1.25;
  const std::vector<Particle> ps = {base, fast};
  Observation o = obs_;
  o.esdf = nullptr;
  ObservationOptions own, shared;
  own.shared_sensor_scale = false;
  shared.shared_sensor_scale = true;
  const std::vector<double> each = Weights("altpilot", ps, o, own);
  EXPECT_GT(each[0] - each[1], 1.0);  // the landmarks pick the scale
  const std::vector<double> common = Weights("altpilot", ps, o, shared);
  EXPECT_EQ(common[0], common[1]);
  // ... placed at the mean scale 0.75·1 + 0.25·1.25 = 1.0625: a little worse than at scale 1.
  EXPECT_LT(common[0], each[0]);
  EXPECT_GT(common[0], each[1]);
}

// A car 15 m before a side street on its left, on a map that has the side street there and
// nowhere else along the road. ALT-Pilot's yaw term only asks whether the map's road points fall
// on the seen road, so without an ESDF it cannot tell the junction from a plain stretch; the
// two-sided term (road_edge_weight) sees the side street's road points and prefers the junction.
TEST(AltPilotRoadEdges, ASideStreetCountsOnlyWithTheTwoSidedTerm) {
  OsmFixture f;
  f.Road(-300, 0, 300, 0, {{"highway", "residential"}});
  f.Road(0, 0, 0, 200, {{"highway", "residential"}});
  const std::string path = map::testing::TempPath("obs_side_street.osm");
  ASSERT_TRUE(f.Write(path).ok());
  auto loaded = map::RoadMap::Load(path);
  std::remove(path.c_str());
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  const std::shared_ptr<const map::RoadMap> map = *loaded;
  const double half = 0.5 * map->graph().edges.front().width_m;
  Observation o;  // vehicle frame of the car at (−15, 0) heading east
  for (double x = -10; x < 30; x += 0.5) {
    o.road_points.emplace_back(x, 0.8 * half * std::sin(x));
    o.offroad_points.emplace_back(x, -(half + 3.0));
    if (std::abs(x - 15.0) > half + 1.0) o.offroad_points.emplace_back(x, half + 3.0);
  }
  for (double y = half + 1.0; y < 25; y += 0.5) o.road_points.emplace_back(15.0 + 0.8 * half * std::sin(y), y);
  const std::vector<Particle> ps = {Particle{-15, 0, 0, 1.0}, Particle{-150, 0, 0, 1.0}};
  auto weights = [&](const std::string& name, double w) {
    ObservationOptions opt;
    opt.road_edge_weight = w;
    auto model = MakeObservationModel(name, opt, map);
    EXPECT_TRUE(model.ok()) << model.status();
    std::vector<double> lw;
    EXPECT_TRUE((*model)->LogWeights(ps, o, &lw).ok());
    return lw;
  };
  const std::vector<double> one_sided = weights("altpilot", 0.0);
  EXPECT_EQ(one_sided[0], one_sided[1]);
  const std::vector<double> two_sided = weights("altpilot", 1.0);
  EXPECT_GT(two_sided[0] - two_sided[1], 1.0);
  const std::vector<double> doubled = weights("altpilot", 2.0);
  EXPECT_NEAR(doubled[0] - doubled[1], 2.0 * (two_sided[0] - two_sided[1]), 1e-9);
  const std::vector<double> landmarks_only = weights("altpilot-l", 1.0);  // ALT-Pilot(L) has no road term
  EXPECT_EQ(landmarks_only[0], landmarks_only[1]);
  ObservationOptions bad;
  bad.road_edge_weight = -1;
  EXPECT_EQ(ValidateObservationOptions(bad).code(), absl::StatusCode::kInvalidArgument);
}

TEST_F(ObservationModelTest, AblationMethodsSwitchOffOneAdditionEach) {
  for (const std::string& name : MethodNames()) {
    auto m = MakeObservationModel(name == "altpilot-plain" ? "altpilot" : name, {}, map_);
    ASSERT_TRUE(m.ok()) << name << ": " << m.status();
  }
  EXPECT_TRUE((*MakeObservationModel("altpilot", {}, map_))->observes_scale());
  EXPECT_FALSE((*MakeObservationModel("altpilot-noscale", {}, map_))->observes_scale());
  EXPECT_TRUE((*MakeObservationModel("altpilot-noneg", {}, map_))->observes_scale());
  EXPECT_TRUE(MethodUsesLandmarks("altpilot-plain"));
  EXPECT_FALSE(MethodUsesLandmarks("maplite"));
  // No negative information: a landmark expected in view and not detected costs nothing.
  Observation o;
  LandmarkObservation l = Landmark(Eigen::Vector2d(15, 4));
  l.similarity = 0.2f;
  l.matched_point = Eigen::Vector2f(5, -30);
  o.landmarks.push_back(l);
  const std::vector<Particle> ps = {At(0, 0, 0)};
  EXPECT_LT(Weights("altpilot", ps, o)[0], Weights("altpilot-noneg", ps, o)[0] - 0.5);
}

TEST_F(ObservationModelTest, DeadReckIsMotionOnly) {
  auto model = MakeObservationModel("deadreck", {}, map_);
  ASSERT_TRUE(model.ok());
  EXPECT_FALSE((*model)->uses_observations());
  std::vector<double> lw = {5, 5};
  ASSERT_TRUE((*model)->LogWeights({At(0, 0, 0), At(9, 9, 1)}, obs_, &lw).ok());
  EXPECT_EQ(lw, std::vector<double>({0.0, 0.0}));
}

TEST_F(ObservationModelTest, FastPathEqualsTheDirectForm) {
  constexpr int kDim = 16, kPoints = 60;
  std::mt19937_64 rng(9);
  std::normal_distribution<float> n(0.0f, 1.0f);
  std::uniform_real_distribution<double> ux(1, 42), uy(-20, 20);
  Eigen::MatrixXf lf(kDim, 6), pf(kDim, kPoints);
  std::vector<Eigen::Vector3f> pos(kPoints);
  std::vector<Eigen::Vector2d> lpos;
  for (int i = 0; i < kPoints; ++i) {
    for (int d = 0; d < kDim; ++d) pf(d, i) = n(rng);
    pf.col(i).normalize();
    pos[i] = Eigen::Vector3f(static_cast<float>(ux(rng)), static_cast<float>(uy(rng)), 0.3f);
  }
  Observation o;
  o.esdf = &esdf_;
  for (int j = 0; j < 6; ++j) {
    for (int d = 0; d < kDim; ++d) lf(d, j) = n(rng);
    lf.col(j).normalize();
    lpos.push_back(truth_ * Eigen::Vector2d(ux(rng), uy(rng)));
    const perception::LandmarkMatch m = BruteForceMatch(lf, j, pf, pos);
    LandmarkObservation l;
    l.map_position = lpos.back();
    l.matched = m.point >= 0;
    l.similarity = m.similarity;
    l.matched_point = m.position.head<2>();
    o.landmarks.push_back(l);
  }
  std::vector<Particle> ps;
  std::normal_distribution<double> d(0, 6), a(0, 0.3);
  for (int i = 0; i < 300; ++i) ps.push_back(At(d(rng), d(rng), a(rng)));
  ObservationOptions opt;
  auto model = MakeObservationModel("altpilot", opt, map_);
  ASSERT_TRUE(model.ok());
  std::vector<double> fast;
  ASSERT_TRUE((*model)->LogWeights(ps, o, &fast).ok());
  const auto& cache = static_cast<const AltPilotModel&>(**model).road_points();
  auto direct = DirectAlgorithm1(ps, lf, pf, pos, lpos, o.camera, &esdf_, *map_, opt, &cache);
  ASSERT_TRUE(direct.ok()) << direct.status();
  for (size_t i = 0; i < ps.size(); ++i) {
    EXPECT_NEAR(fast[i], (*direct)[i], 1e-7 * std::max(1.0, std::abs(fast[i]))) << i;
  }
  // The cache against exact k-NN: the yaw term differs by at most a few samples' worth.
  auto exact = DirectAlgorithm1(ps, lf, pf, pos, lpos, o.camera, &esdf_, *map_, opt, nullptr);
  ASSERT_TRUE(exact.ok());
  for (size_t i = 0; i < ps.size(); ++i) {
    EXPECT_NEAR(fast[i], (*exact)[i], 2 * 5.0 * opt.lambda / opt.temperature) << i;
  }
}

TEST_F(ObservationModelTest, RoadPointCacheIsExactAtCellCenters) {
  RoadPointCache cache(map_, 32, 0.5);
  RoadPointCache::Scratch scratch;
  for (double s : {-40.0, -3.0, 0.0, 17.0}) {
    const Eigen::Vector2d p = truth_ * Eigen::Vector2d(s, 1.0);
    const RoadPointCache::Span span = cache.Lookup(p, &scratch);
    ASSERT_EQ(span.size, 32);
    double max_d = 0;
    for (int i = 0; i < span.size; ++i) max_d = std::max(max_d, (span.data[i] - p).norm());
    // 32 samples 1 m apart on a line, nearest a point 1 m off it: within ≈ 16.5 m (+ cell radius).
    EXPECT_LT(max_d, 17.5);
  }
}

TEST_F(ObservationModelTest, RegistryAndOptionsRejectBadInput) {
  EXPECT_EQ(MakeObservationModel("amcl", {}, map_).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(MakeObservationModel("altpilot", {}, nullptr).status().code(), absl::StatusCode::kInvalidArgument);
  for (const char* name : {"altpilot", "altpilot-l", "maplite", "deadreck"}) {
    auto m = MakeObservationModel(name, {}, map_);
    ASSERT_TRUE(m.ok()) << name;
    EXPECT_EQ((*m)->name(), name);
  }
  std::vector<ObservationOptions> bad(8);
  bad[0].alpha = NAN;
  bad[1].alpha = 0.3;  // d could exceed 1
  bad[2].beta = 0;
  bad[3].epsilon = -1;
  bad[4].temperature = 0;
  bad[5].road_points_v = 0;
  bad[6].lambda = INFINITY;
  bad[7].maplite_outlier = 1.0;
  for (const auto& o : bad) {
    EXPECT_EQ(ValidateObservationOptions(o).code(), absl::StatusCode::kInvalidArgument);
    EXPECT_FALSE(MakeObservationModel("altpilot", o, map_).ok());
  }
  EXPECT_TRUE(ValidateObservationOptions({}).ok());

  std::vector<double> lw;
  auto model = MakeObservationModel("altpilot", {}, map_);
  ASSERT_TRUE(model.ok());
  EXPECT_EQ((*model)->LogWeights({Particle{NAN, 0, 0, 1}}, obs_, &lw).code(), absl::StatusCode::kInvalidArgument);
  Observation nan_lm = obs_;
  nan_lm.landmarks[0].map_position.x() = NAN;
  EXPECT_EQ((*model)->LogWeights({At(0, 0, 0)}, nan_lm, &lw).code(), absl::StatusCode::kInvalidArgument);
  perception::Grid broken = esdf_;
  broken.data.pop_back();
  Observation bad_grid = obs_;
  bad_grid.esdf = &broken;
  EXPECT_EQ((*model)->LogWeights({At(0, 0, 0)}, bad_grid, &lw).code(), absl::StatusCode::kInvalidArgument);
  Observation nan_pt;
  nan_pt.road_points.emplace_back(NAN, 0.0f);
  auto ml = MakeObservationModel("maplite", {}, map_);
  ASSERT_TRUE(ml.ok());
  EXPECT_EQ((*ml)->LogWeights({At(0, 0, 0)}, nan_pt, &lw).code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace altpilot::localization

namespace altpilot::localization {
namespace {

// The fast path's road points equal exact k-NN everywhere on a town with intersections, also at
// particles beyond the map's extent (a cell once borrowed another cell's "sure" prefix there).
TEST(RoadPointCacheTown, FastYawTermEqualsExactKnnAcrossTheTown) {
  const std::string path = map::testing::TempPath("cache_town.osm");
  map::TownOptions town;
  town.seed = 3;
  town.size_m = 500;
  ASSERT_TRUE(map::WriteTown(town, path).ok());
  auto m = map::RoadMap::Load(path);
  std::remove(path.c_str());
  ASSERT_TRUE(m.ok());
  perception::Grid esdf;  // a smooth field, so any wrong road point changes the sum
  esdf.x_min = -10, esdf.y_min = -20, esdf.resolution_m = 0.25, esdf.rows = 240, esdf.cols = 160;
  esdf.data.resize(static_cast<size_t>(esdf.rows) * esdf.cols);
  for (int r = 0; r < esdf.rows; ++r) {
    for (int c = 0; c < esdf.cols; ++c) esdf.at(r, c) = static_cast<float>(std::sin(0.1 * r) + std::cos(0.07 * c));
  }
  for (const bool likelihood : {false, true}) {
    SCOPED_TRACE(likelihood ? "likelihood ratio" : "linear");
    ObservationOptions opt;
    opt.lambda = 1.0;
    opt.esdf_likelihood = likelihood;
    auto model = MakeObservationModel("altpilot", opt, *m);
    ASSERT_TRUE(model.ok());
    Observation obs;
    obs.esdf = &esdf;
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-320, 320), yaw(-M_PI, M_PI);
    std::vector<Particle> ps(400);
    for (auto& p : ps) p = {u(rng), u(rng), yaw(rng), 1.0};
    std::vector<double> fast;
    ASSERT_TRUE((*model)->LogWeights(ps, obs, &fast).ok());
    auto exact = DirectAlgorithm1(ps, Eigen::MatrixXf(512, 0), Eigen::MatrixXf(512, 0), {}, {}, obs.camera, &esdf,
                                  **m, opt, nullptr);
    ASSERT_TRUE(exact.ok()) << exact.status();
    int differ = 0, nonzero = 0;
    for (size_t i = 0; i < ps.size(); ++i) {
      differ += std::abs(fast[i] - (*exact)[i]) > 1e-6 * (1 + std::abs(fast[i]));
      nonzero += fast[i] != 0.0;
    }
    EXPECT_EQ(differ, 0);
    EXPECT_GT(nonzero, 100);
  }
}

}  // namespace
}  // namespace altpilot::localization

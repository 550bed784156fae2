// The particle filter on a small road fixture with a test-only Gaussian observation model around the
// (noisily measured) true pose, so these tests do not depend on the production observation models.
#include "services/localization/particle_filter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "common/random.h"
#include "services/localization/internal/filter_estimate.h"
#include "services/localization/internal/filter_resampling.h"
#include "services/map/road_map.h"
#include "services/map/testing/osm_fixtures.h"

namespace altpilot::localization {
namespace {

// Two parallel 800 m roads 200 m apart joined by three cross streets (about 2.2 km of road).
std::shared_ptr<const map::RoadMap> Ladder() {
  static std::shared_ptr<const map::RoadMap> m = [] {
    map::testing::OsmFixture f;
    const auto south = f.Road(0, 0, 800, 0, {{"highway", "secondary"}}, 200);
    const auto north = f.Road(0, 200, 800, 200, {{"highway", "secondary"}}, 200);
    for (size_t i : {0, 2, 4}) f.Way({south[i], f.Node(i * 200.0, 100), north[i]}, {{"highway", "residential"}});
    const std::string path = map::testing::TempPath("ladder.osm");
    EXPECT_TRUE(f.Write(path).ok());
    auto r = map::RoadMap::Load(path);
    EXPECT_TRUE(r.ok()) << r.status();
    std::remove(path.c_str());
    return r.ok() ? *r : nullptr;
  }();
  return m;
}

// What the test model scores against: the measured pose and an additive log-likelihood offset.
struct Measured {
  geo::Pose2 pose;
  double offset = 0;
};

// log w = offset − ‖Δp‖²/(2σ²) − Δθ²/(2σθ²) around `measured->pose`.
class GaussianModel : public ObservationModel {
 public:
  GaussianModel(std::shared_ptr<Measured> measured, bool uses = true) : m_(std::move(measured)), uses_(uses) {}
  std::string name() const override { return "test-gaussian"; }
  bool uses_observations() const override { return uses_; }
  absl::Status LogWeights(const std::vector<Particle>& particles, const Observation&,
                          std::vector<double>* out) const override {
    out->resize(particles.size());
    const double mx = m_->pose.x(), my = m_->pose.y(), mt = m_->pose.theta();
    for (size_t i = 0; i < particles.size(); ++i) {
      const Particle& p = particles[i];
      const double dt = geo::WrapAngle(p.theta - mt);
      (*out)[i] = m_->offset - ((p.x - mx) * (p.x - mx) + (p.y - my) * (p.y - my)) / (2 * 2.0 * 2.0) -
                  dt * dt / (2 * 0.2 * 0.2);
    }
    return absl::OkStatus();
  }

 private:
  std::shared_ptr<Measured> m_;
  bool uses_;
};

// Drives the truth along the road network and feeds the filter noisy odometry and measurements.
class Drive {
 public:
  Drive(std::shared_ptr<const map::RoadMap> map, const Eigen::Vector2d& start_offset, double odo_scale = 1.0)
      : map_(std::move(map)), measured_(std::make_shared<Measured>()), rng_(77), odo_scale_(odo_scale) {
    const auto rp = map_->index().Nearest(map_->stats().bbox_map.min + start_offset);
    truth_ = geo::Pose2(rp->point, rp->heading);
    if (std::cos(truth_.theta()) < 0) truth_ = geo::Pose2(rp->point, rp->heading + M_PI);  // drive east
  }
  std::shared_ptr<Measured> measured() const { return measured_; }
  const geo::Pose2& truth() const { return truth_; }
  void Teleport(const Eigen::Vector2d& by) {
    const auto rp = map_->index().Nearest(truth_.translation() + by);
    truth_ = geo::Pose2(rp->point, std::cos(rp->heading - truth_.theta()) < 0 ? rp->heading + M_PI : rp->heading);
  }
  // Moves 2 m along the road, predicts and updates the filter (observation absent if !observe).
  void Step(ParticleFilter& filter, bool observe = true) {
    const Eigen::Vector2d ahead = truth_ * Eigen::Vector2d(2.0, 0.0);
    const auto rp = map_->index().Nearest(ahead);
    const double h = std::cos(rp->heading - truth_.theta()) < 0 ? rp->heading + M_PI : rp->heading;
    const geo::Pose2 next(rp->point, h);
    const geo::Pose2 d = geo::Between(truth_, next);
    const auto [n1, n2] = random::StandardNormalPair(rng_);
    const auto [n3, n4] = random::StandardNormalPair(rng_);
    const geo::Pose2 odo(odo_scale_ * d.x() * (1 + 0.02 * n1), d.y() + 0.02 * n2, d.theta() + 0.005 * n3);
    truth_ = next;
    measured_->pose = geo::Pose2(truth_.x() + 0.5 * n4, truth_.y() + 0.5 * n1 * n2 / 2, truth_.theta());
    ASSERT_TRUE(filter.Predict(odo).ok());
    ASSERT_TRUE(filter.Update(observe ? &observation_ : nullptr).ok());
  }
  double MedianDistance(const ParticleFilter& f) const {
    std::vector<double> d;
    for (const Particle& p : f.particles()) d.push_back(std::hypot(p.x - truth_.x(), p.y - truth_.y()));
    std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
    return d[d.size() / 2];
  }
  double MeanError(const ParticleFilter& f) const {
    return (f.estimate().mean.translation() - truth_.translation()).norm();
  }

 private:
  std::shared_ptr<const map::RoadMap> map_;
  std::shared_ptr<Measured> measured_;
  std::mt19937_64 rng_;
  double odo_scale_;
  geo::Pose2 truth_;
  Observation observation_;
};

std::unique_ptr<ParticleFilter> MakeFilter(std::shared_ptr<Measured> m, FilterOptions o = {}, bool uses = true) {
  auto f = ParticleFilter::Create(o, std::make_unique<GaussianModel>(std::move(m), uses), Ladder());
  EXPECT_TRUE(f.ok()) << f.status();
  return f.ok() ? std::move(*f) : nullptr;
}

bool Converged(const Drive& drive, const ParticleFilter& f) {
  return drive.MedianDistance(f) < 5.0 && f.estimate().position_variance_m2 < 10.0;
}

TEST(ParticleFilter, GlobalStartConvergesAndTracks) {
  ASSERT_TRUE(Ladder());
  Drive drive(Ladder(), {100, 0});
  auto f = MakeFilter(drive.measured());
  ASSERT_TRUE(f->InitializeGlobal().ok());
  EXPECT_EQ(f->estimate().health, Health::kLocalizing);
  EXPECT_GT(f->estimate().position_variance_m2, 1000.0);
  int converged_at = -1;
  for (int i = 0; i < 30 && converged_at < 0; ++i) {
    drive.Step(*f);
    if (Converged(drive, *f)) converged_at = i + 1;
  }
  ASSERT_GT(converged_at, 0) << "median " << drive.MedianDistance(*f);
  std::printf("converged after %d updates (%d m)\n", converged_at, 2 * converged_at);
  double max_err = 0, sum_err = 0;
  const int steps = 150;  // 300 m
  for (int i = 0; i < steps; ++i) {
    drive.Step(*f);
    max_err = std::max(max_err, drive.MeanError(*f));
    sum_err += drive.MeanError(*f);
    EXPECT_EQ(f->estimate().health, Health::kLocalized) << i;
  }
  std::printf("tracking over 300 m: mean error %.2f m, max %.2f m\n", sum_err / steps, max_err);
  EXPECT_LT(sum_err / steps, 1.5);
  EXPECT_LT(max_err, 3.0);
  const Estimate e = f->estimate();
  EXPECT_EQ(e.particle_count, 2000);
  EXPECT_EQ(static_cast<int>(e.subsample.size()), 200);
  EXPECT_FALSE(e.motion_only);
  EXPECT_LT(std::abs(geo::WrapAngle(e.mean.theta() - drive.truth().theta())), 0.1);
}

// A probe is scored next to the set and changes nothing: at the truth of a tracking filter it is
// within a few nats of the best particle, 50 m off below every one of them; motion-only updates
// score none.
TEST(ParticleFilter, AProbeIsScoredBesideTheSetWithoutChangingIt) {
  Drive drive(Ladder(), {100, 0});
  auto f = MakeFilter(drive.measured());
  auto twin = MakeFilter(drive.measured());
  ASSERT_TRUE(f->InitializeAround(drive.truth(), Eigen::Vector3d(1, 1, 0.01).asDiagonal()).ok());
  ASSERT_TRUE(twin->InitializeAround(drive.truth(), Eigen::Vector3d(1, 1, 0.01).asDiagonal()).ok());
  Drive again(Ladder(), {100, 0});  // the same measurements for the twin
  for (int i = 0; i < 10; ++i) {
    f->SetProbe(Particle{drive.truth().x(), drive.truth().y(), drive.truth().theta(), 1.0, 1.0});
    drive.Step(*f);
    again.Step(*twin);
  }
  f->SetProbe(Particle{drive.truth().x(), drive.truth().y(), drive.truth().theta(), 1.0, 1.0});
  drive.Step(*f);
  again.Step(*twin);
  ASSERT_TRUE(f->last_probe().has_value());
  const ProbeScore at_truth = *f->last_probe();
  EXPECT_GT(at_truth.percentile, 0.05);  // the measurement is the truth + 0.5 m noise: near, not best
  EXPECT_LT(at_truth.best_log_likelihood - at_truth.log_likelihood, 5.0);
  const Eigen::Vector2d off = drive.truth() * Eigen::Vector2d(0, 50);
  f->SetProbe(Particle{off.x(), off.y(), drive.truth().theta(), 1.0, 1.0});
  drive.Step(*f);
  again.Step(*twin);
  ASSERT_TRUE(f->last_probe().has_value());
  EXPECT_EQ(f->last_probe()->percentile, 0.0);
  EXPECT_GT(f->last_probe()->best_log_likelihood - f->last_probe()->log_likelihood, 100.0);
  // Scoring the probe moved nothing: the twin without one holds the same particles.
  ASSERT_EQ(f->particles().size(), twin->particles().size());
  for (size_t i = 0; i < f->particles().size(); ++i) EXPECT_EQ(f->particles()[i].x, twin->particles()[i].x);
  drive.Step(*f, /*observe=*/false);
  EXPECT_FALSE(f->last_probe().has_value());
}

TEST(ParticleFilter, MotionOnlyErrorGrowsWithDistance) {
  Drive drive(Ladder(), {50, 0}, /*odo_scale=*/1.03);  // 3 % odometry scale error
  auto f = MakeFilter(drive.measured(), {}, /*uses=*/false);
  ASSERT_TRUE(f->InitializeAround(drive.truth(), Eigen::Vector3d(0.25, 0.25, 0.001).asDiagonal()).ok());
  double err_20m = 0, var_20m = 0;
  for (int i = 0; i < 300; ++i) {
    drive.Step(*f);
    if (i == 9) err_20m = drive.MeanError(*f), var_20m = f->estimate().position_variance_m2;
    EXPECT_TRUE(f->estimate().motion_only);
  }
  const double err = drive.MeanError(*f);
  std::printf("motion only: error %.2f m after 20 m, %.2f m after 600 m; variance %.1f -> %.1f m2\n", err_20m, err,
              var_20m, f->estimate().position_variance_m2);
  EXPECT_GT(err, 10.0);
  EXPECT_GT(err, 5 * err_20m);
  EXPECT_GT(f->estimate().position_variance_m2, 10 * var_20m);
}

TEST(ParticleFilter, NullObservationIsMotionOnlyWithoutReweighting) {
  Drive drive(Ladder(), {100, 0});
  auto f = MakeFilter(drive.measured());
  ASSERT_TRUE(f->InitializeAround(drive.truth(), Eigen::Matrix3d::Identity()).ok());
  const double w0 = f->particles()[0].weight;
  drive.Step(*f, /*observe=*/false);
  EXPECT_TRUE(f->estimate().motion_only);
  EXPECT_EQ(f->estimate().updates, 1u);
  for (const Particle& p : f->particles()) ASSERT_EQ(p.weight, w0);
  drive.Step(*f);
  EXPECT_FALSE(f->estimate().motion_only);
}

TEST(ParticleFilter, KidnappedCarGoesLostAndRecovers) {
  Drive drive(Ladder(), {100, 0});
  // Plain augmented MCL (global injection from the first LOST update); the re-spread around the
  // set that comes first by default is RecoveryRespreadsAroundTheSetBeforeInjectingGlobally.
  FilterOptions o;
  o.recovery_global_after_m = 0;
  auto f = MakeFilter(drive.measured(), o);
  ASSERT_TRUE(f->InitializeGlobal().ok());
  for (int i = 0; i < 40; ++i) drive.Step(*f);
  ASSERT_TRUE(Converged(drive, *f));
  drive.Teleport({0, 200});  // onto the parallel road, 200 m away
  int lost_at = -1, recovered_at = -1;
  bool injected = false;
  for (int i = 1; i <= 80 && recovered_at < 0; ++i) {
    drive.Step(*f);
    const Estimate e = f->estimate();
    injected |= e.recovering;
    if (lost_at < 0 && e.health == Health::kLost) lost_at = i;
    if (lost_at > 0 && e.health == Health::kLocalized && Converged(drive, *f)) recovered_at = i;
  }
  std::printf("kidnapped: LOST after %d updates, recovered after %d updates\n", lost_at, recovered_at);
  EXPECT_EQ(lost_at, 5);  // lost_after_updates consecutive unlikely updates
  EXPECT_TRUE(injected);
  ASSERT_GT(recovered_at, 0);
  EXPECT_LT(recovered_at, 40);
  for (int i = 0; i < 20; ++i) drive.Step(*f);
  EXPECT_LT(drive.MeanError(*f), 2.0);
  EXPECT_FALSE(f->estimate().recovering);
}

TEST(ParticleFilter, UniformlyUnlikelyObservationsMakeItLost) {
  Drive drive(Ladder(), {100, 0});
  auto f = MakeFilter(drive.measured());
  ASSERT_TRUE(f->InitializeAround(drive.truth(), Eigen::Vector3d(1, 1, 0.01).asDiagonal()).ok());
  for (int i = 0; i < 10; ++i) drive.Step(*f);
  ASSERT_EQ(f->estimate().health, Health::kLocalized);
  drive.measured()->offset = -30;  // every particle 1e-13 times less likely than before
  for (int i = 1; i <= 5; ++i) {
    drive.Step(*f);
    EXPECT_EQ(f->estimate().health == Health::kLost, i == 5) << i;
  }
  EXPECT_TRUE(f->estimate().recovering);
  EXPECT_EQ(f->estimate().particle_count, 2000);
}

// A model that cannot tell one place from another (MapLite's road geometry) is not recovered by
// injecting poses from anywhere: LOST is reported, the set is left where it is.
class NoRelocalizationModel : public GaussianModel {
 public:
  using GaussianModel::GaussianModel;
  bool supports_relocalization() const override { return false; }
};

TEST(ParticleFilter, LostWithoutRelocalizationInjectsNothing) {
  Drive drive(Ladder(), {100, 0});
  auto f = ParticleFilter::Create({}, std::make_unique<NoRelocalizationModel>(drive.measured()), Ladder());
  ASSERT_TRUE(f.ok()) << f.status();
  ASSERT_TRUE((*f)->InitializeAround(drive.truth(), Eigen::Vector3d(1, 1, 0.01).asDiagonal()).ok());
  for (int i = 0; i < 10; ++i) drive.Step(**f);
  drive.measured()->offset = -30;
  for (int i = 1; i <= 8; ++i) drive.Step(**f);
  EXPECT_EQ((*f)->estimate().health, Health::kLost);
  EXPECT_FALSE((*f)->estimate().recovering);
  EXPECT_LT(drive.MedianDistance(**f), 5.0) << "the set stays around the pose it tracked";
}

TEST(ParticleFilter, KldKeepsCountWithinBoundsAndShrinksWhenConverged) {
  Drive drive(Ladder(), {100, 0});
  FilterOptions o;
  o.kld_sampling = true;
  o.particles = 5000;
  o.kld_min = 300;
  o.kld_max = 8000;
  auto f = MakeFilter(drive.measured(), o);
  ASSERT_TRUE(f->InitializeGlobal().ok());
  int first = -1;
  for (int i = 0; i < 40; ++i) {
    drive.Step(*f);
    const int n = f->estimate().particle_count;
    if (i == 0) first = n;
    ASSERT_GE(n, 300);
    ASSERT_LE(n, 8000);
  }
  std::printf("KLD: %d particles after the first update, %d when converged\n", first, f->estimate().particle_count);
  EXPECT_LT(f->estimate().particle_count, 2000);
  EXPECT_TRUE(Converged(drive, *f));
}

// Two places the evidence cannot tell apart at first (a street and its look-alike): the
// likelihood is GaussianModel's around each, log w = log(e^{a − q_right} + e^{b − q_wrong}).
struct TwoPlaces {
  geo::Pose2 right, wrong;
  double wrong_offset = 0;  // b; a = 0
};

class TwoPlaceModel : public ObservationModel {
 public:
  explicit TwoPlaceModel(std::shared_ptr<TwoPlaces> places) : places_(std::move(places)) {}
  std::string name() const override { return "test-two-places"; }
  bool uses_observations() const override { return true; }
  bool judges_by_agreement() const override { return true; }  // never confirmed: no evidence
  absl::Status LogWeights(const std::vector<Particle>& particles, const Observation&,
                          std::vector<double>* out) const override {
    out->resize(particles.size());
    const auto q = [](const Particle& p, const geo::Pose2& at) {
      const double dt = geo::WrapAngle(p.theta - at.theta());
      return ((p.x - at.x()) * (p.x - at.x()) + (p.y - at.y()) * (p.y - at.y())) / (2 * 2.0 * 2.0) +
             dt * dt / (2 * 0.2 * 0.2);
    };
    for (size_t i = 0; i < particles.size(); ++i) {
      const double a = -q(particles[i], places_->right), b = places_->wrong_offset - q(particles[i], places_->wrong);
      const double m = std::max(a, b);
      (*out)[i] = m + std::log(std::exp(a - m) + std::exp(b - m));
    }
    return absl::OkStatus();
  }

 private:
  std::shared_ptr<TwoPlaces> places_;
};

// A global start on the ladder: the right place (south road, heading east) looks e¹ times less
// likely than a look-alike on the north road heading west for 12 updates (24 m), then e² times
// more likely for 10. Returns the final distance of the estimate from the right place.
double TwoPlacesFinalError(int hypotheses) {
  auto places = std::make_shared<TwoPlaces>();
  const Eigen::Vector2d origin = Ladder()->stats().bbox_map.min;
  const auto on_road = [&](const Eigen::Vector2d& p, bool east) {
    const auto rp = Ladder()->index().Nearest(origin + p);
    return geo::Pose2(rp->point, (std::cos(rp->heading) > 0) == east ? rp->heading : rp->heading + M_PI);
  };
  places->right = on_road({100, 0}, true);
  places->wrong = on_road({700, 200}, false);
  FilterOptions o;
  o.hypotheses = hypotheses;
  o.global_particles = 20000;
  o.unconfirmed_tempering = 1;  // the resampling alone
  // The odometry scale carried from the start: its spread dilutes each place's particles, the
  // condition under which plain resampling starves the right place here (with the scale frozen
  // until confirmation, the default, plain resampling keeps it on this ladder too: 2.4 m).
  o.scale_after_confirmation = false;
  auto f = ParticleFilter::Create(o, std::make_unique<TwoPlaceModel>(places), Ladder());
  EXPECT_TRUE(f.ok()) << f.status();
  if (!f.ok()) return 0;
  EXPECT_TRUE((*f)->InitializeGlobal().ok());
  const Observation obs;
  const geo::Pose2 step(2, 0, 0);
  for (int i = 0; i < 22; ++i) {
    places->right = places->right * step;
    places->wrong = places->wrong * step;
    places->wrong_offset = i < 12 ? 1.0 : -2.0;
    EXPECT_TRUE((*f)->Predict(step).ok());
    EXPECT_TRUE((*f)->Update(&obs).ok());
  }
  return ((*f)->estimate().mean.translation() - places->right.translation()).norm();
}

TEST(ParticleFilter, TheRightHypothesisSurvivesALookAlikeThatLooksBetterForAWhile) {
  const double kept = TwoPlacesFinalError(FilterOptions().hypotheses);
  const double plain = TwoPlacesFinalError(0);
  std::printf("two places: final error %.2f m with hypotheses kept, %.1f m with plain resampling\n", kept, plain);
  EXPECT_LT(kept, 3.0);
  EXPECT_GT(plain, 100.0) << "plain resampling starves the right place (what the test relies on)";
}

// GaussianModel with ALT-Pilot's kind of health test: every frame agrees, explained by `landmarks`.
class AgreeingModel : public GaussianModel {
 public:
  AgreeingModel(std::shared_ptr<Measured> m, std::shared_ptr<std::vector<Eigen::Vector2d>> landmarks)
      : GaussianModel(std::move(m)), landmarks_(std::move(landmarks)) {}
  std::optional<AgreementResult> Agreement(const Particle&, const Observation&, bool) const override {
    return AgreementResult{1.0, *landmarks_, {}};
  }
  bool judges_by_agreement() const override { return true; }

 private:
  std::shared_ptr<std::vector<Eigen::Vector2d>> landmarks_;
};

TEST(ParticleFilter, ConfirmationNeedsDistinctLandmarks) {
  for (int needed : {1, 2}) {
    Drive drive(Ladder(), {100, 0});
    auto seen = std::make_shared<std::vector<Eigen::Vector2d>>(1, Eigen::Vector2d(0, 0));
    FilterOptions o;
    o.confirm_landmarks = needed;
    auto f = ParticleFilter::Create(o, std::make_unique<AgreeingModel>(drive.measured(), seen), Ladder());
    ASSERT_TRUE(f.ok()) << f.status();
    ASSERT_TRUE((*f)->InitializeGlobal().ok());
    for (int i = 0; i < 30; ++i) drive.Step(**f);  // 60 m, one landmark agreeing all along
    ASSERT_TRUE(Converged(drive, **f));
    EXPECT_EQ((*f)->estimate().health == Health::kLocalized, needed == 1) << needed;
    seen->front() = Eigen::Vector2d(50, 0);  // a second landmark, 50 m from the first
    for (int i = 0; i < 3; ++i) drive.Step(**f);
    EXPECT_EQ((*f)->estimate().health, Health::kLocalized) << needed;
  }
}

// AgreeingModel whose evidence would select an odometry scale (ObservationModel::observes_scale).
class ScaleAgreeingModel : public AgreeingModel {
 public:
  using AgreeingModel::AgreeingModel;
  bool observes_scale() const override { return true; }
};

// The spread (sd) of the particles' odometry scales.
double ScaleSpread(const ParticleFilter& f) {
  double sum = 0, sum2 = 0;
  for (const Particle& p : f.particles()) sum += p.scale, sum2 += p.scale * p.scale;
  const double n = static_cast<double>(f.particles().size());
  return std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)));
}

TEST(ParticleFilter, TheScaleEntersTheStateWithTheConfirmation) {
  for (bool after : {true, false}) {
    Drive drive(Ladder(), {100, 0});
    auto seen = std::make_shared<std::vector<Eigen::Vector2d>>(1, Eigen::Vector2d(0, 0));
    FilterOptions o;
    o.confirm_landmarks = 1;
    o.scale_after_confirmation = after;
    auto f = ParticleFilter::Create(o, std::make_unique<ScaleAgreeingModel>(drive.measured(), seen), Ladder());
    ASSERT_TRUE(f.ok()) << f.status();
    ASSERT_TRUE((*f)->InitializeGlobal().ok());
    EXPECT_EQ(ScaleSpread(**f) == 0.0, after) << after;  // frozen at 1 until a pose is confirmed
    for (int i = 0; i < 3; ++i) drive.Step(**f);
    if (after) {
      EXPECT_NE((*f)->estimate().health, Health::kLocalized);
      for (const Particle& p : (*f)->particles()) ASSERT_EQ(p.scale, 1.0);
    }
    for (int i = 0; i < 30 && (*f)->estimate().health != Health::kLocalized; ++i) drive.Step(**f);
    ASSERT_EQ((*f)->estimate().health, Health::kLocalized) << after;
    // Confirmed: every particle carries a scale from the prior N(1, 0.1), as after InitializeAround.
    EXPECT_GT(ScaleSpread(**f), 0.05) << after;
    EXPECT_LT(ScaleSpread(**f), 0.15) << after;
  }
}

// GaussianModel with ALT-Pilot's kind of health test but no landmark evidence ever (as under
// realistic features, where a right pose explains about one confident detection in 60); with
// `road_only`, only the distance from the measured pose's road line (y) counts, so every pose
// along that road, both headings, stays likely.
class SilentModel : public GaussianModel {
 public:
  SilentModel(std::shared_ptr<Measured> m, std::shared_ptr<bool> road_only)
      : GaussianModel(m), m_(std::move(m)), road_only_(std::move(road_only)) {}
  absl::Status LogWeights(const std::vector<Particle>& particles, const Observation& obs,
                          std::vector<double>* out) const override {
    if (!*road_only_) return GaussianModel::LogWeights(particles, obs, out);
    out->resize(particles.size());
    for (size_t i = 0; i < particles.size(); ++i) {
      const double dy = particles[i].y - m_->pose.y();
      (*out)[i] = -dy * dy / (2 * 2.0 * 2.0);
    }
    return absl::OkStatus();
  }
  bool judges_by_agreement() const override { return true; }

 private:
  std::shared_ptr<Measured> m_;
  std::shared_ptr<bool> road_only_;
};

TEST(ParticleFilter, AGlobalStartKeepsItsParticlesUntilTheSetConcentrates) {
  for (bool adaptive : {true, false}) {
    Drive drive(Ladder(), {100, 0});
    auto road_only = std::make_shared<bool>(true);
    FilterOptions o;
    o.particles = 1000;
    o.global_particles = 100000;
    o.global_particles_per_m = 10;
    o.adaptive_global_count = adaptive;
    auto f = ParticleFilter::Create(o, std::make_unique<SilentModel>(drive.measured(), road_only), Ladder());
    ASSERT_TRUE(f.ok()) << f.status();
    ASSERT_TRUE((*f)->InitializeGlobal().ok());
    const int global = (*f)->estimate().particle_count;
    EXPECT_NEAR(global, 10 * Ladder()->stats().road_km * 1000, 1.0);
    // The south road, both ways, is all the evidence says: hundreds of meters of likely poses.
    for (int i = 0; i < 5; ++i) drive.Step(**f);
    const int spread = (*f)->estimate().particle_count;
    *road_only = false;  // now the pose itself
    for (int i = 0; i < 25; ++i) drive.Step(**f);
    const int tight = (*f)->estimate().particle_count;
    std::printf("adaptive %d: %d particles at the start, %d along one road, %d converged\n", adaptive, global, spread,
                tight);
    EXPECT_TRUE(Converged(drive, **f)) << adaptive;
    if (adaptive) {
      EXPECT_GT(spread, 10 * o.particles) << "a set spread along a road is kept large";
      EXPECT_LT(tight, 2 * o.particles) << "and shrinks once it has concentrated";
    } else {
      EXPECT_EQ(spread, o.particles);
    }
  }
}

TEST(ParticleFilter, WithoutLandmarksATightSetIsConfirmedAfterConfirmTightM) {
  // {confirm_tight_m, global_particles cap, expected LOCALIZED at the end}: off; on; on but the
  // cap left the map sampled thinner than global_particles_per_m asks (no such confirmation).
  for (const auto& [tight_m, cap, localized] :
       std::initializer_list<std::tuple<double, int, bool>>{{0, 40000, false}, {20, 40000, true}, {20, 5000, false}}) {
    Drive drive(Ladder(), {100, 0});
    FilterOptions o;
    o.global_particles = cap;
    o.global_particles_per_m = 10;
    o.confirm_tight_m = tight_m;
    auto f = ParticleFilter::Create(o, std::make_unique<SilentModel>(drive.measured(), std::make_shared<bool>(false)),
                                    Ladder());
    ASSERT_TRUE(f.ok()) << f.status();
    ASSERT_TRUE((*f)->InitializeGlobal().ok());
    double tight_at = -1;
    for (int i = 0; i < 40; ++i) {
      drive.Step(**f);
      const Estimate e = (*f)->estimate();
      if (tight_at < 0 && e.position_variance_m2 < o.localized_variance_m2) tight_at = 2.0 * (i + 1);
      if (e.health == Health::kLocalized && tight_m > 0) {
        EXPECT_GE(2.0 * (i + 1) - tight_at, tight_m) << "confirmed before it had been tight for confirm_tight_m";
      }
    }
    ASSERT_GT(tight_at, 0);
    ASSERT_TRUE(Converged(drive, **f));
    EXPECT_EQ((*f)->estimate().health == Health::kLocalized, localized) << tight_m << " " << cap;
  }
}

// Every frame holds one confident detection that contradicts the pose, at `object` (map frame).
class ContradictingModel : public GaussianModel {
 public:
  ContradictingModel(std::shared_ptr<Measured> m, std::shared_ptr<Eigen::Vector2d> object)
      : GaussianModel(std::move(m)), object_(std::move(object)) {}
  std::optional<AgreementResult> Agreement(const Particle&, const Observation&, bool) const override {
    AgreementResult r;
    r.fraction = 0.0;
    r.contradicted = {*object_};
    return r;
  }
  bool judges_by_agreement() const override { return true; }

 private:
  std::shared_ptr<Eigen::Vector2d> object_;
};

TEST(ParticleFilter, SequentialTestCountsAPersistentMisdetectionOnce) {
  Drive drive(Ladder(), {100, 0});
  auto object = std::make_shared<Eigen::Vector2d>(130, 5);
  FilterOptions o;
  o.innovation_precision = 0.9;  // ln(0.95 / 0.1) = 2.25 per contradicting object
  o.innovation_chance = 0.05;
  auto f = ParticleFilter::Create(o, std::make_unique<ContradictingModel>(drive.measured(), object), Ladder());
  ASSERT_TRUE(f.ok()) << f.status();
  ASSERT_TRUE((*f)->InitializeAround(drive.truth(), Eigen::Vector3d(1, 1, 0.01).asDiagonal()).ok());
  // One object the vision model misreads, in view for 40 m: one piece of evidence, not twenty.
  for (int i = 0; i < 20; ++i) {
    drive.Step(**f);
    ASSERT_EQ((*f)->estimate().health, Health::kLocalized) << i;
  }
  // A new contradicting object every frame: with the first, three make the log-odds 6.75 ≥ 4.6.
  for (int i = 1; i <= 3; ++i) {
    *object += Eigen::Vector2d(20, 0);
    drive.Step(**f);
    EXPECT_EQ((*f)->estimate().health == Health::kLost, i >= 2) << i;
  }
  // The frame-streak test instead goes LOST on the one persistent object.
  o.sequential_innovation = false;
  auto g = ParticleFilter::Create(o, std::make_unique<ContradictingModel>(drive.measured(), object), Ladder());
  ASSERT_TRUE(g.ok()) << g.status();
  ASSERT_TRUE((*g)->InitializeAround(drive.truth(), Eigen::Vector3d(1, 1, 0.01).asDiagonal()).ok());
  for (int i = 0; i < o.lost_after_updates; ++i) drive.Step(**g);
  EXPECT_EQ((*g)->estimate().health, Health::kLost);
}

TEST(ParticleFilter, RecoveryRespreadsAroundTheSetBeforeInjectingGlobally) {
  Drive drive(Ladder(), {100, 0});
  FilterOptions o;
  o.recovery_global_after_m = 30;
  auto f = MakeFilter(drive.measured(), o);
  ASSERT_TRUE(f->InitializeAround(drive.truth(), Eigen::Vector3d(1, 1, 0.01).asDiagonal()).ok());
  for (int i = 0; i < 10; ++i) drive.Step(*f);
  drive.measured()->offset = -30;  // every frame unlikely: LOST after lost_after_updates
  const auto farthest = [&] {
    double d = 0;
    for (const Particle& p : f->particles()) d = std::max(d, std::hypot(p.x - drive.truth().x(), p.y - drive.truth().y()));
    return d;
  };
  int lost_steps = 0;
  for (int i = 0; i < 30; ++i) {
    drive.Step(*f);
    if (f->estimate().health != Health::kLost) continue;
    const double driven_lost = 2.0 * lost_steps++;  // 2 m per step since the update that went LOST
    if (driven_lost < o.recovery_global_after_m - 2) {
      // sd = 5 m + 0.3 per m lost: every injected pose within a few sd of the set.
      EXPECT_LT(farthest(), 6 * (o.recovery_local_sd_m + o.recovery_local_growth * driven_lost) + 10) << i;
      EXPECT_TRUE(f->estimate().recovering);
    }
  }
  EXPECT_GT(lost_steps, 20);
  EXPECT_GT(farthest(), 150.0) << "after recovery_global_after_m the poses come from the whole map";
}

TEST(FilterInternals, WeightedMedianIgnoresAFewFarParticles) {
  // 90 % of the mass at x ≈ 10 and a heavy outlier 500 m off: the mean moves 50 m, the median not.
  std::vector<Particle> ps;
  for (int i = 0; i < 9; ++i) ps.push_back({10.0 + 0.1 * i, -3.0 + 0.1 * i, 0, 0.1});
  ps.push_back({510, 497, 0, 0.1});
  const Eigen::Vector2d median = internal::WeightedMedianPosition(ps);
  EXPECT_NEAR(median.x(), 10.4, 1e-9);
  EXPECT_NEAR(median.y(), -2.6, 1e-9);
  EXPECT_GT(internal::ComputeMoments(ps).mean.x(), 55.0);
  // Weights count: one particle with 60 % of the mass is the median.
  const std::vector<Particle> heavy = {{0, 0, 0, 0.2}, {5, 7, 0, 0.6}, {9, 9, 0, 0.2}};
  EXPECT_EQ(internal::WeightedMedianPosition(heavy), Eigen::Vector2d(5, 7));
  EXPECT_EQ(internal::WeightedMedianPosition({}), Eigen::Vector2d::Zero());
}

TEST(FilterInternals, EssAndLowVarianceResampling) {
  std::vector<Particle> ps = {{0, 0, 0, 0.5}, {1, 0, 0, 0.25}, {2, 0, 0, 0.25}};
  EXPECT_NEAR(internal::EffectiveSampleSize(ps), 1.0 / (0.25 + 0.0625 + 0.0625), 1e-12);
  std::vector<Particle> uniform(100, Particle{0, 0, 0, 0.01});
  EXPECT_NEAR(internal::EffectiveSampleSize(uniform), 100.0, 1e-9);
  std::mt19937_64 rng(1);
  const auto out = internal::LowVarianceResample(ps, 4, rng);
  ASSERT_EQ(out.size(), 4u);
  int counts[3] = {0, 0, 0};
  for (const Particle& p : out) {
    ++counts[static_cast<int>(p.x)];
    EXPECT_EQ(p.weight, 0.25);
  }
  EXPECT_EQ(counts[0], 2);  // systematic resampling is exact for weights that are multiples of 1/M
  EXPECT_EQ(counts[1], 1);
  EXPECT_EQ(counts[2], 1);
  // Log-sum-exp survives likelihoods far beyond double range.
  std::vector<Particle> two = {{0, 0, 0, 0.5}, {0, 0, 0, 0.5}};
  internal::ReweightLogSumExp({-1000.0, -1000.0 - std::log(3.0)}, &two);
  EXPECT_NEAR(two[0].weight, 0.75, 1e-12);
  EXPECT_NEAR(internal::KldBound(2, 0.05, 2.33), 10.0 * std::pow(1 - 2.0 / 9 + std::sqrt(2.0 / 9) * 2.33, 3), 1e-9);
}

TEST(ParticleFilter, BadInputsGiveClearCodes) {
  auto m = std::make_shared<Measured>();
  for (int n : {0, -5, 10000000}) {
    FilterOptions o;
    o.particles = n;
    EXPECT_EQ(ParticleFilter::Create(o, std::make_unique<GaussianModel>(m), Ladder()).status().code(),
              absl::StatusCode::kInvalidArgument) << n;
  }
  FilterOptions bad;
  bad.resample_ess_fraction = 2;
  EXPECT_EQ(ValidateFilterOptions(bad).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(ParticleFilter::Create({}, nullptr, Ladder()).status().code(), absl::StatusCode::kInvalidArgument);
  auto f = MakeFilter(m);
  EXPECT_EQ(f->Predict(geo::Pose2(1, 0, 0)).code(), absl::StatusCode::kFailedPrecondition);
  Observation obs;
  EXPECT_EQ(f->Update(&obs).code(), absl::StatusCode::kFailedPrecondition);
  ASSERT_TRUE(f->InitializeGlobal().ok());
  EXPECT_EQ(f->Predict(geo::Pose2(std::nan(""), 0, 0)).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(f->Predict(geo::Pose2(0, INFINITY, 0)).code(), absl::StatusCode::kInvalidArgument);
  Eigen::Matrix3d not_psd = Eigen::Matrix3d::Identity();
  not_psd(0, 0) = -1;
  EXPECT_EQ(f->InitializeAround(geo::Pose2(), not_psd).code(), absl::StatusCode::kInvalidArgument);
  Eigen::Matrix3d asym = Eigen::Matrix3d::Identity();
  asym(0, 1) = 0.5;
  EXPECT_EQ(f->InitializeAround(geo::Pose2(), asym).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(f->InitializeAround(geo::Pose2(NAN, 0, 0), Eigen::Matrix3d::Identity()).code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(ParticleFilter, SameSeedSameParticles) {
  auto run = [](uint64_t seed) {
    Drive drive(Ladder(), {100, 0});
    FilterOptions o;
    o.seed = seed;
    auto f = MakeFilter(drive.measured(), o);
    EXPECT_TRUE(f->InitializeGlobal().ok());
    for (int i = 0; i < 10; ++i) drive.Step(*f);
    return f->particles();
  };
  const auto a = run(5), b = run(5), c = run(6);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].x, b[i].x);
    ASSERT_EQ(a[i].theta, b[i].theta);
    ASSERT_EQ(a[i].weight, b[i].weight);
  }
  EXPECT_NE(a[0].x, c[0].x);
}

// Records the evidence weights the filter gives each landmark observation.
class WeightRecorder : public ObservationModel {
 public:
  explicit WeightRecorder(std::shared_ptr<std::vector<std::vector<double>>> seen) : seen_(std::move(seen)) {}
  std::string name() const override { return "test-weights"; }
  bool uses_observations() const override { return true; }
  absl::Status LogWeights(const std::vector<Particle>& particles, const Observation& observation,
                          std::vector<double>* out) const override {
    std::vector<double> w;
    for (const LandmarkObservation& l : observation.landmarks) w.push_back(l.evidence_weight);
    EXPECT_TRUE(observation.weighted_by_object);
    seen_->push_back(std::move(w));
    out->assign(particles.size(), 0.0);
    return absl::OkStatus();
  }

 private:
  std::shared_ptr<std::vector<std::vector<double>>> seen_;
};

// A static object in view for many frames counts N(n) = n / (1 + (n − 1)ρ) frames' worth in all: its
// first frame weighs 1, the later ones what a persistent error leaves them; two queries landing on
// one object share its frames; an object not seen for innovation_memory_m is new again.
TEST(ParticleFilter, EvidenceCountsOncePerObject) {
  auto seen = std::make_shared<std::vector<std::vector<double>>>();
  FilterOptions o;
  o.particles = 50;
  o.object_evidence = true;
  o.object_correlation = 0.8;
  o.innovation_memory_m = 30;
  auto f = ParticleFilter::Create(o, std::make_unique<WeightRecorder>(seen), Ladder());
  ASSERT_TRUE(f.ok()) << f.status();
  ASSERT_TRUE((*f)->InitializeAround(geo::Pose2(0, 0, 0), 0.01 * Eigen::Matrix3d::Identity()).ok());
  // The car drives 1 m per frame along x; the object stands at x = 25, 3 m left; a second query
  // matches the same point; a third detection is a different object that appears at frame 5.
  const auto frame = [](int t) {
    Observation obs;
    const Eigen::Vector2f object(25.0f - t, 3.0f);
    obs.detections = {{0.5f, object, true}, {0.4f, object + Eigen::Vector2f(0.3f, 0.0f), true},
                      {0.5f, Eigen::Vector2f(40.0f - t, -4.0f), t >= 5}};
    for (int d = 0; d < 3; ++d) {
      LandmarkObservation l;
      l.matched = obs.detections[d].found;
      l.matched_point = obs.detections[d].point;
      l.similarity = obs.detections[d].similarity;
      l.detection = d;
      obs.landmarks.push_back(l);
    }
    return obs;
  };
  double total = 0;
  for (int t = 1; t <= 20; ++t) {
    ASSERT_TRUE((*f)->Predict(geo::Pose2(1, 0, 0)).ok());
    const Observation obs = frame(t);
    ASSERT_TRUE((*f)->Update(&obs).ok());
    const std::vector<double>& w = seen->back();
    ASSERT_EQ(w.size(), 3u);
    EXPECT_DOUBLE_EQ(w[0], w[1]) << "one object, one count per frame (frame " << t << ")";
    total += w[0];
    if (t == 5) {
      EXPECT_DOUBLE_EQ(w[2], 1.0) << "a new object's first frame counts whole";
    }
  }
  EXPECT_DOUBLE_EQ(seen->front()[0], 1.0);
  EXPECT_NEAR(total, 20.0 / (1.0 + 19.0 * 0.8), 1e-9);
  EXPECT_LT(total, 1.0 / 0.8);

  // Driven past and out of memory (30 m without it): seen again, it is new.
  for (int t = 0; t < 40; ++t) ASSERT_TRUE((*f)->Predict(geo::Pose2(1, 0, 0)).ok());
  Observation again;
  again.detections = {{0.5f, Eigen::Vector2f(-35.0f, 3.0f), true}};
  LandmarkObservation l;
  l.matched = true, l.matched_point = again.detections[0].point, l.similarity = 0.5f, l.detection = 0;
  again.landmarks.push_back(l);
  ASSERT_TRUE((*f)->Update(&again).ok());
  EXPECT_DOUBLE_EQ(seen->back()[0], 1.0);

  o.object_correlation = 1.5;
  EXPECT_EQ(ParticleFilter::Create(o, std::make_unique<WeightRecorder>(seen), Ladder()).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(ParticleFilter, TimingPredictUpdate10k) {
  Drive drive(Ladder(), {100, 0});
  FilterOptions o;
  o.particles = 10000;
  auto f = MakeFilter(drive.measured(), o);
  ASSERT_TRUE(f->InitializeGlobal().ok());
  Observation obs;
  const int reps = 50;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < reps; ++i) {
    ASSERT_TRUE(f->Predict(geo::Pose2(1, 0, 0.01)).ok());
    ASSERT_TRUE(f->Update(&obs).ok());
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / reps;
  std::printf("10k particles: Predict+Update %.3f ms (Gaussian test model)\n", ms);
  EXPECT_EQ(f->estimate().updates, static_cast<uint64_t>(reps));
}

}  // namespace
}  // namespace altpilot::localization

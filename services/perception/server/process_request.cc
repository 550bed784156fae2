#include "services/perception/server/process_request.h"

#include <chrono>

#include "absl/strings/str_cat.h"
#include "services/perception/server/serialization.h"

namespace altpilot::perception::server {

absl::Status ProcessRequest(const Perception& perception, const text::TextEncoder& text_encoder,
                            const v1::ProcessRequest& req, v1::PerceptionResult* resp) {
  if (req.landmarks_size() > kMaxLandmarkQueries) {
    return absl::InvalidArgumentError(
        absl::StrCat(req.landmarks_size(), " landmark queries; at most ", kMaxLandmarkQueries, " per frame"));
  }
  if (req.ground_samples() > kMaxGroundSamples) {
    return absl::InvalidArgumentError(absl::StrCat("ground_samples ", req.ground_samples(), " is more than the ",
                                                   kMaxGroundSamples, " allowed per class"));
  }
  auto input = FromProto(req.frame(), perception.options().max_points);
  if (!input.ok()) return input.status();
  auto out = perception.Process(*input);
  if (!out.ok()) return out.status();

  *resp->mutable_esdf() = ToProto(out->esdf, kEsdfQuantumM);
  if (req.include_road_mask()) *resp->mutable_road_mask() = ToProto(out->road_mask);
  if (req.include_point_labels()) {
    for (PointLabel l : out->labels) resp->add_point_labels(static_cast<uint32_t>(l));
  }
  resp->set_road_points(out->road_points);
  if (req.ground_samples() > 0) {
    const GroundSamples g = SampleGroundPoints(input->scan, out->labels, static_cast<int>(req.ground_samples()));
    for (const auto& p : g.road) {
      resp->add_road_samples_xy(p.x());
      resp->add_road_samples_xy(p.y());
    }
    for (const auto& p : g.offroad) {
      resp->add_offroad_samples_xy(p.x());
      resp->add_offroad_samples_xy(p.y());
    }
  }
  if (req.obstacle_range_m() != 0) {
    if (!(req.obstacle_range_m() > 0 && req.obstacle_range_m() <= kMaxObstacleRangeM)) {
      return absl::InvalidArgumentError(
          absl::StrCat("obstacle_range_m ", req.obstacle_range_m(), " must be in (0, ", kMaxObstacleRangeM, "] (0 = none)"));
    }
    const auto& seg = perception.options().segmentation;
    for (const Eigen::Vector2f& p :
         SampleObstaclePoints(input->scan, out->labels, seg.star_origin_x_m, seg.star_origin_y_m,
                              req.obstacle_range_m(), seg.overhang_clearance_m, kObstacleCellM)) {
      resp->add_obstacle_samples_xy(p.x());
      resp->add_obstacle_samples_xy(p.y());
    }
  }
  resp->set_feature_points(static_cast<uint32_t>(out->feature_points.size()));

  double matching_ms = 0;
  if (req.landmarks_size() > 0) {
    const int dim = perception.feature_dimension();
    if (dim == 0) return absl::FailedPreconditionError("perception has no image encoder: landmarks cannot be matched");
    Eigen::MatrixXf queries(dim, req.landmarks_size());
    for (int k = 0; k < req.landmarks_size(); ++k) {
      const auto& q = req.landmarks(k);
      if (q.feature_size() > 0) {
        if (q.feature_size() != dim) {
          return absl::InvalidArgumentError(absl::StrCat("landmark '", q.id(), "': feature dimension ",
                                                         q.feature_size(), " does not match the encoder's ", dim));
        }
        for (int d = 0; d < dim; ++d) queries(d, k) = q.feature(d);
        if (!queries.col(k).allFinite()) {
          return absl::InvalidArgumentError(absl::StrCat("landmark '", q.id(), "': feature has NaN/Inf"));
        }
      } else if (!q.tag().empty()) {
        auto f = text_encoder.Encode(q.tag());
        if (!f.ok()) return f.status();
        if (f->size() != dim) {
          return absl::FailedPreconditionError(
              absl::StrCat("the text encoder's dimension ", f->size(), " differs from the image encoder's ", dim));
        }
        queries.col(k) = *f;
      } else {
        return absl::InvalidArgumentError(absl::StrCat("landmark query ", k, " has neither a feature nor a tag"));
      }
    }
    const auto t0 = std::chrono::steady_clock::now();
    auto matches = perception.Match(*input, *out, queries);
    if (!matches.ok()) return matches.status();
    matching_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    for (const auto& m : *matches) {
      auto* pm = resp->add_matches();
      pm->set_id(req.landmarks(m.landmark).id());
      pm->set_similarity(m.similarity);
      pm->set_cosine(m.cosine);
      pm->set_found(m.point >= 0);
      pm->mutable_position()->set_x(m.position.x());
      pm->mutable_position()->set_y(m.position.y());
      pm->mutable_position()->set_z(m.position.z());
    }
  }
  auto* t = resp->mutable_timing();
  t->set_segmentation_ms(out->times.segmentation_ms);
  t->set_bev_ms(out->times.bev_ms);
  t->set_esdf_ms(out->times.esdf_ms);
  t->set_features_ms(out->times.features_ms);
  t->set_matching_ms(matching_ms);
  return absl::OkStatus();
}

}  // namespace altpilot::perception::server

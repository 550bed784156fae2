#include "services/map/client/evidence_codec.h"

#include <google/protobuf/util/time_util.h>

namespace altpilot::map::client {

v1::EvidenceBatch EvidenceToProto(const EvidenceBatch& b) {
  v1::EvidenceBatch out;
  out.set_vehicle_id(b.vehicle_id);
  out.set_drive_id(b.drive_id);
  out.set_sequence(b.sequence);
  if (b.time_ms != 0) *out.mutable_time() = google::protobuf::util::TimeUtil::MillisecondsToTimestamp(b.time_ms);
  for (const LandmarkPass& p : b.passes) {
    auto* o = out.add_passes();
    o->set_landmark_id(p.landmark_id);
    o->set_tag(p.tag);
    o->set_expected_frames(static_cast<uint32_t>(p.expected_frames));
    o->set_detection_probability(p.detection_probability);
    o->set_matched_frames(static_cast<uint32_t>(p.matched_frames));
    o->set_offset_east_m(p.offset_east_m);
    o->set_offset_north_m(p.offset_north_m);
    o->set_closest_range_m(p.closest_range_m);
  }
  for (const UnexplainedDetection& d : b.detections) {
    auto* o = out.add_detections();
    o->mutable_position()->set_lat(d.position.lat);
    o->mutable_position()->set_lon(d.position.lon);
    o->set_tag(d.tag);
    o->set_similarity(static_cast<float>(d.similarity));
    o->set_frames(static_cast<uint32_t>(d.frames));
  }
  return out;
}

EvidenceBatch EvidenceFromProto(const v1::EvidenceBatch& b) {
  EvidenceBatch out;
  out.vehicle_id = b.vehicle_id();
  out.drive_id = b.drive_id();
  out.sequence = b.sequence();
  if (b.has_time()) out.time_ms = google::protobuf::util::TimeUtil::TimestampToMilliseconds(b.time());
  out.passes.reserve(static_cast<size_t>(b.passes_size()));
  for (const auto& p : b.passes()) {
    LandmarkPass o;
    o.landmark_id = p.landmark_id();
    o.tag = p.tag();
    // uint32 counts past INT_MAX become negative and fail validation.
    o.expected_frames = static_cast<int>(p.expected_frames());
    o.detection_probability = p.detection_probability();
    o.matched_frames = static_cast<int>(p.matched_frames());
    o.offset_east_m = p.offset_east_m();
    o.offset_north_m = p.offset_north_m();
    o.closest_range_m = p.closest_range_m();
    out.passes.push_back(std::move(o));
  }
  out.detections.reserve(static_cast<size_t>(b.detections_size()));
  for (const auto& d : b.detections()) {
    UnexplainedDetection o;
    o.position = {d.position().lat(), d.position().lon()};
    o.tag = d.tag();
    o.similarity = d.similarity();
    o.frames = static_cast<int>(d.frames());
    out.detections.push_back(std::move(o));
  }
  return out;
}

}  // namespace altpilot::map::client

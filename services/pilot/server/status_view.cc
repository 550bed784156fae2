#include "services/pilot/server/status_view.h"

#include <algorithm>

namespace altpilot::pilot::server {
namespace {

bool SameRoute(const google::protobuf::RepeatedPtrField<v1::Point2>& a,
               const google::protobuf::RepeatedPtrField<v1::Point2>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](const v1::Point2& p, const v1::Point2& q) {
           return p.x() == q.x() && p.y() == q.y();
         });
}

}  // namespace

void StatusView::Apply(v1::MissionStatus* status) {
  v1::MissionStatus& out = *status;
  if (request_.omit_landmark_queries()) out.mutable_estimate()->clear_landmark_queries();
  const int n = out.estimate().particles_size();
  const int keep = static_cast<int>(request_.max_particles());
  if (keep > 0 && n > keep) {
    // Evenly spaced through the subsample (it is a resampled set: every part of it is as likely).
    auto* particles = out.mutable_estimate()->mutable_particles();
    for (int i = 0; i < keep; ++i) particles->SwapElements(i, static_cast<int>(static_cast<int64_t>(i) * n / keep));
    particles->DeleteSubrange(keep, n - keep);
  }
  if (request_.route_on_change()) {
    if (sent_any_ && out.mission_id() == sent_mission_ && SameRoute(out.route(), sent_route_)) {
      out.clear_route();
      out.set_route_unchanged(true);
    } else {
      sent_route_ = out.route();
      sent_mission_ = out.mission_id();
    }
  }
  sent_any_ = true;
}

}  // namespace altpilot::pilot::server

#ifndef ALTPILOT_SERVICES_PILOT_SERVER_STATUS_VIEW_H_
#define ALTPILOT_SERVICES_PILOT_SERVER_STATUS_VIEW_H_

#include <string>

#include "altpilot/v1/pilot.pb.h"

// One Watch stream's view of the pilot's statuses (WatchMissionRequest): the particles thinned,
// the landmark queries left out, the route only when it changes. Stateful (what this stream sent
// last); one per stream.
namespace altpilot::pilot::server {

class StatusView {
 public:
  explicit StatusView(const v1::WatchMissionRequest& request) : request_(request) {}

  // Makes `status`, about to be sent, what this stream's watcher asked for.
  void Apply(v1::MissionStatus* status);

 private:
  const v1::WatchMissionRequest request_;
  bool sent_any_ = false;
  std::string sent_mission_;
  google::protobuf::RepeatedPtrField<v1::Point2> sent_route_;
};

}  // namespace altpilot::pilot::server

#endif  // ALTPILOT_SERVICES_PILOT_SERVER_STATUS_VIEW_H_

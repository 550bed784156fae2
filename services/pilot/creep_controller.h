#ifndef ALTPILOT_SERVICES_PILOT_CREEP_CONTROLLER_H_
#define ALTPILOT_SERVICES_PILOT_CREEP_CONTROLLER_H_

#include "services/perception/perception_types.h"
#include "services/planner/planner_types.h"

namespace altpilot::pilot {

struct CreepOptions {
  double speed_m_s = 2.0;
  double lookahead_m = 6.0;  // the road center is sought on the grid row this far ahead
  double wheelbase_m = 2.7;
  double max_steer_rad = 0.5;
  double speed_gain = 0.5;   // throttle (or brake) per m/s of speed error
};

// Moves the car slowly along the road it is on, from perception alone (no map, no pose): steers
// by pure pursuit at the grid cell of greatest ESDF (the road's middle, farthest from its edges)
// on the row `lookahead_m` ahead, nearest the car's axis on ties. Used while localizing, when the
// car does not know where it is. No road in the row (or no grid): a stop.
planner::Command CreepCommand(const perception::Grid* esdf, double speed_m_s, const CreepOptions& options);

}  // namespace altpilot::pilot

#endif  // ALTPILOT_SERVICES_PILOT_CREEP_CONTROLLER_H_

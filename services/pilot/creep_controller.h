#ifndef ALTPILOT_SERVICES_PILOT_CREEP_CONTROLLER_H_
#define ALTPILOT_SERVICES_PILOT_CREEP_CONTROLLER_H_

#include "services/perception/perception_types.h"
#include "services/planner/free_arcs.h"
#include "services/planner/planner_types.h"

namespace altpilot::pilot {

struct CreepOptions {
  double speed_m_s = 2.0;
  double lookahead_m = 6.0;  // the road center is sought on the grid row this far ahead
  double wheelbase_m = 2.7;
  double max_steer_rad = 0.5;
  double speed_gain = 0.5;   // throttle (or brake) per m/s of speed error
  // The road middle ahead must be at least this far from the road's edge (m); else the road ends
  // ahead (a T-junction, a bend, a dead end) and a fan of rays looks for where it goes on.
  double clearance_m = 1.0;
  // ... nor on the row this far ahead (m): the road ends there, and the fan turns the car while
  // it still has the room to (a 5 m turning radius needs it).
  double end_lookahead_m = 9.5;
  double fan_half_angle_rad = 1.57;  // rays from straight ahead to this far left and right
  double fan_step_rad = 0.13;
  double fan_range_m = 12.0;         // a ray free this far (or free up to the grid's edge) is open
  double min_free_m = 4.5;           // with no open ray, the longest is taken if at least this long
  // The car drives along the free arc nearest the aim (its max curvature from the steering above),
  // braked at decel_m_s2 to stop stop_short_m before what blocks it.
  planner::ArcOptions arcs;
  double decel_m_s2 = 1.0;
  double stop_short_m = 0.5;
};

// Moves the car slowly along the road it is on, from perception alone (no map, no pose): aims at
// the grid cell of greatest ESDF (the road's middle, farthest from its edges)
// on the row `lookahead_m` ahead, nearest the car's axis on ties. Where the road ends ahead (no
// cell of that row, or of the row end_lookahead_m ahead, is clearance_m inside the road), it turns to where the road goes on: the open
// ray (free of the road's edges for fan_range_m, or up to the grid's edge) nearest straight
// ahead, slowing in the turn — the way out of a T-junction or round a sharp bend. Used while
// localizing, when the car does not know where it is (a turn also tells the filter a lot). The aim
// is reached along the free arc nearest it (planner/free_arcs.h): the body's footprint swept
// through the ESDF, so a parked car or a pole at the road's edge is passed, not hit. No way on (a
// dead end, every arc blocked) or no grid: a stop.
planner::Command CreepCommand(const perception::Grid* esdf, double speed_m_s, const CreepOptions& options);

}  // namespace altpilot::pilot

#endif  // ALTPILOT_SERVICES_PILOT_CREEP_CONTROLLER_H_

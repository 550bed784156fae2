# Configuration of `altpilot serve pilot --config deploy/config/pilot.yaml`.
server:
  address: 127.0.0.1:50057          # gRPC; port 0 = pick a free port (printed as "pilot: HOST:PORT")
  metrics_address: 127.0.0.1:9157   # Prometheus /metrics; "" disables
# The services the tick loop drives (host:port each; on the car or across the network).
sim: 127.0.0.1:50056                # the vehicle: the simulator (or a bridge speaking SimService.Step)
perception: 127.0.0.1:50052
localization: 127.0.0.1:50053
planner: 127.0.0.1:50054
# The landmark audit (docs/landmark_audit.md): with a map service address, every mission gathers
# evidence about the map's landmarks while localized and sends it there; batches wait in
# spool_dir while the edge is unreachable (and across restarts). "" = no audit; in `altpilot up`,
# "auto" = the stack's own map service.
audit:
  map: ""
  spool_dir: altpilot-evidence
  vehicle_id: car-1
stage_deadline_ms: 2000             # perception, localization, planner, per call; a miss = controlled stop
vehicle_deadline_ms: 10000          # the vehicle's Step
# Every mission's defaults (services/pilot/mission_machine.h; a mission's options override
# arrival_radius_m, creep_speed_m_s and max_sim_s).
mission:
  arrival_radius_m: 0.5             # ARRIVED: standing with the estimate this close to the goal on the road ...
  arrival_offset_m: 3.0             # ... or standing at the route's end with the estimate this close
  max_drive_variance_m2: 50         # not LOCALIZED but spread below this: follow the route, slower
  uncertain_speed_m_s: 4.0          # the speed cap while doing so
  replan_retry_m: 20                # a re-plan with no legal route from the estimate: retry after this much driving
  max_localizing_m: 400             # FAILED when (re)localizing has not succeeded within this much driving
  max_outage_s: 60                  # FAILED after this long stopped without a service's answer (it resumes before)
  max_blocked_s: 30                 # standing this long with no feasible trajectory: drop the route, relocalize
  end_on_collision: false           # a collision (the vehicle's collision sensor) fails the mission (false: counted in the status)

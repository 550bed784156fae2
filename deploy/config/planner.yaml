# Configuration of `altpilot serve planner --config deploy/config/planner.yaml`.
# Every key can be overridden on the command line: --set cruise_speed_m_s=6
server:
  address: 127.0.0.1:50054          # gRPC; port 0 = pick a free port (printed as "planner: HOST:PORT")
  metrics_address: 127.0.0.1:9154   # Prometheus /metrics; "" disables
  max_message_bytes: 67108864       # larger requests (an ESDF grid is the big one) get RESOURCE_EXHAUSTED
  workers: 2                        # routes plan in parallel (one route's ticks are serialized)
map_service: 127.0.0.1:50051        # where the map comes from (PlanRoute asks for the current one)
map_path: ""                        # a local copy of the map file instead of the path the map service reports
max_routes: 256                     # routes held for Plan; when full the least recently used idle one is dropped
idle_timeout_s: 300                 # a route unused this long counts as idle
cruise_speed_m_s: 8.0               # desired speed on straight road, (0, vehicle.max_speed_m_s]
lookahead_m: 15.0                   # length of PlanResponse.waypoints (one point per meter)
# The car (the simulator's defaults); the Frenet planner and the controller share them. The speed
# controller's output spans [-max_brake_m_s2, max_accel_m_s2].
vehicle:
  wheelbase_m: 2.7
  max_steer_rad: 0.6                # front wheel angle
  max_accel_m_s2: 2.5               # at throttle = 1
  max_brake_m_s2: 6.0               # at brake = 1
  max_speed_m_s: 15.0
  width_m: 1.8                      # body width, for the clearance checks on the ESDF
route:
  max_goal_snap_m: 30.0             # a goal farther than this from any road is INVALID_ARGUMENT
  max_start_snap_m: 30.0            # same for the start pose
  uturn_at_dead_ends: false         # the local planner drives forward only: no route needs a U-turn
frenet:
  clearance_margin_m: 0.3           # every body disc needs ESDF >= width/2 + this
  comfort_accel_m_s2: 1.2           # end speeds are limited to what this reaches in a horizon
  comfort_decel_m_s2: 1.5           # braking for curves and the route end
  comfort_lateral_accel_m_s2: 2.0   # curve speed sqrt(a / |curvature|)
  max_lateral_accel_m_s2: 4.0       # candidates above it are rejected
tracking:
  stanley_gain: 1.5                 # k (1/s) of the Stanley steering law
  speed_kp: 0.8                     # speed PID on the acceleration demand (m/s² per m/s)
  speed_ki: 0.3
  speed_kd: 0.0

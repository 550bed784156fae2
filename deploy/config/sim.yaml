# Configuration of `altpilot serve sim --config deploy/config/sim.yaml`. Scenario knobs (map, start,
# seed, world, corruption, odometry drift) come with each Reset request (proto/altpilot/v1/sim.proto).
server:
  address: 127.0.0.1:50056          # gRPC; port 0 = pick a free port (printed as "sim: HOST:PORT")
  metrics_address: 127.0.0.1:9156   # Prometheus /metrics; "" disables
  max_message_bytes: 67108864       # a SensorFrame is ~1 MB (LiDAR 690 KB + camera features 295 KB)

# Scenario knobs travel with each Reset request, not in this file. For reference, their defaults
# (docs/simulator.md; an unset optional field keeps the default, bad values get INVALID_ARGUMENT
# naming the field):
#
# ResetRequest.world (WorldSettings) — the world is not the map:
#   uniform_curbs: false          # true = one curb_height_m (0.15 m) on every road, the old world
#   curb_height_min_m: 0.0        # per-way curb height ~ U(min, max), 0 <= min <= max <= 2 m
#   curb_height_max_m: 0.20
#   no_curb_share: 0.15           # ways with no curb at all, [0, 1]
#   driveway_spacing_m: 40        # mean spacing of 4 m driveway gaps; 0 = none
#   parked_car_share: 0.25        # share of the 6.5 m curb slots of roads >= 6 m wide with a car, [0, 1]
#   pole_density_per_km: 10       # distractor poles per km of road, [0, 1000]
#   tree_density_per_km: 10       # distractor trees per km of road, [0, 1000]
#
# ResetRequest.corruption (CorruptionSettings) — the map the car is given:
#   oracle_map: false             # true = the map is the world at 0 % (and no distractors, uniform curbs)
#   map_coverage: 0.5             # share of the world's landmark-kind objects in the map, [0, 1]
#   click_noise_sigma_m: 3        # landmark click noise; landmark_noise_sigma_m adds to it
#   trace_offset_m: 2             # max offset of the given centerlines (smooth field), [0, 100] m
#   trace_correlation_m: 100      # its correlation length, [10, 100000] m (0 = default)
#   width_error_pct: 25           # given width = true × (1 + U(−e, e)/100), [0, 90]
#   scale_pct: 0                  # road network scaled about the map center; moves the truth
#   scale_landmarks: false        # true = landmarks scaled with the roads (old global variant)
#   warp_m: 0                     # smooth displacement field of the roads, amplitude m; moves the truth
#   warp_correlation_m: 150       # its correlation length, [10, 100000] m (0 = default)
#
# ResetRequest.odometry (OdometrySettings), then odometry_drift_scale (× every term):
#   yaw_scale_sigma: 0.055        # per-run yaw gain error (turn × (1 + g))
#   yaw_noise_rad_per_sqrt_rad: 0.03
#   slip_per_m_s: 0.002           # distance short by this × speed
#   lateral_slip_s: 0.1           # sideways slip: this × speed × turn (m)
#   speed_bias_sigma: 0.02        # per-run speed reading bias
#   speed_noise_m_s: 0.1
#   failure_rate_per_km: 2        # short odometry failures (1–2 s at 20 % of the translation)

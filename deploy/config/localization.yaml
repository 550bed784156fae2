# Configuration of `altpilot serve localization --config deploy/config/localization.yaml`.
server:
  address: 127.0.0.1:50053          # gRPC; port 0 = pick a free port (printed as "localization: HOST:PORT")
  metrics_address: 127.0.0.1:9153   # Prometheus /metrics; "" disables
  max_message_bytes: 67108864
  workers: 2                        # updates run in parallel (one session's updates are serialized)
map_service: 127.0.0.1:50051        # where the map and the landmarks (and their change stream) come from
map_path: ""                        # a local copy of the map file instead of the path the map service reports
landmarks_cache: ""                 # a file the mirrored landmarks are kept in (a car that starts without its edge has them)
max_sessions: 64                    # one per vehicle; idle sessions are closed when room is needed
idle_timeout_s: 600
# Session defaults (each Initialize may override them in its SessionConfig):
method: altpilot                    # altpilot | altpilot-l | maplite | deadreck (ablations: altpilot-noscale | altpilot-noneg | altpilot-plain)
particles: 2000                     # N while tracking (a global start: filter.global_particles_per_m)
observation:                        # thresholds on perception's match score (docs/localization.md)
  agreement_min_similarity: 0.35    # a detection counts (innovation test, miss penalty); 0.7 for near-oracle features
  miss_penalty: 0.07                # w per expected landmark not detected within 25 m; 0.1 for near-oracle features
  maplite_effective_points: 8       # MapLite's scan counted as this many independent points (0: untempered)
  # ALT-Pilot's model beyond Algorithm 1 (services/localization/observation_model.h):
  mixture_landmarks: true           # landmark term = match/clutter mixture (false: Algorithm 1's Σ c·d)
  match_max_probability: 0.5        # π(c) = max·σ(slope·(c − center)): P(the match is the landmark | cosine c)
  match_logit_center: 0.36
  match_logit_slope: 35
  landmark_sigma_m: 3.0             # landmark position error (map click + detection), plus ...
  landmark_sigma_per_m: 0.05        # ... this much per meter of range
  evidence_length_m: 2              # a frame counts in full only after this far since the last (m; 0: always)
  esdf_clamp_m: 0                   # bound of each road point's ESDF value in the yaw term (m; 0: unbounded)
  esdf_road_cap_m: 3.5              # bound of its positive side: deeper inside the road says no more (m; 0: none)
  esdf_likelihood: false            # the yaw term as a calibrated likelihood ratio per road point (false: Algorithm 1's λ·Σ E)
  esdf_outlier: 0.05                # ... the share of road points it treats as outliers: bounds what one point costs
  esdf_effective_points: 4          # ... a frame's v road points counted as this many independent ones
  scale_free_visibility: true       # which landmarks a particle has in view, judged at map scale (false: scaled)
  shared_sensor_scale: false        # landmarks placed with the set's mean odometry scale (false: each particle's own)
  road_edge_weight: 0               # weight of the two-sided road term (LiDAR road / not-road points vs the OSM surface; 0: off)
  road_edge_tolerance_m: 2.5        # ... a point this far on the wrong side of the given road's edge costs nothing (trace offset, width)
filter:                             # services/localization/particle_filter.h
  global_particles_per_m: 20        # a global start: this many particles per meter of road (both directions) ...
  global_particles: 200000          # ... at most this many
  adaptive_global_count: true       # until a pose is confirmed, resampling keeps as many as the set's spread asks (KLD bound)
  confirm_tight_m: 50               # a hypothesis tight over this far of driving is confirmed without a landmark (0: landmarks only)
  confirm_mode_mass: 0.99           # ... when it holds at least this share of the posterior
  motion_scale_sd: 0.1              # prior sd of each particle's odometry-to-map scale ([0, 0.3]; covers ±30 %)
  motion_scale_walk_sd: 0.005       # its random walk per √m driven
  scale_after_confirmation: true    # after a global start the scale enters the state when a pose is confirmed (false: from the start)
  sequential_innovation: true       # LOST by a sequential test over distinct objects (false: frames in a row)
  innovation_precision: 0.05        # P(a confident detection is explained | right pose); 0.9 near-oracle
  innovation_chance: 0.005          # P(... explained | wrong pose); 0.05 near-oracle
  lost_log_odds: 4.6                # LOST when the log-odds of "wrong" reach this
  innovation_memory_m: 30           # an object counts once while seen within this much driving
  object_evidence: false            # landmark evidence weighted per object seen, not per frame
  object_correlation: 0.93          # ... the persistent share of a match's error variance (n frames count n/(1+(n-1)ρ))
  recovery_global_after_m: 30       # while LOST, re-spread around the set for this far, then inject globally
  recovery_local_sd_m: 5            # sd of the re-spread (m) ...
  recovery_local_growth: 0.3        # ... growing by this per meter driven while LOST
odometry_check_ratio: 0.5           # odometry below this share of the wheels' distance is a failure: the wheels' is used (0: off)
max_landmark_queries: 64            # one per distinct landmark tag; perception matches each once per frame
text_encoder:
  dimension: 512                    # a landmark feature given to a session must have this dimension
# The landmark audit (docs/landmark_audit.md), for sessions that ask for it
# (SessionConfig.audit_landmarks; the pilot does when it has an evidence spool).
audit:
  match_min_similarity: 0.35        # a detection of a landmark's tag explains it from this score ...
  gate_m: 6.0                       # ... within this (+ 5 % of the range) of its map position
  detection_min_similarity: 0.40    # an unexplained detection counts from this score
  expected_range_m: 25.0            # a landmark in the camera's view this close is expected
  frame_detection_probability: 0.5  # a frame's detection chance at the camera (0 at expected_range_m)
  max_position_variance_m2: 9.0     # evidence only while LOCALIZED with the spread below this
  vocabulary: [bench, street lamp, stop sign, traffic signals, bus stop, fountain, mailbox, fire hydrant,
               trash can, atm, information board, bicycle parking, telephone booth]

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
particles: 2000                     # N while tracking; a global start uses 40000 for its first update
observation:                        # thresholds on perception's match score (docs/localization.md)
  agreement_min_similarity: 0.35    # a detection counts (innovation test, miss penalty); 0.7 for near-oracle features
  miss_penalty: 0.07                # w per expected landmark not detected within 25 m; 0.1 for near-oracle features
  maplite_effective_points: 8       # MapLite's scan counted as this many independent points (0: untempered)
max_landmark_queries: 64            # one per distinct landmark tag; perception matches each once per frame
text_encoder:
  dimension: 512                    # a landmark feature given to a session must have this dimension

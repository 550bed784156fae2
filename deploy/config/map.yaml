# Configuration of `altpilot serve map --config deploy/config/map.yaml`.
# Every key can be overridden on the command line: --set map.osm=town.osm
server:
  address: 127.0.0.1:50051          # gRPC; port 0 = pick a free port (printed as "map: HOST:PORT")
  metrics_address: 127.0.0.1:9151   # Prometheus /metrics; "" disables
  max_message_bytes: 67108864       # larger requests get RESOURCE_EXHAUSTED
  workers: 2                        # threads for map loads and durable landmark writes
map:
  osm: ""                           # OSM file loaded at start (.osm, .osm.gz, .osm.bz2, .osm.pbf); "" = none
  import_landmarks: true            # upsert the file's tagged nodes into the landmark store (idempotent)
  sample_spacing_m: 1.0             # spacing of centerline samples for ClosestRoadPoints
  max_extent_km: 300                # a file whose drivable roads span more (corner to corner) is refused
  max_segment_km: 30                # ... as is one with two consecutive way nodes farther apart
  lane_width_m: 3.25                # width = lanes × this when a way has lanes but no width
  extra_highways: []                # highway types to drive on besides the defaults, e.g. [track]
landmarks:
  # A SQLite file (WAL, synchronous=FULL), ":memory:" (throwaway), or a PostgreSQL URI in libpq
  # syntax, e.g. postgresql://altpilot:PASSWORD@db.local:5432/landmarks?sslmode=require (also
  # postgres://), so several map services can share one store. The schema is created and migrated
  # on start; the user needs CREATE on the database's schema the first time.
  store: altpilot-landmarks.db
audit:
  # The landmark audit (docs/landmark_audit.md): cars report evidence, the service lists findings;
  # an operator accepts or rejects them. With auto_apply the service accepts ("policy") every
  # finding at auto_apply_confidence or above as evidence arrives. Off: nothing changes the
  # landmarks without an operator.
  auto_apply: false
  auto_apply_confidence: 0.95       # [0.5, 1]
text_encoder:
  kind: wordnet                     # wordnet (lexical semantics) or hashing (exact words only)
  dimension: 512

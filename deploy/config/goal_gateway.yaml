# Configuration of `altpilot serve goal_gateway --config deploy/config/goal_gateway.yaml`.
server:
  address: 127.0.0.1:50055          # gRPC GoalService; port 0 = pick a free port
  metrics_address: 127.0.0.1:9155   # Prometheus /metrics; "" disables
  workers: 4                        # threads answering (calls block on the map service, a pilot, an LLM)
rest:
  address: 127.0.0.1:8080           # REST/JSON for apps and the dashboard ("" disables); printed as "rest: http://…/v1/"
  max_body_bytes: 65536             # larger bodies: 413
  threads: 256                      # connections served at once (a thread each, started on demand)
  max_streams: 64                   # open event streams (dashboards watching a vehicle) in all ...
  max_streams_per_token: 4          # ... and per token; more: 429
  # dashboard_dir: clients/dashboard/dist   # default: the source tree's build of the dashboard
  # tls: {cert: edge.pem, key: edge.key}   # HTTPS (PEM); unset: plain HTTP (loopback, or behind a TLS proxy)
map_service: 127.0.0.1:50051        # landmarks by meaning and the road map
vehicles: ["car-1=127.0.0.1:50057"] # id=host:port of each vehicle's pilot service
default_vehicle: car-1              # when a request names none
auth:
  # tokens_file: deploy/config/tokens.example.yaml   # unset: a rider and an operator token are made
  #                                                 # for this run and printed ("token rider: …")
  rate_per_s: 20                    # per token, sustained; above it 429 / RESOURCE_EXHAUSTED
  burst: 40
goals:
  store: altpilot-goals.db          # SQLite; every submitted goal is durable before the reply
llm:
  url: ""                           # OpenAI-compatible base URL, e.g. http://127.0.0.1:8000/v1; "" = offline parser only
  model: gpt-4o-mini
  api_key_env: ALTPILOT_LLM_API_KEY # the key is read from this environment variable, never from the file
  deadline_ms: 4000                 # then the offline parser answers (the reply says so in "backend")
resolver:
  min_score: 0.2                    # below: "no landmark matches", with the closest candidates
  intent_min_score: 0.45            # a recognized need ("I have a fever": doctors office) takes another
                                    #   kind only at this score; else NOT_FOUND names the missing kind
  fallback_min_score: 0.3           # another word group of the request, tried when the description
                                    #   matches nothing ("pull over at the traffic lights")
  tie_margin: 0.02                  # scores this close compete on route distance from the rider
  ambiguity_margin: 0.05            # another kind of place this close: "ambiguous", the app asks the rider
  same_kind_similarity: 0.8         # ... unless the two tags mean the same (atm / cash machine 0.97)
  max_candidates: 5
  max_snap_m: 30                    # map points farther from a road are refused; landmarks farther are
                                    #   dropped off at the nearest road point (dropoff.walk_m)
  max_walk_m: 500                   # landmarks farther from any road are not goals: NOT_FOUND says so
  max_text_chars: 500
mission:                            # options of riders' missions (operators may send their own)
  method: altpilot
  global_start: true
  report_truth: true                # simulation only: truth in the status stream, for display
  max_sim_s: 600
deadline_ms: 5000                   # per call to the map service or a pilot

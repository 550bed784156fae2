# Configuration of `altpilot serve perception --config deploy/config/perception.yaml`.
server:
  address: 127.0.0.1:50052          # gRPC; port 0 = pick a free port (printed as "perception: HOST:PORT")
  metrics_address: 127.0.0.1:9152   # Prometheus /metrics; "" disables
  max_message_bytes: 67108864
  workers: 2                        # frames processed in parallel; 4 more may queue, then RESOURCE_EXHAUSTED
text_encoder:                       # must match the map service's, so tags and pixels share one space
  kind: wordnet
  dimension: 512
image_encoder:
  kind: feature_image               # the camera delivers vision-language features (the simulator's model)
matching:
  score: cosine                     # cosine (Algorithm 1: the best point's clamped cosine) or softmax (LSeg-style probability)
  temperature: 0.01                 # softmax temperature (CLIP's logit scale 100)
bev:                                # the road grid around the car, vehicle frame
  length_m: 30
  width_m: 15
  x_min_m: -10
  resolution_m: 0.1
max_points: 500000                  # larger scans are refused with INVALID_ARGUMENT

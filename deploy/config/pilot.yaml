# Configuration of `altpilot serve pilot --config deploy/config/pilot.yaml`.
server:
  address: 127.0.0.1:50057          # gRPC; port 0 = pick a free port (printed as "pilot: HOST:PORT")
  metrics_address: 127.0.0.1:9157   # Prometheus /metrics; "" disables
# The services the tick loop drives (host:port each; on the car or across the network).
sim: 127.0.0.1:50056                # the vehicle: the simulator (or a bridge speaking SimService.Step)
perception: 127.0.0.1:50052
localization: 127.0.0.1:50053
planner: 127.0.0.1:50054
stage_deadline_ms: 2000             # perception, localization, planner, per call; a miss = controlled stop
vehicle_deadline_ms: 10000          # the vehicle's Step

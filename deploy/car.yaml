# Everything on the car: `altpilot up --config deploy/car.yaml`. Loopback only, plaintext (nothing
# crosses a wire); the same binaries as the split deployment, other addresses.
services: [map, sim, perception, localization, planner, pilot, goal_gateway]
map:
  server: {address: 127.0.0.1:50051, metrics_address: 127.0.0.1:9151}
  landmarks: {store: /var/lib/altpilot/landmarks.db}
sim:
  server: {address: 127.0.0.1:50056, metrics_address: 127.0.0.1:9156}
perception:
  server: {address: 127.0.0.1:50052, metrics_address: 127.0.0.1:9152}
localization:
  server: {address: 127.0.0.1:50053, metrics_address: 127.0.0.1:9153}
planner:
  server: {address: 127.0.0.1:50054, metrics_address: 127.0.0.1:9154}
pilot:
  server: {address: 127.0.0.1:50057, metrics_address: 127.0.0.1:9157}
goal_gateway:
  server: {address: 127.0.0.1:50055, metrics_address: 127.0.0.1:9155}
  rest: {address: 127.0.0.1:8080}
  goals: {store: /var/lib/altpilot/goals.db}

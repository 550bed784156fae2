# `altpilot up --config deploy/config/altpilot.yaml`: every service in one process, each with the
# section it would read from its own file (deploy/config/<service>.yaml documents every key).
# The services reach each other at the addresses they actually bind, so ports may change freely.
services: [map, sim, perception, localization, planner, pilot, goal_gateway]   # run a subset for a split deployment
map:
  server: {address: 127.0.0.1:50051, metrics_address: 127.0.0.1:9151}
  landmarks: {store: altpilot-landmarks.db}
sim:
  server: {address: 127.0.0.1:50056, metrics_address: 127.0.0.1:9156}
perception:
  server: {address: 127.0.0.1:50052, metrics_address: 127.0.0.1:9152}
localization:
  server: {address: 127.0.0.1:50053, metrics_address: 127.0.0.1:9153}
  method: altpilot
planner:
  server: {address: 127.0.0.1:50054, metrics_address: 127.0.0.1:9154}
pilot:
  server: {address: 127.0.0.1:50057, metrics_address: 127.0.0.1:9157}
goal_gateway:
  server: {address: 127.0.0.1:50055, metrics_address: 127.0.0.1:9155}
  rest: {address: 127.0.0.1:8080}
  goals: {store: altpilot-goals.db}

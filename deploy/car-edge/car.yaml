# The car of a split deployment: perception, localization, planner, the pilot, and the vehicle
# (the simulator here). The map service is on the edge; localization and the planner keep the
# map file and the landmarks they have mirrored, so the car keeps driving when the edge is away
# and catches up from the change stream when it is back.
#   altpilot up --config deploy/car-edge/car.yaml
services: [sim, perception, localization, planner, pilot]
tls: {ca: deploy/car-edge/certs/ca.pem, cert: deploy/car-edge/certs/car.pem, key: deploy/car-edge/certs/car.key}
map:
  server: {address: 10.200.0.1:50051}   # on the edge: reached over mutual TLS
sim:
  server: {address: 127.0.0.1:50056, metrics_address: 127.0.0.1:9156}
perception:
  server: {address: 127.0.0.1:50052, metrics_address: 127.0.0.1:9152}
localization:
  server: {address: 127.0.0.1:50053, metrics_address: 127.0.0.1:9153}
  map_path: /var/lib/altpilot/map.osm   # the car's own copy of the map (the edge's path is not ours)
  landmarks_cache: /var/lib/altpilot/landmarks-cache.json   # survives a restart without the edge
planner:
  server: {address: 127.0.0.1:50054, metrics_address: 127.0.0.1:9154}
  map_path: /var/lib/altpilot/map.osm
pilot:
  server: {address: 10.200.0.2:50057, metrics_address: 10.200.0.2:9157}   # the edge's gateway sends missions here

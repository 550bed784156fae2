# The edge server of a split deployment: the map service (with the fleet's landmark store), the
# goal gateway and the dashboard.  altpilot up --config deploy/car-edge/edge.yaml
# Addresses are those of the split test (edge 10.200.0.1, car 10.200.0.2); mutual TLS on every
# link that leaves the machine (scripts/make-test-certs.sh deploy/car-edge/certs for a local run).
services: [map, goal_gateway]
tls: {ca: deploy/car-edge/certs/ca.pem, cert: deploy/car-edge/certs/edge.pem, key: deploy/car-edge/certs/edge.key}
map:
  server: {address: 10.200.0.1:50051, metrics_address: 10.200.0.1:9151}
  landmarks: {store: /var/lib/altpilot/landmarks.db}   # or postgresql://… for a fleet store
  map: {load_dirs: [/var/lib/altpilot/maps]}           # LoadMap reads only files under these
goal_gateway:
  server: {address: 10.200.0.1:50055, metrics_address: 10.200.0.1:9155}
  rest: {address: 10.200.0.1:8080, tls: {cert: deploy/car-edge/certs/edge.pem, key: deploy/car-edge/certs/edge.key}}   # HTTPS
  vehicles: ["car-1=10.200.0.2:50057"]
  goals: {store: /var/lib/altpilot/goals.db}

# altpilot in containers: the image is altpilot:latest, built by scripts/build-image.sh (docker or podman).
#   docker compose --profile edge up     map service, goal gateway + dashboard, PostgreSQL,
#                                        Prometheus, Grafana (http://localhost:3000)
#   docker compose --profile car up      sim, perception, localization, planner, pilot
# One image for every service (deploy/docker/Dockerfile); each container runs `altpilot up` with
# the one service it holds, its addresses given by --set (containers reach each other by name).
# Mutual TLS between the tiers: put certificates in ./deploy/car-edge/certs
# (scripts/make-test-certs.sh deploy/car-edge/certs) and add the tls: section to the configs.
x-altpilot: &altpilot
  image: altpilot:latest
  build: {context: ., dockerfile: deploy/docker/Dockerfile}
  restart: unless-stopped
  volumes:
    - ./deploy:/etc/altpilot:ro
    - altpilot-data:/var/lib/altpilot

services:
  map:
    <<: *altpilot
    profiles: [edge]
    command: [up, --config, /etc/altpilot/car.yaml, --set, "services=[map]",
              --set, "map.server.address=0.0.0.0:50051", --set, "map.server.metrics_address=0.0.0.0:9151",
              --set, "map.landmarks.store=postgresql://altpilot:altpilot@postgres:5432/altpilot"]
    ports: ["50051:50051"]
    depends_on: [postgres]
  goal_gateway:
    <<: *altpilot
    profiles: [edge]
    command: [up, --config, /etc/altpilot/car.yaml, --set, "services=[goal_gateway]",
              --set, "map.server.address=map:50051", --set, "goal_gateway.server.address=0.0.0.0:50055",
              --set, "goal_gateway.server.metrics_address=0.0.0.0:9155", --set, "goal_gateway.rest.address=0.0.0.0:8080",
              --set, "goal_gateway.rest.dashboard_dir=/opt/altpilot/dashboard",
              --set, "goal_gateway.vehicles=[car-1=pilot:50057]"]
    ports: ["50055:50055", "8080:8080"]
    depends_on: [map]
  postgres:
    image: postgres:15
    profiles: [edge]
    environment: {POSTGRES_USER: altpilot, POSTGRES_PASSWORD: altpilot, POSTGRES_DB: altpilot}
    volumes: [postgres-data:/var/lib/postgresql/data]
  prometheus:
    image: prom/prometheus:v2.53.0
    profiles: [edge, car]
    volumes: [./deploy/prometheus/prometheus.yml:/etc/prometheus/prometheus.yml:ro]
    ports: ["9090:9090"]
  grafana:
    image: grafana/grafana:10.4.2
    profiles: [edge, car]
    environment: {GF_AUTH_ANONYMOUS_ENABLED: "true", GF_AUTH_ANONYMOUS_ORG_ROLE: Viewer}
    volumes: [./deploy/grafana/provisioning:/etc/grafana/provisioning:ro]
    ports: ["3000:3000"]
    depends_on: [prometheus]

  sim:
    <<: *altpilot
    profiles: [car]
    command: [up, --config, /etc/altpilot/car.yaml, --set, "services=[sim]",
              --set, "sim.server.address=0.0.0.0:50056", --set, "sim.server.metrics_address=0.0.0.0:9156"]
  perception:
    <<: *altpilot
    profiles: [car]
    command: [up, --config, /etc/altpilot/car.yaml, --set, "services=[perception]",
              --set, "perception.server.address=0.0.0.0:50052", --set, "perception.server.metrics_address=0.0.0.0:9152"]
  localization:
    <<: *altpilot
    profiles: [car]
    command: [up, --config, /etc/altpilot/car.yaml, --set, "services=[localization]",
              --set, "map.server.address=map:50051", --set, "localization.server.address=0.0.0.0:50053",
              --set, "localization.server.metrics_address=0.0.0.0:9153"]
  planner:
    <<: *altpilot
    profiles: [car]
    command: [up, --config, /etc/altpilot/car.yaml, --set, "services=[planner]",
              --set, "map.server.address=map:50051", --set, "planner.server.address=0.0.0.0:50054",
              --set, "planner.server.metrics_address=0.0.0.0:9154"]
  pilot:
    <<: *altpilot
    profiles: [car]
    command: [up, --config, /etc/altpilot/car.yaml, --set, "services=[pilot]",
              --set, "sim.server.address=sim:50056", --set, "perception.server.address=perception:50052",
              --set, "localization.server.address=localization:50053", --set, "planner.server.address=planner:50054",
              --set, "pilot.server.address=0.0.0.0:50057", --set, "pilot.server.metrics_address=0.0.0.0:9157"]
    depends_on: [sim, perception, localization, planner]

volumes:
  altpilot-data:
  postgres-data:

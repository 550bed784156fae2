# Scrapes every altpilot service's /metrics (the ports of deploy/config/altpilot.yaml; in the
# compose file the services are reached by name).
global:
  scrape_interval: 5s
scrape_configs:
  - job_name: altpilot-edge
    static_configs:
      - targets: ["map:9151", "goal_gateway:9155"]
  - job_name: altpilot-car
    static_configs:
      - targets: ["perception:9152", "localization:9153", "planner:9154", "sim:9156", "pilot:9157"]

apiVersion: 1
providers:
  - name: altpilot
    folder: altpilot
    type: file
    options:
      path: /etc/grafana/provisioning/dashboards

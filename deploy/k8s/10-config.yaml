apiVersion: v1
kind: ConfigMap
metadata:
  name: altpilot-edge
  namespace: altpilot
data:
  edge.yaml: |
    services: [map, goal_gateway]
    tls: {ca: /etc/altpilot/tls/ca.pem, cert: /etc/altpilot/tls/edge.pem, key: /etc/altpilot/tls/edge.key}
    map:
      server: {address: 0.0.0.0:50051, metrics_address: 0.0.0.0:9151}
    goal_gateway:
      server: {address: 0.0.0.0:50055, metrics_address: 0.0.0.0:9155}
      # Plain HTTP inside the cluster, TLS terminated at the Ingress; or rest.tls: {cert, key} for HTTPS here.
      rest: {address: 0.0.0.0:8080, dashboard_dir: /opt/altpilot/dashboard}
      goals: {store: /var/lib/altpilot/goals.db}
      vehicles: ["car-1=car-1.vehicles.example:50057"]
---
apiVersion: v1
kind: Secret
metadata:
  name: altpilot-tls
  namespace: altpilot
type: Opaque
stringData:
  ca.pem: "REPLACE: the fleet CA certificate (PEM)"
  edge.pem: "REPLACE: the edge node certificate (PEM)"
  edge.key: "REPLACE: the edge node key (PEM)"
---
apiVersion: v1
kind: Secret
metadata:
  name: altpilot-postgres
  namespace: altpilot
type: Opaque
stringData:
  uri: "REPLACE: postgresql://altpilot:PASSWORD@HOST:5432/altpilot"

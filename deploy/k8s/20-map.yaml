apiVersion: apps/v1
kind: Deployment
metadata:
  name: map
  namespace: altpilot
  labels: {app: altpilot, component: map}
spec:
  replicas: 2   # the landmark store is PostgreSQL: every replica sees every write
  selector:
    matchLabels: {app: altpilot, component: map}
  template:
    metadata:
      labels: {app: altpilot, component: map}
      annotations: {prometheus.io/scrape: "true", prometheus.io/port: "9151"}
    spec:
      containers:
        - name: map
          image: altpilot:latest
          args: [up, --config, /etc/altpilot/edge.yaml, --set, "services=[map]",
                 --set, "map.landmarks.store=$(POSTGRES_URI)", --set, "map.map.osm=/maps/map.osm"]
          env:
            - name: POSTGRES_URI
              valueFrom: {secretKeyRef: {name: altpilot-postgres, key: uri}}
          ports:
            - {name: grpc, containerPort: 50051}
            - {name: metrics, containerPort: 9151}
          readinessProbe:
            grpc: {port: 50051}
            periodSeconds: 5
          livenessProbe:
            grpc: {port: 50051}
            initialDelaySeconds: 10
            periodSeconds: 10
          resources:
            requests: {cpu: 250m, memory: 256Mi}
            limits: {memory: 1Gi}
          volumeMounts:
            - {name: config, mountPath: /etc/altpilot/edge.yaml, subPath: edge.yaml}
            - {name: tls, mountPath: /etc/altpilot/tls, readOnly: true}
            - {name: maps, mountPath: /maps, readOnly: true}
      volumes:
        - name: config
          configMap: {name: altpilot-edge}
        - name: tls
          secret: {secretName: altpilot-tls}
        - name: maps
          persistentVolumeClaim: {claimName: altpilot-maps}
---
apiVersion: v1
kind: Service
metadata:
  name: map
  namespace: altpilot
spec:
  selector: {app: altpilot, component: map}
  ports:
    - {name: grpc, port: 50051, targetPort: grpc}
    - {name: metrics, port: 9151, targetPort: metrics}

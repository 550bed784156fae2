apiVersion: apps/v1
kind: Deployment
metadata:
  name: goal-gateway
  namespace: altpilot
  labels: {app: altpilot, component: goal-gateway}
spec:
  replicas: 1   # goal records are in its own SQLite file (goals.store)
  selector:
    matchLabels: {app: altpilot, component: goal-gateway}
  template:
    metadata:
      labels: {app: altpilot, component: goal-gateway}
      annotations: {prometheus.io/scrape: "true", prometheus.io/port: "9155"}
    spec:
      containers:
        - name: goal-gateway
          image: altpilot:latest
          args: [up, --config, /etc/altpilot/edge.yaml, --set, "services=[goal_gateway]",
                 --set, "map.server.address=map:50051"]
          ports:
            - {name: grpc, containerPort: 50055}
            - {name: rest, containerPort: 8080}
            - {name: metrics, containerPort: 9155}
          readinessProbe:
            grpc: {port: 50055}
            periodSeconds: 5
          livenessProbe:
            grpc: {port: 50055}
            initialDelaySeconds: 10
            periodSeconds: 10
          resources:
            requests: {cpu: 100m, memory: 128Mi}
            limits: {memory: 512Mi}
          volumeMounts:
            - {name: config, mountPath: /etc/altpilot/edge.yaml, subPath: edge.yaml}
            - {name: tls, mountPath: /etc/altpilot/tls, readOnly: true}
            - {name: data, mountPath: /var/lib/altpilot}
      volumes:
        - name: config
          configMap: {name: altpilot-edge}
        - name: tls
          secret: {secretName: altpilot-tls}
        - name: data
          persistentVolumeClaim: {claimName: altpilot-goals}
---
apiVersion: v1
kind: Service
metadata:
  name: goal-gateway
  namespace: altpilot
spec:
  selector: {app: altpilot, component: goal-gateway}
  ports:
    - {name: grpc, port: 50055, targetPort: grpc}
    - {name: rest, port: 80, targetPort: rest}
    - {name: metrics, port: 9155, targetPort: metrics}
---
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: altpilot-goals
  namespace: altpilot
spec:
  accessModes: [ReadWriteOnce]
  resources:
    requests: {storage: 1Gi}
---
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: altpilot-maps
  namespace: altpilot
spec:
  accessModes: [ReadOnlyMany]
  resources:
    requests: {storage: 1Gi}

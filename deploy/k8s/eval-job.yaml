# The paper's tables overnight on a cluster: one `altpilot eval` split into SHARDS disjoint slices
# of its run list (`--shard I/N`; the list is the same in every pod), run by an Indexed Job, then
# merged by a second Job into one results.csv / tables.md / report.html, identical to an unsharded
# run. Both Jobs use the services' image and share the PVC altpilot-eval (ReadWriteMany).
#
#   kubectl apply -f deploy/k8s/eval-job.yaml
#   kubectl -n altpilot wait --for=condition=complete job/altpilot-eval-merge --timeout=24h
#   kubectl -n altpilot cp <a pod mounting altpilot-eval>:/results/merged ./eval-results
#
# To change the evaluation, edit EVAL_ARGS (identical in every shard) and keep completions,
# parallelism, the N of --shard and the merge's SHARDS equal. Maps come from the PVC altpilot-maps
# (30-goal-gateway.yaml), mounted at /maps. A shard that fails is retried (backoffLimitPerIndex);
# the merge waits for every shard's runs.jsonl, and refuses shards of different commands.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: altpilot-eval
  namespace: altpilot
spec:
  accessModes: [ReadWriteMany]
  resources:
    requests: {storage: 20Gi}
---
apiVersion: batch/v1
kind: Job
metadata:
  name: altpilot-eval-shards
  namespace: altpilot
  labels: {app: altpilot, component: eval}
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimitPerIndex: 2
  maxFailedIndexes: 0
  template:
    metadata:
      labels: {app: altpilot, component: eval}
    spec:
      restartPolicy: Never
      containers:
        - name: eval
          image: altpilot:latest
          # JOB_COMPLETION_INDEX is 0-based; --shard is 1-based.
          command: ["/bin/sh", "-c"]
          args:
            - >-
              exec /usr/local/bin/altpilot eval $EVAL_ARGS --jobs 4
              --shard $((JOB_COMPLETION_INDEX + 1))/8
              --out /results/shard-$((JOB_COMPLETION_INDEX + 1))
          env:
            - name: EVAL_ARGS
              value: >-
                --map /maps/carla-town01.osm --map /maps/carla-town02.osm
                --scenarios 10 --seeds 3 --seed 1000 --noise 0,10,15,20 --warp 0,2,5
                --methods deadreck,maplite,altpilot-l,altpilot,altpilot-noscale,altpilot-noneg,altpilot-plain
          resources:
            requests: {cpu: "4", memory: 4Gi}
            limits: {memory: 8Gi}
          volumeMounts:
            - {name: results, mountPath: /results}
            - {name: maps, mountPath: /maps, readOnly: true}
      volumes:
        - name: results
          persistentVolumeClaim: {claimName: altpilot-eval}
        - name: maps
          persistentVolumeClaim: {claimName: altpilot-maps}
---
apiVersion: batch/v1
kind: Job
metadata:
  name: altpilot-eval-merge
  namespace: altpilot
  labels: {app: altpilot, component: eval-merge}
spec:
  backoffLimit: 2
  activeDeadlineSeconds: 172800  # two days: a shard that never finishes does not keep this pod forever
  template:
    metadata:
      labels: {app: altpilot, component: eval-merge}
    spec:
      restartPolicy: OnFailure
      containers:
        - name: merge
          image: altpilot:latest
          command: ["/bin/sh", "-c"]
          # runs.jsonl is written atomically and last: its presence means the shard is done.
          args:
            - >-
              i=1; while [ $i -le $SHARDS ]; do
              while [ ! -s /results/shard-$i/runs.jsonl ]; do sleep 60; done; i=$((i + 1)); done;
              exec /usr/local/bin/altpilot eval merge --out /results/merged $(seq -f '/results/shard-%g' 1 $SHARDS)
          env:
            - {name: SHARDS, value: "8"}
          resources:
            requests: {cpu: 250m, memory: 1Gi}
          volumeMounts:
            - {name: results, mountPath: /results}
      volumes:
        - name: results
          persistentVolumeClaim: {claimName: altpilot-eval}

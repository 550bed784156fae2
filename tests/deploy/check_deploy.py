#!/usr/bin/env python3
"""Checks the deployment files without a Docker engine or a cluster (none runs here):
docker-compose.yml through Debian's `docker-compose config` for each profile, and every
Kubernetes manifest, config file, the Prometheus config and the Grafana dashboard by parsing them
and checking what must hold (probes on the gRPC health endpoint, Services that select their
Deployments, configs that exist, metrics the code exports).  Exit 0 = pass, 1 = fail, 77 = skip.
usage: check_deploy.py SOURCE_DIR"""
import json
import pathlib
import re
import shutil
import subprocess
import sys

import yaml

root = pathlib.Path(sys.argv[1])
failures = []


def fail(msg):
    failures.append(msg)
    print("FAIL", msg)


# 1. Compose, per profile, by the real parser.
if not shutil.which("docker-compose"):
    print("docker-compose is not installed (scripts/bootstrap.sh test installs it): skipped")
    sys.exit(77)
compose = root / "docker-compose.yml"
for profile in ("car", "edge"):
    r = subprocess.run(["docker-compose", "-f", str(compose), "--profile", profile, "config", "-q"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"docker-compose config --profile {profile}: {r.stderr.strip()}")
spec = yaml.safe_load(compose.read_text())
services = spec["services"]
for name, s in services.items():
    if s.get("image", "").startswith("altpilot"):
        cmd = s["command"]
        if "--config" not in cmd:
            fail(f"compose {name}: no --config")
            continue
        cfg = cmd[cmd.index("--config") + 1].replace("/etc/altpilot/", "")
        if not (root / "deploy" / cfg).is_file():
            fail(f"compose {name}: config {cfg} does not exist under deploy/")
        if "--set" not in cmd or not any(c.startswith("services=[") for c in cmd):
            fail(f"compose {name}: does not say which service it runs")
    if not s.get("profiles"):
        fail(f"compose {name}: in no profile")
for need in ("prometheus", "grafana", "map", "goal_gateway", "pilot", "localization", "perception", "planner"):
    if need not in services:
        fail(f"compose: no service {need}")

# 2. Every config file parses; the split ones run disjoint services and carry tls.
for path in sorted((root / "deploy").rglob("*.yaml")):
    if "k8s" in path.parts or "grafana" in path.parts:
        continue
    try:
        yaml.safe_load(path.read_text())
    except yaml.YAMLError as e:
        fail(f"{path}: {e}")
edge = yaml.safe_load((root / "deploy/car-edge/edge.yaml").read_text())
car = yaml.safe_load((root / "deploy/car-edge/car.yaml").read_text())
if set(edge["services"]) & set(car["services"]):
    fail("car-edge: a service runs on both sides")
for side, cfg in (("edge", edge), ("car", car)):
    if "tls" not in cfg:
        fail(f"car-edge/{side}.yaml: no tls section")
if "localization" not in car or "map_path" not in car["localization"]:
    fail("car-edge/car.yaml: localization has no local map_path (it could not drive without the edge)")

# 3. Kubernetes manifests.
docs = []
for path in sorted((root / "deploy/k8s").glob("*.yaml")):
    for d in yaml.safe_load_all(path.read_text()):
        if d:
            docs.append((path.name, d))
deployments = {}
for fname, d in docs:
    for key in ("apiVersion", "kind", "metadata"):
        if key not in d:
            fail(f"{fname}: a document without {key}")
    if d["kind"] != "Namespace" and d["metadata"].get("namespace") != "altpilot":
        fail(f"{fname}: {d['kind']} {d['metadata'].get('name')} not in namespace altpilot")
    if d["kind"] == "Deployment":
        deployments[d["metadata"]["name"]] = d
        tpl = d["spec"]["template"]
        if d["spec"]["selector"]["matchLabels"].items() - tpl["metadata"]["labels"].items():
            fail(f"{fname}: the selector does not match the pod labels")
        for c in tpl["spec"]["containers"]:
            ports = {p["containerPort"] for p in c.get("ports", [])}
            for probe in ("readinessProbe", "livenessProbe"):
                p = c.get(probe, {})
                if "grpc" not in p or p["grpc"].get("port") not in ports:
                    fail(f"{fname}: container {c['name']} has no {probe} on the gRPC health endpoint")
            mounts = {m["mountPath"] for m in c.get("volumeMounts", [])}
            if "/etc/altpilot/edge.yaml" not in mounts:
                fail(f"{fname}: container {c['name']} does not mount the config it is started with")
if not {"map", "goal-gateway"} <= deployments.keys():
    fail(f"k8s: deployments {sorted(deployments)}, want map and goal-gateway")
for fname, d in docs:
    if d["kind"] == "Service":
        sel = d["spec"]["selector"]
        match = [n for n, dep in deployments.items()
                 if not sel.items() - dep["spec"]["template"]["metadata"]["labels"].items()]
        if not match:
            fail(f"{fname}: Service {d['metadata']['name']} selects no Deployment")
            continue
        names = {p.get("name") for c in deployments[match[0]]["spec"]["template"]["spec"]["containers"]
                 for p in c.get("ports", [])}
        for p in d["spec"]["ports"]:
            if isinstance(p["targetPort"], str) and p["targetPort"] not in names:
                fail(f"{fname}: Service port {p['name']} targets {p['targetPort']}, not a container port")
    if d["kind"] == "ConfigMap":
        for k, v in d["data"].items():
            cfg = yaml.safe_load(v)
            if "services" not in cfg or "tls" not in cfg:
                fail(f"{fname}: ConfigMap {k} lacks services or tls")

# 3b. The evaluation on the cluster (eval-job.yaml): an Indexed Job of N shards on the services'
# image, every shard `--shard I/N` of the same command into its own directory of one shared PVC,
# and a merge Job over exactly those N directories; every flag and method it uses exists.
jobs = {d["metadata"]["name"]: d for f, d in docs if f == "eval-job.yaml" and d["kind"] == "Job"}
claims = {d["metadata"]["name"] for f, d in docs if d["kind"] == "PersistentVolumeClaim"}
images = {c["image"] for dep in deployments.values() for c in dep["spec"]["template"]["spec"]["containers"]}
shards, merge = jobs.get("altpilot-eval-shards"), jobs.get("altpilot-eval-merge")
if not shards or not merge:
    fail(f"eval-job.yaml: jobs {sorted(jobs)}, want altpilot-eval-shards and altpilot-eval-merge")
else:
    spec = shards["spec"]
    n = spec.get("completions")
    if spec.get("completionMode") != "Indexed" or not n or spec.get("parallelism") != n:
        fail("eval-job.yaml: the shards are not an Indexed Job with parallelism = completions")
    flags = set(re.findall(r'add_(?:option|flag)\("(--[a-z-]+)"', (root / "clients/cli/eval_command.cc").read_text()))
    methods = set(re.findall(r'"((?:altpilot|maplite|deadreck)[a-z-]*)"',
                             (root / "services/localization/observation_model.cc").read_text()))
    volumes_of = lambda job: {v["name"]: v.get("persistentVolumeClaim", {}).get("claimName")
                              for v in job["spec"]["template"]["spec"].get("volumes", [])}
    for name, job in (("shards", shards), ("merge", merge)):
        if job["spec"]["template"]["spec"].get("restartPolicy") not in ("Never", "OnFailure"):
            fail(f"eval-job.yaml {name}: a Job's pods need restartPolicy Never or OnFailure")
        for c in job["spec"]["template"]["spec"]["containers"]:
            if c["image"] not in images:
                fail(f"eval-job.yaml {name}: image {c['image']} is not the services' image {sorted(images)}")
            for m in c.get("volumeMounts", []):
                claim = volumes_of(job).get(m["name"])
                if claim is None or claim not in claims:
                    fail(f"eval-job.yaml {name}: mount {m['name']} is not a PersistentVolumeClaim of deploy/k8s")
    if volumes_of(shards).get("results") != volumes_of(merge).get("results"):
        fail("eval-job.yaml: the shards and the merge do not share the results volume")
    c = shards["spec"]["template"]["spec"]["containers"][0]
    text = " ".join(c.get("args", [])) + " " + " ".join(e.get("value", "") for e in c.get("env", []))
    if f"--shard $((JOB_COMPLETION_INDEX + 1))/{n}" not in text or "/results/shard-$((JOB_COMPLETION_INDEX + 1))" not in text:
        fail(f"eval-job.yaml: shard I of {n} must run --shard $((JOB_COMPLETION_INDEX + 1))/{n} into /results/shard-I")
    for flag in set(re.findall(r"(--[a-z-]+)", text)) - flags:
        fail(f"eval-job.yaml: altpilot eval has no flag {flag}")
    m = re.search(r"--methods (\S+)", text)
    for method in (m.group(1).split(",") if m else []):
        if method not in methods:
            fail(f"eval-job.yaml: unknown method {method}")
    mc = merge["spec"]["template"]["spec"]["containers"][0]
    merge_text = " ".join(mc.get("args", []))
    env = {e["name"]: e.get("value") for e in mc.get("env", [])}
    if "eval merge --out" not in merge_text or env.get("SHARDS") != str(n) or "/results/shard-" not in merge_text:
        fail(f"eval-job.yaml: the merge must run `altpilot eval merge --out DIR` over the {n} shard directories")

# 3c. One image everywhere: the tag scripts/build-image.sh always applies is the one compose and
# every Kubernetes workload run; the Dockerfile's runtime stage is non-root, has a HEALTHCHECK on
# `altpilot health` (a command the CLI has) and the version/commit labels the script fills in.
script = (root / "scripts/build-image.sh").read_text()
built = set(re.findall(r"-t (altpilot:[A-Za-z0-9._-]+)", script))
if len(built) != 1:
    fail(f"scripts/build-image.sh: want one fixed tag beside altpilot:$TAG, found {sorted(built)}")
used = {s["image"] for s in services.values() if s.get("image", "").startswith("altpilot")}
used |= {c["image"] for f, d in docs if d["kind"] in ("Deployment", "Job")
         for c in d["spec"]["template"]["spec"]["containers"]}
if used != built:
    fail(f"images: compose and k8s run {sorted(used)}, scripts/build-image.sh tags {sorted(built)}")
dockerfile = (root / "deploy/docker/Dockerfile").read_text()
runtime = dockerfile[dockerfile.rfind("\nFROM "):]
if not re.search(r"^USER (?!root|0\b)\S+", runtime, re.M):
    fail("Dockerfile: the runtime stage does not run as a non-root user")
hc = re.search(r"^HEALTHCHECK .*CMD \[\"[^\"]*altpilot\", \"(\w+)\"", runtime, re.M)
if not hc or f'add_subcommand(\n      "{hc.group(1)}"' not in (root / "clients/cli/health_command.cc").read_text():
    fail("Dockerfile: no HEALTHCHECK running `altpilot health`")
for label in ("org.opencontainers.image.version", "org.opencontainers.image.revision"):
    if label not in runtime:
        fail(f"Dockerfile: no {label} label")
for arg in ("VERSION", "COMMIT"):
    if f"--build-arg {arg}=" not in script:
        fail(f"scripts/build-image.sh: does not pass the {arg} build argument")

# 4. Prometheus scrapes compose services; the Grafana dashboard queries metrics the code exports.
prom = yaml.safe_load((root / "deploy/prometheus/prometheus.yml").read_text())
for job in prom["scrape_configs"]:
    for t in job["static_configs"][0]["targets"]:
        if t.split(":")[0] not in services:
            fail(f"prometheus: target {t} is not a compose service")
source = "".join(p.read_text(errors="ignore") for p in (root / "common").rglob("*.cc")) + \
         "".join(p.read_text(errors="ignore") for p in (root / "services").rglob("*.cc"))
dash = json.loads((root / "deploy/grafana/provisioning/dashboards/altpilot.json").read_text())
for panel in dash["panels"]:
    for target in panel["targets"]:
        for metric in set(re.findall(r"altpilot_[a-z_]+", target["expr"])):
            base = re.sub(r"_(bucket|count|sum|total)$", "", metric)
            if f'"{base}"' not in source and f'"{metric}"' not in source:
                fail(f"grafana panel '{panel['title']}': no code exports {metric}")

if failures:
    print(f"{len(failures)} problem(s)")
    sys.exit(1)
print("ok: compose (car, edge), configs, k8s manifests, the evaluation Job, the image, prometheus, grafana")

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
print("ok: compose (car, edge), configs, k8s manifests, prometheus, grafana")

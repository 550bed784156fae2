#!/usr/bin/env bash
# The image, run as a deployment would run it, tested from the host (ctest label `container`, not
# in the default suite: building the image takes ~15 minutes; builds it with
# scripts/build-image.sh when $ALTPILOT_IMAGE is not there).
#   tests/deploy/container_smoke.sh [BIN_DIR]    (BIN_DIR: the host's altpilot, default build/bin)
# 1. Everything in one container (deploy/car.yaml, host network): gRPC health of every service
#    from the host (`altpilot health`), the image's own HEALTHCHECK, REST /v1/healthz, the
#    dashboard at /, a goal resolved over REST, one service's /metrics; SIGTERM -> exit 0 in 5 s.
# 2. The split deployment: the edge (deploy/car-edge/edge.yaml) in one container and the car
#    (deploy/car-edge/car.yaml) in another on a container network (10.200.0.0/24, the addresses
#    the configs name), mutual TLS with test certificates; the car drives a short mission through
#    the edge's map service; the edge stops on SIGTERM with exit 0 within 5 s.
# Prints one line per check; exit 0 = all passed, 1 = a check failed, 77 = no container engine.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BIN=${1:-$ROOT/build/bin}/altpilot
IMAGE=${ALTPILOT_IMAGE:-altpilot:latest}
PREFIX=altpilot-smoke
[[ -x $BIN ]] || { echo "no altpilot binary at $BIN"; exit 1; }

if command -v docker > /dev/null && docker info > /dev/null 2>&1; then ENGINE=docker
elif command -v podman > /dev/null; then ENGINE=podman; export CONTAINERS_CONF="$ROOT/deploy/podman/containers.conf"
else echo "no container engine (docker or podman): skipped"; exit 77; fi
E() { "$ENGINE" "$@"; }
if ! E image inspect "$IMAGE" > /dev/null 2>&1; then
  echo "== $IMAGE is not built: scripts/build-image.sh --engine $ENGINE"
  "$ROOT/scripts/build-image.sh" --engine "$ENGINE"
fi

WORK=$(mktemp -d /tmp/altpilot-smoke.XXXXXX)
chmod 777 "$WORK"  # the image runs as uid 10001
cleanup() {
  for c in all edge car; do E rm -f -t 0 "$PREFIX-$c" > /dev/null 2>&1 || true; done
  E network rm "$PREFIX-net" > /dev/null 2>&1 || true
  rm -rf "$WORK"
}
trap cleanup EXIT
pass() { echo "ok   $*"; }
fail() { echo "FAIL $*"; E logs --tail 30 "$current" 2>&1 | sed 's/^/     | /' || true; exit 1; }
# Waits up to $2 s for a line of container $1's output matching $3.
wait_log() {
  local i
  for ((i = 0; i < $2; i++)); do
    E logs "$1" 2>&1 | grep -q -- "$3" && return 0
    [[ $(E inspect --format '{{.State.Running}}' "$1" 2>/dev/null) == true ]] || return 1
    sleep 1
  done
  return 1
}
# SIGTERM to container $1: its exit code must be 0 and it must stop within 5 s.
stop_cleanly() {
  local t0 t1 code
  t0=$(date +%s.%N)
  E stop -t 10 "$1" > /dev/null
  t1=$(date +%s.%N)
  code=$(E inspect --format '{{.State.ExitCode}}' "$1")
  local took
  took=$(awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.1f", b - a}')
  [[ $code == 0 ]] && awk -v t="$took" 'BEGIN {exit !(t <= 5)}' ||
    fail "$1: SIGTERM -> exit $code after $took s (want 0 within 5 s)"
  pass "$1: SIGTERM -> exit 0 after $took s"
}

echo "== engine $ENGINE, image $IMAGE ($(E image inspect --format '{{.Size}}' "$IMAGE" | awk '{printf "%d MB", $1 / 1e6}'))"
"$BIN" town --out "$WORK/town.osm" --seed 3 --size 400 > /dev/null
chmod a+r "$WORK/town.osm"

# --- 1. everything in one container -------------------------------------------------------------
current=$PREFIX-all
E run -d --name "$current" --network host -v "$ROOT/deploy:/etc/altpilot:ro" -v "$WORK:/work" "$IMAGE" \
  up --config /etc/altpilot/car.yaml --map /work/town.osm > /dev/null
wait_log "$current" 120 "^ready:" || fail "$current: not ready within 120 s"
pass "$current: altpilot up ready"
"$BIN" health --config "$ROOT/deploy/car.yaml" --timeout 5 | sed 's/^/     /' ||
  fail "altpilot health from the host"
pass "gRPC health of every service from the host (altpilot health --config deploy/car.yaml)"
if [[ $ENGINE == podman ]]; then
  E healthcheck run "$current" > /dev/null || fail "the image's HEALTHCHECK (podman healthcheck run)"
  pass "the image's HEALTHCHECK: healthy"
else
  for ((i = 0; i < 90; i++)); do
    [[ $(E inspect --format '{{.State.Health.Status}}' "$current") == healthy ]] && break; sleep 1
  done
  [[ $(E inspect --format '{{.State.Health.Status}}' "$current") == healthy ]] || fail "the image's HEALTHCHECK"
  pass "the image's HEALTHCHECK: healthy"
fi
code=$(curl -s -o /dev/null -w '%{http_code}' http://127.0.0.1:8080/v1/healthz)
[[ $code == 200 ]] || fail "REST /v1/healthz answered $code"
pass "REST /v1/healthz: 200"
curl -s http://127.0.0.1:8080/ | grep -q -i "<title>altpilot" || fail "the dashboard at / (no altpilot page)"
pass "the dashboard at /"
token=$(E logs "$current" 2>&1 | sed -n 's/^token rider: //p' | head -1)
[[ -n $token ]] || fail "no rider token in the container's output"
answer=$(curl -s -w '\n%{http_code}' -X POST http://127.0.0.1:8080/v1/goals:resolve \
  -H "Authorization: Bearer $token" -H 'Content-Type: application/json' -d '{"text": "somewhere I can sit"}')
[[ ${answer##*$'\n'} == 200 ]] && grep -q '"landmark"' <<< "$answer" || fail "goal resolve over REST: $answer"
pass "a goal resolved over REST ($(grep -o '"tag": *"[^"]*"' <<< "$answer" | head -1))"
metrics=$(curl -s http://127.0.0.1:9151/metrics)
grep -q '^altpilot_rpc_requests_total{' <<< "$metrics" || fail "the map service's /metrics"
pass "the map service's /metrics ($(grep -c '^altpilot_' <<< "$metrics") altpilot series)"
stop_cleanly "$current"

# --- 2. the split deployment ---------------------------------------------------------------------
"$ROOT/scripts/make-test-certs.sh" "$WORK/certs" > /dev/null
chmod -R a+rX "$WORK/certs"
tls() { echo --set "tls.ca=/work/certs/ca.pem" --set "tls.cert=/work/certs/$1.pem" --set "tls.key=/work/certs/$1.key"; }
# The gateway (the host's end) off the addresses the configs give the edge (.1) and the car (.2).
E network create --subnet 10.200.0.0/24 --gateway 10.200.0.254 "$PREFIX-net" > /dev/null 2>&1
current=$PREFIX-edge
# shellcheck disable=SC2046
E run -d --name "$current" --network "$PREFIX-net" --ip 10.200.0.1 -v "$ROOT/deploy:/etc/altpilot:ro" \
  -v "$WORK:/work" "$IMAGE" up --config /etc/altpilot/car-edge/edge.yaml $(tls edge) \
  --set goal_gateway.rest.tls.cert=/work/certs/edge.pem --set goal_gateway.rest.tls.key=/work/certs/edge.key \
  --set "map.map.load_dirs=[/work]" > /dev/null
wait_log "$current" 120 "^ready:" || fail "$current: not ready within 120 s"
pass "$current: altpilot up ready on 10.200.0.1"
# shellcheck disable=SC2046
"$BIN" health --config "$ROOT/deploy/car-edge/edge.yaml" $(tls car | sed "s|/work/certs|$WORK/certs|g") |
  sed 's/^/     /' || fail "altpilot health of the edge from the host, over mutual TLS"
pass "gRPC health of the edge's services from the host, over mutual TLS"
current=$PREFIX-car
# shellcheck disable=SC2046
E run --name "$current" --network "$PREFIX-net" --ip 10.200.0.2 -v "$ROOT/deploy:/etc/altpilot:ro" \
  -v "$WORK:/work" "$IMAGE" drive --config /etc/altpilot/car-edge/car.yaml $(tls car) \
  --set localization.map_path=/work/given.osm --set planner.map_path=/work/given.osm \
  --set localization.landmarks_cache=/work/landmarks-cache.json \
  --map /work/town.osm --goal-xy 0,0 --min-route 150 --seed 1 --work-dir /work --oracle-world \
  --set localization.observation.agreement_min_similarity=0.7 --set localization.observation.miss_penalty=0.1 \
  --json > "$WORK/drive.json" 2> "$WORK/drive.log" || { cat "$WORK/drive.log" | tail -20; fail "the car's drive"; }
result=$(tail -1 "$WORK/drive.json")
python3 - "$result" << 'EOF' || fail "the car's mission: $result"
import json, sys
r = json.loads(sys.argv[1])
print(f"     state {r['state']}, reached {r['reached']}, goal error {r['final_goal_error_m']:.2f} m, "
      f"APE {r['ape_mean_m']:.2f} m")
sys.exit(0 if r["state"] == "ARRIVED" else 1)
EOF
pass "$current: a mission driven across the split (map service on the edge, mutual TLS)"
current=$PREFIX-edge
stop_cleanly "$current"
echo "all container checks passed"

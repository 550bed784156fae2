#!/usr/bin/env bash
# The README's evaluation tables, on held-out seeds, every map of MAPS_DIR (read by path).
#   scripts/eval-tables.sh OUT_DIR [MAPS_DIR] [SEED] [TABLES]
# SEED (default 1000) seeds the scenarios and the runs: numbers for the README use seeds ≥ 1000,
# which no setting was tuned on (tuning uses seeds < 1000). TABLES: a comma list of
# main, global, ablation, warp, closed, fleet (default main,global,ablation). Each table is its own
# `altpilot eval` into OUT_DIR/<table>/ (results.csv, tables.md, report.html); a table already
# complete there (runs.jsonl written) is skipped, so a stopped run resumes by table.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:?usage: $0 OUT_DIR [MAPS_DIR] [SEED] [TABLES]}
MAPS_DIR=${2:-../shared/maps}
SEED=${3:-1000}
TABLES=${4:-main,global,ablation}
BIN=${ALTPILOT:-build/bin/altpilot}
JOBS=${JOBS:-2}
MAPS=()
for m in carla-town01.osm carla-town02.osm bautzen.osm berlin-siegessaeule.osm.gz krems.osm.gz monaco.osm.gz; do
  MAPS+=(--map "$MAPS_DIR/$m")
done
# 6 maps × 5 scenarios × 1 seed: 30 runs per cell over the maps.
SCENARIOS=5
COMMON=(--seeds 1 --seed "$SEED" --jobs "$JOBS")

table() {
  local name=$1
  shift
  if [[ -f $OUT/$name/runs.jsonl ]]; then
    echo "$name: done already ($OUT/$name)"
    return
  fi
  echo "$name: $BIN eval ${MAPS[*]} ${COMMON[*]} --scenarios $SCENARIOS $* --out $OUT/$name"
  local t0=$SECONDS
  "$BIN" eval "${MAPS[@]}" "${COMMON[@]}" --scenarios "$SCENARIOS" "$@" --out "$OUT/$name" 2> "$OUT/$name.log"
  echo "$name: $((SECONDS - t0)) s"
}

mkdir -p "$OUT"
for t in ${TABLES//,/ }; do
  case $t in
    # Tables I and IV: map noise 0/20 % (paper's variant), 50 % false positives / negatives.
    main) table main --methods deadreck,maplite,altpilot-l,altpilot --noise 0,20 --fp 0,50 --fn 0,50 --modes open-loop ;;
    # Table II: distance to converge from a global start.
    global) table global --methods maplite,altpilot-l,altpilot --noise 0 --modes global ;;
    # ALT-Pilot's own additions switched off one at a time, at 0 and 20 % map noise.
    ablation) table ablation --methods altpilot,altpilot-noscale,altpilot-noneg,altpilot-plain --noise 0,20 --modes open-loop ;;
    # Local distortion no global scale absorbs.
    warp) table warp --methods deadreck,maplite,altpilot-l,altpilot --noise 0 --warp 5 --modes open-loop ;;
    # Table III: closed loop through every service over gRPC.
    closed) table closed --methods maplite,altpilot --noise 0 --modes closed-loop ;;
    # The map that heals (docs/landmark_audit.md): 40 % FP + 40 % FN + 5 m landmark noise in one
    # corrupted map, 10 audited drives per world, ALT-Pilot before / healed / clean. 3 scenarios
    # per map (the fleet drives them in turn).
    fleet) SCENARIOS=3 table fleet --methods altpilot --noise 0 --combine --fp 40 --fn 40 --landmark-noise 5 \
             --fleet-drives 10 --modes open-loop ;;
    *) echo "unknown table '$t'" >&2; exit 2 ;;
  esac
done

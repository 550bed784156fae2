#!/usr/bin/env bash
# Builds the fuzz targets with clang + libFuzzer + ASan/UBSan in build-fuzz/ and runs each for
# SECONDS (default 60), new inputs kept in build-fuzz/fuzz/NAME-work/. A crash leaves its input
# in build-fuzz/fuzz/ (crash-*, leak-*, timeout-*): copy it into tests/fuzz/corpus/NAME/ with the
# fix, and it stays a regression test.
#   scripts/fuzz.sh [SECONDS] [TARGET…]     e.g. scripts/fuzz.sh 600 geojson osm
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-60}
shift || true
TARGETS=("$@")
[[ ${#TARGETS[@]} -gt 0 ]] || TARGETS=(geojson osm tag llm_reply rest_body config tokens mcap)
if ! command -v clang++ > /dev/null || ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a > /dev/null 2>&1; then
  sudo_=""; [[ $(id -u) -eq 0 ]] || sudo_=sudo
  $sudo_ apt-get install -y clang libclang-rt-dev
fi
cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DALTPILOT_FUZZ=ON -DALTPILOT_BUILD_BENCHMARKS=OFF > /tmp/altpilot-build-fuzz.log
cmake --build build-fuzz -j"${JOBS:-2}" --target "${TARGETS[@]/%/_fuzzer}" >> /tmp/altpilot-build-fuzz.log
status=0
for t in "${TARGETS[@]}"; do
  mkdir -p "build-fuzz/fuzz/$t-work"
  echo "== $t: ${SECONDS_EACH} s"
  (cd build-fuzz/fuzz && "./${t}_fuzzer" -max_total_time="$SECONDS_EACH" -rss_limit_mb=2048 -timeout=10 -max_len=65536 \
     -print_final_stats=1 "$t-work" "../../tests/fuzz/corpus/$t" 2>&1 | grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb|==[0-9]+==ERROR|SUMMARY|artifact_prefix|Test unit written)" ) || status=1
done
exit $status

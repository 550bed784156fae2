#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine: install what is missing, build, then run.
#   scripts/bootstrap.sh demo   -> main job: `altpilot demo`, a closed-loop mission on a generated town
#                                  (builds only the altpilot binary and the dashboard)
#   scripts/bootstrap.sh test   -> the whole test suite (ctest)
#   scripts/bootstrap.sh deps   -> only install packages
#   scripts/bootstrap.sh build  -> install + build
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD=${ALTPILOT_BUILD_DIR:-$ROOT/build}
JOBS=${JOBS:-2}

PACKAGES=(
  g++ cmake pkg-config make git python3 ca-certificates openssl
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler
  libeigen3-dev libpcl-dev libopencv-dev libosmium2-dev libprotozero-dev
  zlib1g-dev libbz2-dev libexpat1-dev libzstd-dev
  prometheus-cpp-dev nlohmann-json3-dev libsqlite3-dev sqlite3 libpq-dev libcpp-httplib-dev libssl-dev
  libcli11-dev libyaml-cpp-dev libboost-dev
  wordnet-dev wordnet-base libgtest-dev libgmock-dev libbenchmark-dev libgeographiclib-dev
)
# Only for the test suite: the browser the dashboard's end-to-end test drives, and Debian's
# docker-compose to validate docker-compose.yml (no Docker engine is needed for that), and the
# PostgreSQL server the landmark store tests start (as the `postgres` user when run as root), and
# iproute2 (with tc) and nftables for the split car/edge runs in network namespaces, one of them
# over a degraded link.
TEST_PACKAGES=(chromium docker-compose python3-yaml postgresql iproute2 nftables)

deps() {
  local missing=() wanted=("${PACKAGES[@]}")
  [[ ${WITH_TEST_PACKAGES:-0} == 1 ]] && wanted+=("${TEST_PACKAGES[@]}")
  # The dashboard is built with Node.js and npm; Debian's own when the machine has none (not when
  # ALTPILOT_WITHOUT_NPM=1: an image build given a dashboard built outside).
  [[ ${ALTPILOT_WITHOUT_NPM:-0} == 1 ]] || command -v npm > /dev/null || wanted+=(nodejs npm)
  for p in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "installing: ${missing[*]}"
    local sudo=""
    [[ $(id -u) -ne 0 ]] && sudo=sudo
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

configure() {
  # Warnings in altpilot's own code are errors (dependencies are included as system headers).
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=${BUILD_TYPE:-RelWithDebInfo} -DALTPILOT_WERROR=ON ${CMAKE_ARGS:-}
}

# Everything, tests included.
build() {
  deps
  configure
  cmake --build "$BUILD" -j"$JOBS"
}

# What the demo runs: the altpilot binary and the dashboard the gateway serves (not the tests).
build_demo() {
  deps
  configure
  cmake --build "$BUILD" -j"$JOBS" --target altpilot
  local targets
  targets=$(cmake --build "$BUILD" --target help)  # no dashboard target without npm
  if grep -qx '\.\.\. dashboard' <<< "$targets"; then
    cmake --build "$BUILD" -j"$JOBS" --target dashboard
  fi
}

case "${1:-demo}" in
  deps) deps ;;
  build) build ;;
  demo)
    build_demo
    shift || true
    "$BUILD/bin/altpilot" demo "$@"
    ;;
  test)
    WITH_TEST_PACKAGES=1 build
    cd "$BUILD"
    # Not the container smoke test (label container): it builds the image (tests/deploy/).
    ctest --output-on-failure -j"$JOBS" -LE container ${CTEST_ARGS:-}
    ;;
  *) echo "usage: $0 {demo|test|build|deps}" >&2; exit 2 ;;
esac

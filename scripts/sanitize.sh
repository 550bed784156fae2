#!/usr/bin/env bash
# Builds the suite with sanitizers in its own build directory and runs it there.
#   scripts/sanitize.sh address   ASan + UBSan (build-asan/): the unit and integration tests
#   scripts/sanitize.sh thread    TSan (build-tsan/): the tests of the threaded servers (rpc,
#                                 TLS, landmark store, map, localization, pilot, gateway)
# Extra arguments go to ctest (e.g. -R Pilot). A report fails the test it came from: ASan and
# UBSan abort on the first error (-fno-sanitize-recover), TSan exits non-zero (halt_on_error).
# TSan sees synchronization only where the code doing it is instrumented: the thread kind first
# builds abseil and gRPC from their Debian sources with TSan (build-tsan/abseil/, build-tsan/grpc/,
# kept; see build_tsan_abseil below) and runs every test on them.
# Logs: /tmp/altpilot-sanitize-KIND.log. 40–60 minutes per kind on 2 cores; run it on a tree that
# does not change meanwhile (an edited header leaves objects of two layouts).
set -euo pipefail
cd "$(dirname "$0")/.."
KIND=${1:?usage: scripts/sanitize.sh address|thread [ctest args…]}
shift
case "$KIND" in
  # Eigen allocates by hand (storing an offset before each block) under ASan, but Debian's PCL,
  # built without it, uses plain malloc: a vector PCL's code allocated and ours freed read 8 bytes
  # before the block. One setting for all (a block ASan's malloc misaligned would fault in
  # Eigen's aligned loads, not pass unseen).
  address) DIR=build-asan; SAN=address,undefined; TARGETS=(all); EXTRA_FLAGS=-DEIGEN_MALLOC_ALREADY_ALIGNED=1
           TESTS=(-L "unit|integration") ;;
  thread)  DIR=build-tsan; SAN=thread
           TARGETS=(altpilot common_test tls_test elastic_task_queue_test landmark_store_test map_service_test
                    localization_service_test pilot_service_test goal_gateway_test health_command_test)
           TESTS=(-L "unit|integration" -R "BoundedExecutor|Tls|ElasticTaskQueue|LandmarkStoreTest|MapServiceTest")
           TESTS[3]+="|LocalizationServiceTest|GoalGatewayTest|PilotServiceTest|HealthCommand"
           TESTS[3]+="|ServiceFault.*(localization|planner)" ;;
  *) echo "unknown sanitizer kind: $KIND (address or thread)" >&2; exit 2 ;;
esac
LOG=/tmp/altpilot-sanitize-$KIND.log
: > "$LOG"

# TSan judges a thread's accesses only against the synchronization it can see, so the threaded
# libraries under our servers are built with it too, from the Debian sources of the installed
# packages (the exact versions, Debian's patches applied), as Debian builds their shared libraries
# (same sonames, options and symbols): abseil (every absl::Mutex: ours and gRPC's) and gRPC's core
# and C++ libraries (it hands calls between its threads through atomics). The test binaries load
# them through LD_LIBRARY_PATH. apt's state for the source index lives under build-tsan/, the
# system's apt configuration is not touched. Built once per package version (~1 and ~20 minutes).
fetch_source() {  # PACKAGE VERSION ROOT -> ROOT/src/tree
  local package=$1 version=$2 root=$3
  command -v dpkg-source > /dev/null || apt-get install -y dpkg-dev >> "$LOG"
  rm -rf "$root" && mkdir -p "$root/apt/lists/partial" "$root/src" "$root/lib"
  printf 'deb-src http://deb.debian.org/debian bookworm main\n%s\n' \
    'deb-src http://deb.debian.org/debian-security bookworm-security main' > "$root/apt/sources.list"
  local apt=(-o Dir::Etc::SourceList="$root/apt/sources.list" -o Dir::Etc::SourceParts=/dev/null
             -o Dir::State::Lists="$root/apt/lists")
  apt-get -q "${apt[@]}" update >> "$LOG" 2>&1
  (cd "$root/src" && apt-get -q "${apt[@]}" source --download-only "$package=$version" >> "$LOG" 2>&1 &&
     dpkg-source -x ./*.dsc tree >> "$LOG")
}
TSAN_CMAKE=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g"
            -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_CXX_FLAGS=-fsanitize=thread
            -DCMAKE_C_FLAGS=-fsanitize=thread -DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=thread -DBUILD_SHARED_LIBS=ON)
build_tsan_abseil() {
  local root=$1 version
  version=$(dpkg-query -W -f='${source:Version}' 'libabsl[0-9]*' | head -1)
  [[ -n $version ]] || { echo "no libabsl package installed" >&2; return 1; }
  [[ -f $root/lib/.built-$version ]] && return 0
  fetch_source abseil "$version" "$root"
  cmake -S "$root/src/tree" -B "$root/src/tree/build" "${TSAN_CMAKE[@]}" -DCMAKE_CXX_STANDARD=17 \
    -DBUILD_TESTING=OFF -DCMAKE_INSTALL_PREFIX="$root" -DCMAKE_INSTALL_LIBDIR=lib >> "$LOG"
  cmake --build "$root/src/tree/build" -j"${JOBS:-2}" --target install >> "$LOG" 2>&1
  touch "$root/lib/.built-$version"
}
build_tsan_grpc() {
  local root=$1 version
  version=$(dpkg-query -W -f='${source:Version}' 'libgrpc[0-9]*' | head -1)
  [[ -n $version ]] || { echo "no libgrpc package installed" >&2; return 1; }
  [[ -f $root/lib/.built-$version ]] && return 0
  # gRPC's CMake files ask for libprotoc even when no code generator is built.
  dpkg-query -W -f='${Status}' libprotoc-dev 2>/dev/null | grep -q "ok installed" ||
    apt-get install -y libprotoc-dev >> "$LOG"
  fetch_source grpc "$version" "$root"
  local p
  for p in absl cares protobuf re2 ssl zlib; do TSAN_CMAKE+=("-DgRPC_${p^^}_PROVIDER=package"); done
  cmake -S "$root/src/tree" -B "$root/src/tree/build" "${TSAN_CMAKE[@]}" -DgRPC_BUILD_TESTS=OFF \
    -DgRPC_BUILD_CODEGEN=OFF -DgRPC_INSTALL=OFF -DgRPC_BACKWARDS_COMPATIBILITY_MODE=OFF >> "$LOG"
  # libgrpc++_reflection stays Debian's: gRPC defines its target only with the code generators.
  cmake --build "$root/src/tree/build" -j"${JOBS:-2}" --target grpc++ >> "$LOG" 2>&1
  cp -a "$root/src/tree/build/"lib*.so.* "$root/lib/"
  touch "$root/lib/.built-$version"
}
if [[ $KIND == thread ]]; then
  build_tsan_abseil "$(pwd)/$DIR/abseil" || { tail -40 "$LOG"; exit 1; }
  build_tsan_grpc "$(pwd)/$DIR/grpc" || { tail -40 "$LOG"; exit 1; }
  export LD_LIBRARY_PATH="$(pwd)/$DIR/abseil/lib:$(pwd)/$DIR/grpc/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
fi
# -O1 keeps the instrumented tests fast enough. Warnings are the normal build's to judge: with the
# sanitizers GCC 12 warns falsely (maybe-uninitialized inside std::regex and std::function).
cmake -S . -B "$DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DCMAKE_CXX_FLAGS="${EXTRA_FLAGS:-}" \
  -DALTPILOT_SANITIZE="$SAN" -DALTPILOT_BUILD_BENCHMARKS=OFF -DALTPILOT_WERROR=OFF >> "$LOG"
# Test discovery runs each test binary at build time: under the same suppressions.
for target in "${TARGETS[@]}"; do
  TSAN_OPTIONS="suppressions=$(pwd)/tests/tsan.supp" cmake --build "$DIR" -j"${JOBS:-2}" --target "$target" \
    >> "$LOG" 2>&1 || { tail -40 "$LOG"; exit 1; }
done
if [[ $KIND == thread ]]; then
  loaded=$(ldd "$DIR/bin/altpilot")
  for lib in abseil/lib/libabsl_synchronization grpc/lib/libgrpc.so grpc/lib/libgrpc++.so; do
    [[ $loaded == *"$(pwd)/$DIR/$lib"* ]] ||
      { echo "the TSan build does not load $DIR/$lib: what it synchronizes would be invisible" >&2; exit 1; }
  done
fi
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# tests/tsan.supp: reports in libraries linked but not built here (read in docs/reliability.md).
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1:suppressions=$(pwd)/tests/tsan.supp}
cd "$DIR"
ctest -j"${JOBS:-2}" --timeout 1800 --output-on-failure "${TESTS[@]}" "$@" 2>&1 | tee -a "$LOG" | tail -60

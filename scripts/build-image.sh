#!/usr/bin/env bash
# Builds the altpilot image (deploy/docker/Dockerfile) with whichever engine is here.
#   scripts/build-image.sh [--engine docker|podman] [--tag TAG]
# Engine: --engine, else docker when a Docker engine answers, else podman (installed from Debian
# with runc when neither is present). Tags altpilot:TAG (default: the version from CMakeLists.txt
# plus the short commit) and altpilot:latest, which docker-compose.yml and deploy/k8s use.
# Base images: debian:12 and debian:12-slim are pulled when a registry answers; otherwise they are
# made once with debootstrap (minbase, from the Debian mirror apt uses) and imported under both
# names; the root filesystem tarball is kept in ${XDG_CACHE_HOME:-~/.cache}/altpilot/.
# The dashboard is built here (npm) and copied in (DASHBOARD=prebuilt): npm inside a build
# container may not be able to verify the registry's TLS chain. Prints the image's size.
# Podman runs with deploy/podman/containers.conf (runc, no default ulimits), host network.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
ENGINE=""
TAG=""
while (($#)); do
  case "$1" in
    --engine) ENGINE=${2:?--engine docker|podman}; shift 2 ;;
    --tag) TAG=${2:?--tag TAG}; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "unknown argument: $1 (see --help)" >&2; exit 2 ;;
  esac
done
sudo_=""; [[ $(id -u) -eq 0 ]] || sudo_=sudo

if [[ -z $ENGINE ]]; then
  if command -v docker > /dev/null && docker info > /dev/null 2>&1; then ENGINE=docker
  elif command -v podman > /dev/null; then ENGINE=podman
  else
    echo "no container engine: installing Debian's podman and runc"
    $sudo_ apt-get install -y -qq podman runc > /dev/null
    ENGINE=podman
  fi
fi
case "$ENGINE" in
  docker) BUILD=(docker build --network host) ;;
  podman) export CONTAINERS_CONF="$ROOT/deploy/podman/containers.conf"
          command -v runc > /dev/null || $sudo_ apt-get install -y -qq runc > /dev/null
          # The docker format keeps the HEALTHCHECK (OCI images have no field for it).
          BUILD=(podman build --format docker --network host) ;;
  *) echo "unknown engine: $ENGINE (docker or podman)" >&2; exit 2 ;;
esac

VERSION=$(sed -n 's/^project(altpilot VERSION \([0-9.]*\).*/\1/p' CMakeLists.txt)
COMMIT=$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)
[[ -n $TAG ]] || TAG="${VERSION:-0}-${COMMIT}"

have_image() { "$ENGINE" image inspect "$1" > /dev/null 2>&1; }

# debian:12 and debian:12-slim, pulled or made.
base_images() {
  have_image docker.io/library/debian:12 && have_image docker.io/library/debian:12-slim && return 0
  if timeout 120 "$ENGINE" pull docker.io/library/debian:12 > /dev/null 2>&1 &&
     timeout 120 "$ENGINE" pull docker.io/library/debian:12-slim > /dev/null 2>&1; then
    return 0
  fi
  local cache=${XDG_CACHE_HOME:-$HOME/.cache}/altpilot tarball rootfs
  tarball=$cache/debian-12-minbase.tar
  mkdir -p "$cache"
  if [[ ! -s $tarball ]]; then
    echo "no registry answers: making debian:12 with debootstrap (once; kept in $cache)"
    command -v debootstrap > /dev/null || $sudo_ apt-get install -y -qq debootstrap > /dev/null
    local mirror
    mirror=$(apt-get indextargets --format '$(REPO_URI)' 'Created-By: Packages' 2>/dev/null |
             grep -m1 '/debian/$' || echo http://deb.debian.org/debian/)
    rootfs=$(mktemp -d)
    $sudo_ debootstrap --variant=minbase bookworm "$rootfs" "$mirror" > "$cache/debootstrap.log" 2>&1 ||
      { tail -20 "$cache/debootstrap.log"; exit 1; }
    # As Debian's own images: no package lists or caches (every Dockerfile runs apt-get update).
    $sudo_ sh -c "rm -rf '$rootfs'/var/lib/apt/lists/* '$rootfs'/var/cache/apt/*"
    $sudo_ tar -C "$rootfs" -c . > "$tarball.part" && mv "$tarball.part" "$tarball"
    $sudo_ rm -rf "$rootfs"
  fi
  have_image docker.io/library/debian:12 || "$ENGINE" import "$tarball" docker.io/library/debian:12 > /dev/null
  if ! have_image docker.io/library/debian:12-slim; then
    # -slim as Debian makes it: no documentation, manual pages or translations, now or from
    # packages installed later (dpkg path excludes).
    rootfs=$(mktemp -d)
    $sudo_ tar -C "$rootfs" -xf "$tarball"
    $sudo_ sh -c "rm -rf '$rootfs'/var/lib/apt/lists/* '$rootfs'/var/cache/apt/* '$rootfs'/usr/share/man/* \
                  '$rootfs'/usr/share/info/* '$rootfs'/usr/share/locale/* &&
                  find '$rootfs'/usr/share/doc -mindepth 1 ! -name copyright ! -type d -delete &&
                  printf '%s\n' 'path-exclude /usr/share/doc/*' 'path-include /usr/share/doc/*/copyright' \
                    'path-exclude /usr/share/man/*' 'path-exclude /usr/share/info/*' \
                    'path-exclude /usr/share/locale/*' > '$rootfs'/etc/dpkg/dpkg.cfg.d/slim"
    $sudo_ tar -C "$rootfs" -c . | "$ENGINE" import - docker.io/library/debian:12-slim > /dev/null
    $sudo_ rm -rf "$rootfs"
  fi
}

dashboard() {
  if ! command -v npm > /dev/null; then
    echo "npm not found: the image is built without the dashboard (scripts/bootstrap.sh deps installs npm)"
    return 1
  fi
  (cd clients/dashboard && { [[ -d node_modules ]] || npm ci --no-audit --no-fund --loglevel=error; } &&
     npm run build --silent)
}

start=$(date +%s)
base_images
DASHBOARD=prebuilt
dashboard || DASHBOARD=build
PULL=(--pull=never); [[ $ENGINE == docker ]] && PULL=()
"${BUILD[@]}" "${PULL[@]}" -f deploy/docker/Dockerfile \
  --build-arg DASHBOARD="$DASHBOARD" --build-arg VERSION="$VERSION" --build-arg COMMIT="$COMMIT" \
  --build-arg CREATED="$(date -u +%Y-%m-%dT%H:%M:%SZ)" \
  -t "altpilot:$TAG" -t altpilot:latest .
size=$("$ENGINE" image inspect --format '{{.Size}}' "altpilot:$TAG")
echo "built altpilot:$TAG (also altpilot:latest) with $ENGINE in $(( $(date +%s) - start )) s;" \
     "size $(( size / 1000000 )) MB"

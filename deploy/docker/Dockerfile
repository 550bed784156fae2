# syntax=docker/dockerfile:1
# altpilot: one image, every service (`altpilot serve <name>` / `altpilot up`), built on Debian 12,
# run on Debian 12 slim. The runtime stage carries the stripped binary, the shared libraries it
# links (resolved by ldd in the build stage, so the slim image needs no -dev packages; glibc is the
# base image's own), WordNet's data and the built dashboard.
#   scripts/build-image.sh                     (docker or podman; tags altpilot:VERSION and :latest)
#   docker build -f deploy/docker/Dockerfile -t altpilot:latest .
# DASHBOARD=prebuilt takes clients/dashboard/dist from the build context (built outside, for a
# build where npm cannot reach the registry); DASHBOARD=build runs npm inside.
FROM debian:12 AS build
ARG DASHBOARD=build
WORKDIR /src
# The packages first, in a layer of their own: a source change does not install them again.
COPY scripts/bootstrap.sh scripts/
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive ALTPILOT_WITHOUT_NPM=$([ "$DASHBOARD" = prebuilt ] && echo 1 || echo 0) \
    scripts/bootstrap.sh deps
COPY . .
RUN cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release -DALTPILOT_BUILD_TESTS=OFF -DALTPILOT_BUILD_BENCHMARKS=OFF \
      -DALTPILOT_DASHBOARD_DIR=/opt/altpilot/dashboard \
 && cmake --build /build -j"$(nproc)" --target altpilot \
 && if [ "$DASHBOARD" = build ]; then \
      cmake --build /build --target dashboard || echo "npm failed: the dashboard is not in the image"; fi \
 && mkdir -p /out/bin /out/lib /out/share /out/dashboard \
 && strip -o /out/bin/altpilot /build/bin/altpilot \
 && ldd /build/bin/altpilot | awk '/=> \// {print $3}' \
    | grep -v -E '/(libc|libm|libdl|libpthread|librt|libresolv)\.so' | xargs -I{} cp -L {} /out/lib/ \
 && strip --strip-unneeded /out/lib/* \
 && cp -r /usr/share/wordnet /out/share/wordnet \
 && (cp -r clients/dashboard/dist/. /out/dashboard/ 2>/dev/null || true)

FROM debian:12-slim AS runtime
ARG VERSION=dev
ARG COMMIT=unknown
ARG CREATED=unknown
# useradd --no-log-init: with a high uid /var/log/lastlog becomes a sparse file a layer stores whole.
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends ca-certificates \
 && apt-get clean && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin \
 && useradd --system --no-log-init --uid 10001 --home-dir /var/lib/altpilot altpilot \
 && mkdir -p /var/lib/altpilot && chown altpilot /var/lib/altpilot
COPY --from=build /out/bin/altpilot /usr/local/bin/altpilot
COPY --from=build /out/lib/ /opt/altpilot/lib/
COPY --from=build /out/share/wordnet /usr/share/wordnet
COPY --from=build /out/dashboard /opt/altpilot/dashboard
ENV LD_LIBRARY_PATH=/opt/altpilot/lib \
    ALTPILOT_SERVING_FILE=/tmp/altpilot-serving.json
USER altpilot
WORKDIR /var/lib/altpilot
# `altpilot up` writes what it serves to $ALTPILOT_SERVING_FILE; `altpilot health` checks the gRPC
# health of each of those services (and the REST API's /v1/healthz) with the same TLS settings.
HEALTHCHECK --interval=15s --timeout=10s --start-period=60s --retries=3 CMD ["/usr/local/bin/altpilot", "health"]
ENTRYPOINT ["/usr/local/bin/altpilot"]
CMD ["--help"]
# Last: the build time changes every build, and nothing after it is rebuilt for it.
LABEL org.opencontainers.image.title="altpilot" \
      org.opencontainers.image.description="Autonomous navigation on OpenStreetMap with language landmarks: every service in one image" \
      org.opencontainers.image.version="$VERSION" \
      org.opencontainers.image.revision="$COMMIT" \
      org.opencontainers.image.created="$CREATED"

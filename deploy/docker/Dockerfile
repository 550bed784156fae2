# syntax=docker/dockerfile:1
# altpilot: one image, every service (`altpilot serve <name>` / `altpilot up`), built on Debian 12,
# run on Debian 12 slim. The runtime stage carries the binary, the shared libraries it links
# (resolved by ldd in the build stage, so the slim image needs no -dev packages), WordNet's data
# and the built dashboard.   docker build -f deploy/docker/Dockerfile -t altpilot .
FROM debian:12 AS build
WORKDIR /src
COPY . .
RUN apt-get update -qq && DEBIAN_FRONTEND=noninteractive scripts/bootstrap.sh deps \
 && cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release -DALTPILOT_BUILD_TESTS=OFF \
 && cmake --build /build -j"$(nproc)" --target altpilot \
 && (cmake --build /build --target dashboard || echo "no npm: the dashboard is not in the image") \
 && mkdir -p /out/bin /out/lib /out/share \
 && cp /build/bin/altpilot /out/bin/ \
 && ldd /build/bin/altpilot | awk '/=> \// {print $3}' | xargs -I{} cp -L {} /out/lib/ \
 && cp -r /usr/share/wordnet /out/share/wordnet \
 && mkdir -p /out/dashboard && (cp -r clients/dashboard/dist/. /out/dashboard/ 2>/dev/null || true)

FROM debian:12-slim AS runtime
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends ca-certificates \
 && rm -rf /var/lib/apt/lists/* && useradd --system --uid 10001 altpilot
COPY --from=build /out/bin/altpilot /usr/local/bin/altpilot
COPY --from=build /out/lib/ /opt/altpilot/lib/
COPY --from=build /out/share/wordnet /usr/share/wordnet
COPY --from=build /out/dashboard /opt/altpilot/dashboard
ENV LD_LIBRARY_PATH=/opt/altpilot/lib
USER altpilot
WORKDIR /var/lib/altpilot
ENTRYPOINT ["/usr/local/bin/altpilot"]
CMD ["--help"]

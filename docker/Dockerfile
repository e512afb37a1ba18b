# Lookout in a container: Debian 12, built from source in one stage, run as a non-root
# user in a slim second stage. Both stages install from scripts/debian-packages.txt, the
# list scripts/run and scripts/test use.
#
#   docker build -f docker/Dockerfile -t lookout .
#   docker run -p 8080:8080 -v lookout-data:/data lookout
#
# Not built in our CI: the development machines have no Docker engine (see README).

FROM debian:12-slim AS build
WORKDIR /src
COPY scripts/debian-packages.txt scripts/debian-packages.txt
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      $(awk '$1 == "build" {print $2}' scripts/debian-packages.txt) \
 && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DLOOKOUT_BUILD_TESTS=OFF -DLOOKOUT_BUILD_BENCH=OFF \
 && cmake --build build -j "$(nproc)" --target lookout

FROM debian:12-slim
COPY scripts/debian-packages.txt /tmp/debian-packages.txt
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      $(awk '$1 == "runtime" {print $2}' /tmp/debian-packages.txt) \
 && rm -rf /var/lib/apt/lists/* /tmp/debian-packages.txt \
 && useradd --system --uid 10001 --home-dir /data --shell /usr/sbin/nologin lookout \
 && mkdir -p /data && chown lookout:lookout /data
COPY --from=build /src/build/lookout /usr/local/bin/lookout
USER lookout
VOLUME ["/data"]
EXPOSE 8080
ENV LOOKOUT_HOST=0.0.0.0 LOOKOUT_PORT=8080 LOOKOUT_DB=/data/lookout.db
HEALTHCHECK --interval=30s --timeout=3s --start-period=10s --retries=3 \
  CMD curl -fsS http://127.0.0.1:8080/v1/health || exit 1
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/local/bin/lookout", "serve"]

# svr-server image (CPU backend): a multi-stage build on Debian 12.
#   build stage:   Debian's -dev packages (scripts/install-deps.sh build), svr-server and
#                  svr-preprocess in Release without CUDA, and the sample dataset /data/phantom
#                  (or, with --build-arg SAMPLE=cranium, the real head CT from Debian's archive).
#   runtime stage: only the shared libraries the two binaries load, the binaries, web/ and the
#                  dataset; runs as user svr (uid 10001), health check on GET /healthz.
# Build (docker/build-image.sh does all of it on a machine that reaches no image registry):
#   docker build --network host --build-arg BASE=svr-base:bookworm -f docker/Dockerfile -t svr:latest .
# Run (host networking only: never Docker's default bridge):
#   docker run -d --network host -e SVR_LISTEN=127.0.0.1:8081 svr:latest [svr-server options...]
# SVR_LISTEN (default 127.0.0.1:8080) is the address the server and the health check use; the
# container's arguments are appended to `svr-server --data /data --web /srv/svr/web --listen
# $SVR_LISTEN`, e.g. `--token T --concurrent-frames 2`. Mount other datasets over /data (read-only).
ARG BASE=debian:bookworm

FROM ${BASE} AS build
LABEL svr.stage=build
WORKDIR /src
COPY scripts/install-deps.sh scripts/
RUN scripts/install-deps.sh build && rm -rf /var/lib/apt/lists/*
# Only what the two programs are built from, so edits to tests, docs or web reuse the compile layer.
COPY CMakeLists.txt CMakePresets.json ./
COPY cmake/ cmake/
COPY common/ common/
COPY preprocess/ preprocess/
COPY server/ server/
COPY client/ client/
RUN cmake --preset ci -DSVR_ENABLE_CUDA=OFF -DSVR_BUILD_TESTS=OFF -DSVR_BUILD_BENCH=OFF >/dev/null && \
    cmake --build build -j"$(nproc)" --target svr-server svr-preprocess && \
    strip build/bin/svr-server build/bin/svr-preprocess
# The sample (declared here, so that changing it reuses the compile layers above):
# phantom: a generated CT phantom (no download); cranium: the head CT of scripts/fetch-samples.sh
ARG SAMPLE=phantom
ARG PHANTOM=phantom:ct:128x128x96
COPY scripts/fetch-samples.sh scripts/
RUN set -e; mkdir -p /data; \
    if [ "$SAMPLE" = cranium ]; then \
        scripts/fetch-samples.sh /tmp/samples && \
        build/bin/svr-preprocess build /tmp/samples/cranium.nhdr -o /data/cranium --quiet; \
    else \
        build/bin/svr-preprocess build "$PHANTOM" -o /data/phantom --quiet; \
    fi; \
    rm -rf /tmp/samples .cache

FROM ${BASE}
LABEL svr.stage=runtime
# The shared libraries of `ldd svr-server svr-preprocess` (libstdc++6, libgcc-s1, zlib1g are in
# every Debian base already); Boost (Beast/Asio) and nlohmann-json are header-only.
RUN apt-get update -qq && \
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
        libdb5.3++ liblzo2-2 libturbojpeg0 libpng16-16 zlib1g libstdc++6 >/dev/null && \
    apt-get clean && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /var/log/apt /var/log/dpkg.log && \
    useradd --system --uid 10001 --user-group --no-create-home --home-dir /nonexistent \
            --shell /usr/sbin/nologin svr
COPY --from=build /src/build/bin/svr-server /src/build/bin/svr-preprocess /usr/local/bin/
COPY docker/entrypoint.sh /usr/local/bin/svr-entrypoint
COPY docker/healthcheck.sh /usr/local/bin/svr-healthcheck
COPY web/ /srv/svr/web/
# Datasets are read-only directories: owned by root, readable by the server's user.
COPY --from=build /data/ /data/
ENV SVR_LISTEN=127.0.0.1:8080 SVR_DATA=/data SVR_WEB=/srv/svr/web SVR_PROGRESS=0
USER svr:svr
EXPOSE 8080
HEALTHCHECK --interval=15s --timeout=5s --start-period=20s --retries=3 CMD ["/usr/local/bin/svr-healthcheck"]
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/local/bin/svr-entrypoint"]
CMD []

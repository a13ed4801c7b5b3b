# adaptarm image: every process verb (`adaptarm plant|controller|supervisor|record|...`).
#   DOCKER_BUILDKIT=1 docker-compose -f docker/compose.yaml build      (context: the repository root, .dockerignore)
# Needs BuildKit (its cache and bind mounts below): docker.io 20.10's `docker build` with
# DOCKER_BUILDKIT=1, or Docker 23+ (buildx, BuildKit by default). No `# syntax=` line: the daemon's
# built-in Dockerfile frontend, so the build needs no registry. The classic builder stops at the
# first RUN --mount ("the --mount option requires BuildKit").
# Build stage: tools/setup.sh installs the Debian packages that building and packaging need (its
# build set: no test, benchmark or deployment tools), then builds through ccache, whose directory
# is a BuildKit cache mount: it outlives the layer, so after a source edit only the edited
# translation units compile again (the build tree itself is fresh each time); cpack makes the
# adaptarm .deb (docs/install.md). Runtime stage: the runtime libraries its Depends name
# (dpkg-shlibdeps) in a layer made from that list alone, then the package itself.
# The live page (web/) is bundled on the host, not here: npm in the image would need Node and
# npm in the build stage (minutes of apt) and the npm registry from inside the build. The host
# tree's bundle, build/web/dist (cmake --build build --target adaptarm_web; .dockerignore lets
# it into the context), goes into the package when present (ADAPTARM_WEB_PREBUILT); without it
# the bridge serves the protocol only and says so.
FROM debian:bookworm AS build
ARG JOBS=2
WORKDIR /src
# The packages in a layer of their own, from the package list alone: a source edit keeps it.
COPY tools/setup.sh tools/setup.sh
RUN tools/setup.sh --packages build --no-build && rm -rf /var/lib/apt/lists/*
# The context has no .git: --build-arg GIT_DESCRIBE=$(git describe --tags --always --dirty) puts
# it into `adaptarm --version`.
ARG GIT_DESCRIBE=""
COPY . .
# The `demo` preset (CMakePresets.json): no tests or benchmarks, and no debug info, which cpack
# strips anyway (-O2 as RelWithDebInfo: the same code as the test tree's). The build tree goes at
# the end: the compiler cache holds what a rebuild reuses, and the stage keeps only /out.
RUN --mount=type=cache,id=adaptarm-ccache,target=/ccache \
    web="" \
 && if [ -f build/web/dist/index.html ]; then mv build/web/dist /web && web=-DADAPTARM_WEB_PREBUILT=/web; \
    else echo "image: no build/web/dist in the context: the image's bridge serves no live page"; fi \
 && rm -rf build \
 && export CCACHE_DIR=/ccache CCACHE_MAXSIZE=2G \
 && ccache --zero-stats >/dev/null \
 && BUILD_DIR=build JOBS=${JOBS} \
      CMAKE_ARGS="-DADAPTARM_GIT_DESCRIBE=${GIT_DESCRIBE} $web -DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache" \
      tools/setup.sh --packages build --preset demo \
 && ccache --show-stats | sed -n -E '/Hits|Misses|Cache size/p' \
 && cd build && cpack -G DEB && mkdir /out && cp adaptarm_*.deb /out/adaptarm.deb \
 && dpkg-deb --field /out/adaptarm.deb Depends | tee /out/depends \
 && tr ',' '\n' < /out/depends | sed 's/|.*//; s/(.*)//; s/ //g' | grep . > /out/runtime-packages \
 && (dpkg-deb --contents /out/adaptarm.deb | grep -F ./usr/share/adaptarm/web/ || true) \
 && cd / && rm -rf /src/build /web

FROM debian:bookworm AS runtime
# The runtime libraries first, from the package's dependency list alone (first alternative of
# each, versions checked by dpkg below): BuildKit keys this layer on the mounted file's content, so
# a source edit that keeps the list keeps the layer and its download. Both are bind mounts from the
# build stage, so the .deb is in no layer of the image.
RUN --mount=type=bind,from=build,source=/out/runtime-packages,target=/tmp/runtime-packages \
    apt-get update \
 && DEBIAN_FRONTEND=noninteractive xargs -a /tmp/runtime-packages apt-get install -y --no-install-recommends \
 && rm -rf /var/lib/apt/lists/*
RUN --mount=type=bind,from=build,source=/out/adaptarm.deb,target=/tmp/adaptarm.deb \
    dpkg -i /tmp/adaptarm.deb
# Same layout as the repository, so relative paths in compose.yaml and
# config/stacks/compose_mirror.yaml mean the same file in a container and on a host.
WORKDIR /opt/adaptarm
RUN ln -s /usr/share/adaptarm/config config \
 && useradd --system --uid 10001 --home-dir /opt/adaptarm --shell /usr/sbin/nologin adaptarm \
 && mkdir recordings && chown adaptarm:adaptarm recordings
USER adaptarm
VOLUME /opt/adaptarm/recordings
ENTRYPOINT ["adaptarm"]
CMD ["--help"]

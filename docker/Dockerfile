# adaptarm image: every process verb (`adaptarm plant|controller|supervisor|record|...`).
#   docker-compose -f docker/compose.yaml build      (context: the repository root, .dockerignore)
# Build stage: tools/setup.sh installs the Debian packages that building and packaging need (its
# build set: no test, benchmark or deployment tools), then builds; cpack makes the adaptarm .deb
# (docs/install.md). Runtime stage: apt installs that package, which pulls in the runtime
# libraries its Depends name (dpkg-shlibdeps).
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
# No tests or benchmarks in the image.
RUN web="" \
 && if [ -f build/web/dist/index.html ]; then mv build/web/dist /web && web=-DADAPTARM_WEB_PREBUILT=/web; \
    else echo "image: no build/web/dist in the context: the image's bridge serves no live page"; fi \
 && rm -rf build \
 && BUILD_DIR=build JOBS=${JOBS} \
      CMAKE_ARGS="-DADAPTARM_BUILD_TESTS=OFF -DADAPTARM_BUILD_BENCH=OFF -DADAPTARM_GIT_DESCRIBE=${GIT_DESCRIBE} $web" \
      tools/setup.sh --packages build \
 && cd build && cpack -G DEB && mkdir /out && cp adaptarm_*.deb /out/adaptarm.deb \
 && dpkg-deb --field /out/adaptarm.deb Depends \
 && (dpkg-deb --contents /out/adaptarm.deb | grep -F ./usr/share/adaptarm/web/ || true)

FROM debian:bookworm AS runtime
COPY --from=build /out/adaptarm.deb /tmp/adaptarm.deb
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends /tmp/adaptarm.deb \
 && rm -rf /var/lib/apt/lists/* /tmp/adaptarm.deb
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

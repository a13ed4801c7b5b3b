# adaptarm image: every process verb (`adaptarm plant|controller|supervisor|record|...`).
#   docker-compose -f docker/compose.yaml build      (context: the repository root)
# Build stage: tools/setup.sh installs exactly the Debian packages a developer machine gets, then
# builds. Runtime stage: only the shared libraries the executables load, the executables, config/.
FROM debian:bookworm AS build
ARG JOBS=2
WORKDIR /src
COPY . .
# No tests or benchmarks in the image; a fresh build dir whatever the context holds.
RUN rm -rf build && BUILD_DIR=build JOBS=${JOBS} \
      CMAKE_ARGS="-DADAPTARM_BUILD_TESTS=OFF -DADAPTARM_BUILD_BENCH=OFF" tools/setup.sh
# The runtime packages are whatever owns the libraries the executables link (so this list never
# drifts from the build), plus libddsc0debian's DDS Security plugins, which are dlopen()ed.
RUN mkdir -p /out/bin && cp build/cli/adaptarm build/cli/adaptarm-* /out/bin/ \
 && for exe in /out/bin/*; do ldd "$exe"; done | awk '$3 ~ /^\// {print $3}' | sort -u \
    | while read -r lib; do dpkg -S "$lib" 2>/dev/null || dpkg -S "$(realpath "$lib")" 2>/dev/null \
                                                    || dpkg -S "${lib#/usr}" 2>/dev/null; done \
    | cut -d: -f1 | sort -u > /out/runtime-packages \
 && echo libddsc0debian >> /out/runtime-packages \
 && cat /out/runtime-packages

FROM debian:bookworm AS runtime
COPY --from=build /out/runtime-packages /tmp/runtime-packages
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $(cat /tmp/runtime-packages) \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages
COPY --from=build /out/bin/ /usr/local/bin/
# Same layout as the repository, so relative paths in compose.yaml and
# config/stacks/compose_mirror.yaml mean the same file in a container and on a host.
WORKDIR /opt/adaptarm
COPY config/ config/
RUN useradd --system --uid 10001 --home-dir /opt/adaptarm --shell /usr/sbin/nologin adaptarm \
 && mkdir recordings && chown adaptarm:adaptarm recordings
USER adaptarm
VOLUME /opt/adaptarm/recordings
ENTRYPOINT ["adaptarm"]
CMD ["--help"]

# The fleet's image, in two stages from Debian 12: `build` installs the -dev packages with
# deploy/setup.sh and builds the executables; `runtime` holds only those executables, the
# shared libraries they link (found with ldd, installed as Debian packages), the map, the
# dialog's intent model and the DDS profiles. deploy/compose.yaml runs it; build it from the repository root:
#   docker build -f deploy/Dockerfile -t cobot-fleet .

FROM debian:bookworm AS build
COPY deploy/setup.sh /cobot/deploy/setup.sh
RUN /cobot/deploy/setup.sh && rm -rf /var/lib/apt/lists/*
# Sources only (never a build tree); the compiled-in default paths of the map and the DDS
# profiles point into /cobot/deploy, which the runtime stage keeps at the same place.
COPY CMakeLists.txt /cobot/
COPY cmake /cobot/cmake
COPY idl /cobot/idl
COPY common /cobot/common
COPY server /cobot/server
COPY robot /cobot/robot
COPY sim /cobot/sim
COPY deploy /cobot/deploy
COPY tests /cobot/tests
COPY benchmarks /cobot/benchmarks
RUN cmake -S /cobot -B /cobot/build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
 && cmake --build /cobot/build --parallel "$(nproc)" \
      --target cobot-server cobotctl cobot-sim cobot-robot cobot-launch cobot-discovery cobot-web \
 && mkdir -p /out/bin \
 && install -s /cobot/build/bin/* /out/bin/
# The Debian packages that ship the libraries the executables load.
RUN ldd /out/bin/* | awk '$2 == "=>" && $3 ~ /^\// {print $3}' | sort -u \
  | while read -r lib; do dpkg -S "*/$(basename "$(dirname "$lib")")/$(basename "$lib")" | cut -d: -f1; done \
  | tr ', ' '\n\n' | grep -v '^$' | sort -u > /out/runtime-packages \
 && cat /out/runtime-packages

FROM debian:bookworm AS runtime
COPY --from=build /out/runtime-packages /tmp/runtime-packages
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $(cat /tmp/runtime-packages) \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages
COPY --from=build /out/bin/ /usr/local/bin/
COPY --from=build /cobot/deploy/maps /cobot/deploy/maps
# The dialog's intent model, trained by the build, at its compiled-in default path.
COPY --from=build /cobot/build/share /cobot/build/share
COPY --from=build /cobot/deploy/dds /cobot/deploy/dds
COPY --from=build /cobot/deploy/fleet /cobot/deploy/fleet
COPY --from=build /cobot/server/web/static /cobot/server/web/static
RUN useradd --create-home --uid 1000 cobot && mkdir -p /data && chown cobot /data
USER cobot
ENV COBOT_DATA_DIR=/data COBOT_DDS_PROFILE=udp
VOLUME /data
WORKDIR /data
CMD ["cobot-server", "--profile", "udp", "--data-dir", "/data/server"]

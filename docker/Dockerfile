# swarmfield image: one `swarm` executable (agent, supervisor, record, ...) plus scenarios and the
# DDS network configurations. Build from the repository root:
#   docker build -f docker/Dockerfile -t swarmfield .
# (docker/compose.yaml does this for you; see docs/deploy.md.)

# ---- build stage: the project's own setup script, then the default preset -----------------------
FROM debian:12 AS build
WORKDIR /src
# Only the setup script first: the package layer is rebuilt only when the package list changes.
COPY scripts/setup.sh scripts/setup.sh
RUN scripts/setup.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN rm -rf build \
 && cmake --preset default -DSWARM_BUILD_TESTS=OFF -DSWARM_BUILD_BENCHMARKS=OFF \
 && cmake --build --preset default --target swarm \
 && mkdir -p /stage/bin /stage/share/qos \
 && cp build/bin/swarm /usr/bin/fast-discovery-server /stage/bin/ \
 && cp -r scenarios /stage/share/scenarios && cp qos/*.xml /stage/share/qos/ \
 && docker/runtime-packages.sh /stage/bin/swarm /stage/bin/fast-discovery-server \
      > /stage/runtime-packages.txt

# ---- runtime stage: shared libraries only (no compilers, no -dev packages) ----------------------
FROM debian:12 AS runtime
COPY --from=build /stage/runtime-packages.txt /tmp/runtime-packages.txt
# iproute2: the entrypoint reads the container's address; tini reaps and forwards signals.
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      $(cat /tmp/runtime-packages.txt) iproute2 tini \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages.txt
COPY --from=build /stage/bin/ /usr/local/bin/
WORKDIR /opt/swarmfield
COPY --from=build /stage/share/ ./
COPY scripts/dds-netconfig.sh docker/entrypoint.sh /usr/local/bin/
# DDS backends read their network XML from here; the entrypoint writes the container's own.
ENV SWARM_DDS_CONFIG_DIR=/run/swarm/dds
ENTRYPOINT ["/usr/bin/tini", "--", "/usr/local/bin/entrypoint.sh"]
CMD ["agent"]

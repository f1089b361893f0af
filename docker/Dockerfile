# swarmfield image: one `swarm` executable (agent, supervisor, record, ...) plus scenarios and the
# DDS network configurations. Build from the repository root:
#   docker build --network host -f docker/Dockerfile -t swarmfield .
# (docker/compose.yaml does this for you; see docs/deploy.md. Without a registry, make the
# debian:12 base image first: docker/make-base-image.sh.)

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
 && docker/stage.sh build/bin /stage

# ---- runtime stage: shared libraries only (no compilers, no -dev packages) ----------------------
# docker/Dockerfile.prebuilt is this stage with the files from a directory docker/stage.sh filled
# instead of from /stage (deploy_dockerfile_lint checks that the two stay the same).
FROM debian:12 AS runtime
COPY --from=build /stage/runtime-packages.txt /stage/runtime-install.sh /tmp/
RUN /tmp/runtime-install.sh /tmp/runtime-packages.txt && rm /tmp/runtime-*
COPY --from=build /stage/bin/ /usr/local/bin/
WORKDIR /opt/swarmfield
COPY --from=build /stage/share/ ./
COPY --from=build /stage/entrypoint.sh /stage/dds-netconfig.sh /usr/local/bin/
# DDS backends read their network XML from here; the entrypoint writes the container's own.
ENV SWARM_DDS_CONFIG_DIR=/run/swarm/dds
ENTRYPOINT ["/usr/bin/tini", "--", "/usr/local/bin/entrypoint.sh"]
CMD ["agent"]

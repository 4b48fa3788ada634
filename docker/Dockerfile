# mpbench server image: Debian bookworm, the project's own setup and build scripts, and
# `mpbench serve` as the entry point. The results database lives on the /data volume.
#   docker build -f docker/Dockerfile -t mpbench .
#   docker run -p 8080:8080 -v mpbench-data:/data mpbench
FROM debian:bookworm

ENV DEBIAN_FRONTEND=noninteractive
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends ca-certificates sudo \
    && rm -rf /var/lib/apt/lists/*

WORKDIR /opt/mpbench
COPY . .
# The same two scripts as the README and CI: Debian packages + web/node_modules, then build/.
# (setup.sh installs liboctomap-dev and python3-sklearn, for the studies' fANOVA importances, among
# the rest; the test scans are not needed in the image.)
RUN MPBENCH_SKIP_SCANS=1 bash scripts/setup.sh && bash scripts/build.sh && rm -rf /var/lib/apt/lists/*

VOLUME /data
EXPOSE 8080
# --host 0.0.0.0: inside a container loopback is unreachable from the host; publish the port
# (or put a reverse proxy in front) to choose who can reach it. Add --token-file for writes.
ENTRYPOINT ["/opt/mpbench/build/mpbench", "serve", "--host", "0.0.0.0", "--port", "8080", \
            "--db", "/data/mpbench.db", "--web", "/opt/mpbench/web"]

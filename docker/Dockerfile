# bagpick on Debian 12 with Debian's own ROS 1 packages (no ROS apt repository).
# The image runs the very same install script as `make setup` on a host, so the two
# cannot drift. Build from the repository root:
#   docker build -f docker/Dockerfile -t bagpick .
#   docker run --rm -v /path/to/shared/data/real:/data/real:ro -e BAGPICK_REAL_DATA=/data/real bagpick make test
FROM debian:bookworm

ENV DEBIAN_FRONTEND=noninteractive LANG=C.UTF-8
RUN apt-get update -q && apt-get install -y -q --no-install-recommends make ca-certificates git \
    && rm -rf /var/lib/apt/lists/*

WORKDIR /bagpick
# Dependencies first, so a source change does not reinstall them.
COPY docker/ docker/
RUN ./docker/install_deps.sh && rm -rf /var/lib/apt/lists/*

COPY . .
RUN make build
CMD ["make", "demo"]

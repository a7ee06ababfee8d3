# barn-gym images: a builder that runs the project's own set-up and build, a slim server
# runtime, and a trainer with the barn_gym wheel and its [train] extra.
#
#   docker build -f docker/Dockerfile --target server -t barn-gym-server .
#   docker build -f docker/Dockerfile --target trainer -t barn-gym-trainer .
#   # BARN worlds baked in (else mount them at /data/barn):
#   docker build -f docker/Dockerfile --target server --build-context barn=/path/to/barn .
#
# Debian 12 is pinned by its point release; the runtime packages are the libraries the
# binaries link (ldd build/bin/barn-server on Debian 12).

# The BARN dataset: empty unless --build-context barn=DIR replaces this stage.
FROM scratch AS barn

FROM debian:12.11-slim AS builder
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      ca-certificates make sudo python3 python3-venv python3-pip \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
# The project's own set-up (system packages, the Python venv) and release build.
RUN ./scripts/setup.sh \
 && cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DBARN_BUILD_TESTS=OFF -DBARN_BUILD_BENCHMARKS=OFF \
 && cmake --build build -j "$(nproc)" --target barn-server barn-eval barn-worlds \
 && .venv/bin/python -m pip wheel --no-deps -w /wheels ./client_py

FROM debian:12.11-slim AS server
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libbox2d2 libfmt9 libpng16-16 libspdlog1.10 libstdc++6 libtinyxml2-9 libzmq5 zlib1g \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --create-home --uid 10001 barn
COPY --from=builder /src/build/bin/barn-server /src/build/bin/barn-eval /src/build/bin/barn-worlds /usr/local/bin/
COPY --from=barn / /data/barn/
ENV BARN_DATA_DIR=/data/barn
USER 10001
WORKDIR /home/barn
EXPOSE 5555
# Listening is health: the port accepts a connection.
HEALTHCHECK --interval=10s --timeout=3s --start-period=10s --retries=3 \
  CMD ["bash", "-c", "exec 3<>/dev/tcp/127.0.0.1/5555"]
ENTRYPOINT ["barn-server"]
# A public bind needs CURVE keys (see docker/compose.yaml), or --insecure-public-bind.
CMD ["--bind", "tcp://0.0.0.0:5555", "--curve-secret-key", "/run/secrets/curve_server_secret", \
     "--curve-authorized-keys", "/run/secrets/curve_client_public"]

FROM server AS trainer
USER 0
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends python3 python3-venv \
 && rm -rf /var/lib/apt/lists/*
COPY --from=builder /wheels /wheels
COPY --from=builder /src/tests/python/requirements.txt /wheels/requirements.txt
# The pinned training stack (torch's CPU build), then the client without further deps.
RUN python3 -m venv /opt/barn \
 && /opt/barn/bin/pip install --no-cache-dir -r /wheels/requirements.txt \
 && /opt/barn/bin/pip install --no-cache-dir --no-deps /wheels/barn_gym-*.whl
ENV PATH=/opt/barn/bin:$PATH
USER 10001
HEALTHCHECK NONE
ENTRYPOINT ["python", "-m", "barn_gym.train"]
CMD ["--face", "tuning", "--steps", "1500", "--envs", "4", "--out", "/out/train"]

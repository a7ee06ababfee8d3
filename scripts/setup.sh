#!/usr/bin/env bash
# One-time (and idempotent) set-up on a fresh Debian 12/13 machine: the system packages the
# C++ build needs, and the Python virtual environment .venv for the client and the tests.
# Quick when everything is already there: it only calls apt-get or pip for what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libbox2d-dev cppzmq-dev libzmq3-dev libmsgpack-cxx-dev libboost-dev
  libspdlog-dev libfmt-dev libgtest-dev libgmock-dev libbenchmark-dev
  libtinyxml2-dev zlib1g-dev libpng-dev nlohmann-json3-dev libcli11-dev clang-format clang
  python3 python3-venv python3-pip
)
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# libFuzzer (make fuzz) ships in clang's runtime package, named after its major version.
clang_major=$(clang --version | sed -n 's/.*clang version \([0-9]*\).*/\1/p' | head -n 1)
runtime="libclang-rt-${clang_major}-dev"
if ! dpkg-query -W -f='${Status}' "$runtime" 2>/dev/null | grep -q "install ok installed"; then
  echo "setup: installing $runtime (libFuzzer)"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "$runtime"
fi

# The venv is rebuilt when its requirements change (a stamp records the last install).
python=${PYTHON:-python3}
requirements=tests/python/requirements.txt
if [ ! -x .venv/bin/python ]; then
  echo "setup: creating .venv"
  "$python" -m venv .venv
fi
stamp=.venv/.barn-requirements
if [ ! -f "$stamp" ] || ! cmp -s "$requirements" "$stamp"; then
  echo "setup: installing Python packages into .venv"
  .venv/bin/python -m pip install --quiet --upgrade pip
  .venv/bin/python -m pip install --quiet -r "$requirements"
  cp "$requirements" "$stamp"
fi
# The Compose specification's JSON schema ships inside the docker-compose 1.29.2 wheel: the
# docker/ tests read it from the wheel, which is downloaded, not installed.
if ! ls .venv/wheels/docker_compose-1.29.2-*.whl >/dev/null 2>&1; then
  echo "setup: downloading the docker-compose wheel (for the Compose schema)"
  .venv/bin/python -m pip download --quiet --no-deps -d .venv/wheels docker-compose==1.29.2
fi
# The client package, editable, so that the venv runs the checkout's barn_gym and finds the
# barn-server built beside it (build/bin). Its pinned dependencies are already there.
if ! .venv/bin/python -c "import barn_gym" 2>/dev/null; then
  echo "setup: installing the barn_gym client (client_py/) into .venv"
  .venv/bin/python -m pip install --quiet --no-deps -e ./client_py
fi
echo "setup: ok"

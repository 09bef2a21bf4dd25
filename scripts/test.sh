#!/usr/bin/env bash
# The whole test suite, as CI runs it: unit, integration (GPU ones included) and documentation
# tests, in release mode. The GPU tests run on any Vulkan adapter; where none is installed
# this script installs lavapipe (Mesa's software Vulkan) first. They fail, never skip, when no
# adapter can be created.
set -euo pipefail
cd "$(dirname "$0")/.."

# What the tests need from Debian: lavapipe when no Vulkan driver is present, and DejaVu Sans
# for the labels of the pictures that tests/plot.rs renders.
packages=()
if ! ls /usr/share/vulkan/icd.d/*.json >/dev/null 2>&1; then packages+=(mesa-vulkan-drivers); fi
if [ ! -e /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf ]; then packages+=(fonts-dejavu-core); fi
if [ ${#packages[@]} -gt 0 ]; then
    echo "scripts/test.sh: installing ${packages[*]}" >&2
    if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${packages[@]}" >/dev/null
fi

cargo test --release --locked "$@"

# The Python package (python/): built into a virtual environment of its own, then its pytest
# tests, which compare it with the binary the Rust tests just built.
venv=target/python-venv
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check maturin numpy scipy pytest "dask[distributed]"
(cd python && CARGO_TARGET_DIR=../target VIRTUAL_ENV="$PWD/../$venv" PATH="$PWD/../$venv/bin:$PATH" \
    maturin develop --release --locked --quiet)
"$venv/bin/python" -m pytest -q python/tests

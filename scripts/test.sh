#!/usr/bin/env bash
# The whole test suite, as CI runs it: unit, integration (GPU ones included) and documentation
# tests, in release mode, then the Python package's tests. The GPU tests run on any Vulkan
# adapter; where none is installed this script installs lavapipe (Mesa's software Vulkan)
# first. They fail, never skip, when no adapter can be created.
set -euo pipefail
cd "$(dirname "$0")/.."

# What the tests need from Debian: lavapipe when no Vulkan driver is present, DejaVu Sans for
# the labels of the pictures that tests/plot.rs renders, and the venv module for the Python
# package's environment.
packages=()
if ! ls /usr/share/vulkan/icd.d/*.json >/dev/null 2>&1; then packages+=(mesa-vulkan-drivers); fi
if [ ! -e /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf ]; then packages+=(fonts-dejavu-core); fi
# Debian's python3 makes virtual environments only with python3-venv (ensurepip).
if ! python3 -c "import ensurepip, venv" >/dev/null 2>&1; then packages+=(python3-venv); fi
if [ ${#packages[@]} -gt 0 ]; then
    echo "scripts/test.sh: installing ${packages[*]}" >&2
    if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${packages[@]}" >/dev/null
fi

# The workspace: the library's tests, and the Python package (python/) built in the same
# resolution of features, so that its build below reuses this build of the library.
cargo test --release --locked --workspace "$@"

# The Python package, installed by the README's command into a virtual environment of its
# own, then its pytest tests, which compare it with the binary the Rust tests just built.
venv=target/python-venv
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
pip=("$venv/bin/python" -m pip --disable-pip-version-check)
"${pip[@]}" install --quiet numpy scipy pytest "dask[distributed]"
# With the library's test hooks, as the Rust tests built it: one build of the library for both
# (a user's `pip install ./python` has no hooks and compiles its own).
MATURIN_PEP517_ARGS="--features test-hooks" "${pip[@]}" install --quiet ./python
"$venv/bin/python" -m pytest -q python/tests

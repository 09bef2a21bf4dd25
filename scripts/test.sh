#!/usr/bin/env bash
# The whole test suite, as CI runs it: unit, integration (GPU ones included) and documentation
# tests, in release mode. The GPU tests run on any Vulkan adapter; where none is installed
# this script installs lavapipe (Mesa's software Vulkan) first. They fail, never skip, when no
# adapter can be created.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! ls /usr/share/vulkan/icd.d/*.json >/dev/null 2>&1; then
    echo "scripts/test.sh: no Vulkan driver found; installing mesa-vulkan-drivers (lavapipe)" >&2
    if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq mesa-vulkan-drivers >/dev/null
fi

cargo test --release --locked "$@"

#!/usr/bin/env bash
# The f64 lanes' NEON path, checked on an x86-64 machine: cross-builds the contract tests for
# aarch64 and runs the lanes' agreement test (every CPU path against the baseline and the
# reference) under qemu. Not part of scripts/test.sh: it installs a cross toolchain and takes
# about six minutes of building.
set -euo pipefail
cd "$(dirname "$0")/.."
rustup target add aarch64-unknown-linux-gnu
if ! command -v aarch64-linux-gnu-gcc >/dev/null || ! command -v qemu-aarch64 >/dev/null; then
    apt-get update -q && apt-get install -y -q gcc-aarch64-linux-gnu libc6-dev-arm64-cross qemu-user
fi
export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER=aarch64-linux-gnu-gcc
export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_RUNNER="qemu-aarch64 -L /usr/aarch64-linux-gnu"
cargo test --release --target aarch64-unknown-linux-gnu --test contract -- the_lanes_agree_at_every_level

#!/usr/bin/env bash
# The whole test suite, as CI runs it: unit, integration and documentation tests, in release
# mode (the f64 reference's clamp checks sample boundaries densely).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --release --locked "$@"

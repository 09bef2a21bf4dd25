#!/usr/bin/env bash
# Regenerates the README's pictures in docs/pictures/ from the presets.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked --quiet
st=target/release/swingtwist
out=docs/pictures
mkdir -p "$out"
for joint in shoulder shoulder-polygon hip; do
    "$st" plot --joint "$joint" -o "$out/$joint.png"
done
"$st" plot --joint shoulder-varying-twist --layers boundary,twist-range,twist-map -o "$out/shoulder-varying-twist.png"
"$st" plot --compare shoulder shoulder-polygon --layers boundary,singularities -o "$out/compare-shoulders.png"
# A motion traced over its joint's limits: the MocapBank clip's left shoulder (examples/mocap-rig.toml).
"$st" plot --trace tests/data/test_mocapbank.bvh --rig examples/mocap-rig.toml --trace-joint LeftShoulder \
    --views front,rear -o "$out/trace-left-shoulder.png"

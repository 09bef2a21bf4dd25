#!/usr/bin/env bash
# The motion benchmark of BENCHMARKS.md: a clip of FRAMES frames (default 1,000,000) made of the
# MocapBank clip's frames repeated, checked, clamped and exported with its four-joint rig on
# each device given (default: cpu reference), timed with peak memory. A benchmark, not a test.
set -euo pipefail
cd "$(dirname "$0")/.."
frames=${FRAMES:-1000000}
devices=${DEVICES:-cpu reference}
cargo build --release --locked --quiet
st=target/release/swingtwist
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
clip="$dir/long.bvh"
awk -v n="$frames" '
    motion { frame[k++] = $0; next }
    /^Frames:/ { print "Frames: " n; next }
    { print }
    /^Frame Time:/ { motion = 1 }
    END { for (i = 0; i < n; i++) print frame[i % k] }
' tests/data/test_mocapbank.bvh > "$clip"
rig=examples/mocap-rig.toml
echo "clip: $frames frames, $(du -h "$clip" | cut -f1); rig: $rig (4 joints)"
for device in $devices; do
    /usr/bin/time -f "motion check --device $device: %e s wall, %M KB peak" \
        "$st" motion check "$clip" --rig "$rig" --device "$device" > /dev/null
done
/usr/bin/time -f "motion clamp --device cpu: %e s wall, %M KB peak" \
    "$st" motion clamp "$clip" --rig "$rig" -o "$dir/clamped.bvh" --device cpu > /dev/null
/usr/bin/time -f "motion export: %e s wall, %M KB peak" \
    "$st" motion export "$clip" --rig "$rig" --joint LeftShoulder -o "$dir/q.npy" > /dev/null

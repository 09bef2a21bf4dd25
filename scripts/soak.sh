#!/usr/bin/env bash
# A long agreement run, not part of CI: `swingtwist stress` (every adversarial family and
# Haar-random samples, each result checked against the f64 reference) for every preset on every
# device, over ROUNDS seeds. It prints one line per run and a total, and exits 1 when any row
# disagrees beyond the contract's bands.
#
#   scripts/soak.sh [SAMPLES_PER_FAMILY] [ROUNDS]     (defaults: 1000000 and 4)
#
# Each run classifies and clamps SAMPLES_PER_FAMILY rows of each family (about fifteen
# families a joint), so the defaults check about 4 × 4 × 3 × 15 × 1e6 ≈ 7e8 orientations.
set -euo pipefail
cd "$(dirname "$0")/.."

samples="${1:-1000000}"
rounds="${2:-4}"
cargo build --release --locked --quiet
bin=target/release/swingtwist
presets=$("$bin" presets | awk '{print $1}')

rows=0
failures=0
start=$(date +%s)
for round in $(seq 1 "$rounds"); do
    for joint in $presets; do
        for device in reference cpu gpu; do
            report=$("$bin" stress --joint "$joint" --samples "$samples" --seed "$round" --device "$device" --json 2>/dev/null || true)
            line=$(python3 -c '
import json, sys
r = json.loads(sys.argv[1])
n = sum(f["samples"] for f in r["families"])
print(n, r["failures"], max(f["max_swing_margin_diff"] for f in r["families"]),
      max(f["max_clamp_diff"] for f in r["families"]), sum(f["non_unique_clamps"] for f in r["families"]))
' "$report") || { echo "soak: $joint on $device (seed $round) gave no report" >&2; exit 1; }
            read -r n bad swing clamp non_unique <<<"$line"
            rows=$((rows + n))
            failures=$((failures + bad))
            printf '%-24s %-9s seed %-3s %12s rows  %6s failures  max Δswing %-10s max Δclamp %-10s second nearest %s\n' \
                "$joint" "$device" "$round" "$n" "$bad" "$swing" "$clamp" "$non_unique"
        done
    done
done
printf 'soak: %s rows, %s failures, %s s\n' "$rows" "$failures" "$(( $(date +%s) - start ))"
[ "$failures" -eq 0 ]

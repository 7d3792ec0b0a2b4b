#!/usr/bin/env bash
# The GPU measurement of issue 19, as one short script for a machine with a GPU (an H100 when one
# is lent): `softbody bench --backend both` at 2^20 … 2^24 particles (2^26 with --big), the CPU's
# rows beside the GPU's, the GPU timed by its own timestamps, the bandwidth each row used. Writes
# bench/results/gpu-<card>-<date>.{json,txt}; prints the table as it goes.
#
#   scripts/gpu-bench.sh [--big]
set -euo pipefail
cd "$(dirname "$0")/.."
sizes=1048576,4194304,16777216
if [[ "${1:-}" == --big ]]; then
  sizes=$sizes,67108864
fi
cargo build --release --locked -p softbody-app
bin=target/release/softbody
card=$(nvidia-smi --query-gpu=name --format=csv,noheader 2>/dev/null | head -1 | tr ' ' '-' || true)
card=${card:-gpu}
out=bench/results/gpu-$card-$(date +%F)
# Few steps: a 2^24 body at 100 steps is 1.7 G particle-steps, under a second on the card; the
# CPU's rows take the longest, so they run on all cores only.
args=(bench --backend both --sizes "$sizes" --modes release,continuous,linear,release-3d,continuous-3d
  --threads "$(nproc)" --repeats 3 --steps 100 --no-render --no-world)
"$bin" "${args[@]}" | tee "$out.txt"
"$bin" "${args[@]}" --json > "$out.json.tmp" && mv "$out.json.tmp" "$out.json"
nvidia-smi --query-gpu=name,memory.total,clocks.max.memory --format=csv >> "$out.txt" 2>/dev/null || true
echo "written: $out.txt $out.json"

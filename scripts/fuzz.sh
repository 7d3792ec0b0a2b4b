#!/usr/bin/env bash
# Fuzzes every reader of user files (outside CI: needs nightly and cargo-fuzz).
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET…]
# Seeds each target's corpus (fuzz/corpus/TARGET, not committed) from scenes/, the blueprints and
# images of the repository and fuzz/seeds/, then runs it on two jobs for the given time. A crash
# is left in fuzz/artifacts/TARGET/: fix it, then keep the input in
# crates/softbody-fuzz/regressions/TARGET/, where the tests replay it.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-300}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scene_json blueprint_text voxel_text outline_json image_bytes)
command -v cargo-fuzz >/dev/null || cargo +nightly install cargo-fuzz --locked
seed() {
  local target=$1; shift
  mkdir -p "fuzz/corpus/$target"
  for f in "$@"; do [ -f "$f" ] && cp "$f" "fuzz/corpus/$target/$(basename "$f")"; done
}
seed scene_json scenes/*.json
seed blueprint_text scenes/blueprints/*.txt fuzz/seeds/blueprint_text/*
seed voxel_text fuzz/seeds/voxel_text/* fuzz/seeds/blueprint_text/*
seed outline_json fuzz/seeds/outline_json/*
# Images: a column count and a threshold byte, then the file.
mkdir -p fuzz/corpus/image_bytes
for f in crates/softbody-app/tests/data/*.png docs/images/3d-glass.png; do
  { printf '\x1e\x80'; cat "$f"; } > "fuzz/corpus/image_bytes/$(basename "$f")"
done
for t in "${targets[@]}"; do
  echo "== $t: $seconds s"
  (cd fuzz && cargo +nightly fuzz run "$t" "corpus/$t" -- -max_total_time="$seconds" \
    -rss_limit_mb=2048 -max_len=262144 -print_final_stats=1 2>&1 | tail -25)
done

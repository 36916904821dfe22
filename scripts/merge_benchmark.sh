#!/usr/bin/env bash
# Times `vfe merge` of 64 shards x 1,000 trials (the scale docs/cluster.md quotes), copying and with
# --virtual. Usage: scripts/merge_benchmark.sh [WORK_DIR] (default out/merge_benchmark; the shards
# are made once with `vfe sweep --shard K/64` on the fast kinematic backend and kept for reruns).
set -euo pipefail
cd "$(dirname "$0")/.."
vfe=${VFE_BINARY:-build/bin/vfe}
dir=${1:-out/merge_benchmark}
mkdir -p "$dir/shards"
cat >"$dir/merge_benchmark.toml" <<'TOML'
# 64,000 trials: 2 sweep points x 32,000, 10 trials per drive = 6,400 drive groups, 100 per shard.
name = "merge_benchmark"
trials = 32000
seed = 64
trials_per_drive = 10
[drive]
backend = "kinematic"
duration_s = 20
[sweep]
"imu.velocity_white_sigma_mps" = [0.02, 0.05]
TOML
for k in $(seq 64); do
  shard=$(printf '%s/shards/shard_%04d_of_0064.h5' "$dir" "$k")
  [ -f "$shard" ] || "$vfe" sweep "$dir/merge_benchmark.toml" --shard "$k/64" -o "$shard" --resume \
    >/dev/null 2>&1
done
rm -f "$dir/merged.h5" "$dir/virtual.h5"
echo "merge_benchmark: $(du -sh "$dir/shards" | cut -f1) of shards; $(nproc) cores; $(date -u +%FT%TZ)"
# Wall time is what a user waits; CPU time (user + sys) is what the merge itself costs, less
# sensitive to other load on a shared machine.
TIMEFORMAT="%R s wall, %U s user + %S s sys"
for mode in copy virtual; do
  out="$dir/merged.h5" extra=()
  [ $mode = virtual ] && out="$dir/virtual.h5" extra=(--virtual)
  figures=$({ time "$vfe" merge "$out" "$dir"/shards/shard_*_of_0064.h5 "${extra[@]}" >/dev/null; } 2>&1)
  echo "merge_benchmark: $mode: $figures; output $(du -h "$out" | cut -f1)"
done

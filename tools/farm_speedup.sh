#!/usr/bin/env bash
# The render stage of the bundled 12-frame sample with 1, 2 and 4 parallel render tasks on this
# machine (README, "Rendering on a farm"): the chain once into a cache, then per task count the 12
# frames split into that many chunks, each `celkit render --from-cache` (what a farm's array task
# runs), started together; the wall time from the first start to the last end, median of N runs.
# Usage: tools/farm_speedup.sh [CELKIT] [RUNS] [BACKEND]
set -euo pipefail
celkit=${1:-build/release/tools/celkit}
runs=${2:-3}
backend=${3:-cpu}
scene=$(dirname "$0")/../assets/samples/character/scene.json
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$celkit" -q chain "$scene" --frames 1-12 --cache "$work/cache" --backend "$backend"
median() { sort -n | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }
echo "render stage, 12 frames, backend $backend, $(nproc) cores, median of $runs:"
base=""
for tasks in 1 2 4; do
  chunk=$((12 / tasks))
  times=()
  for _ in $(seq "$runs"); do
    start=$(date +%s.%N)
    for t in $(seq 0 $((tasks - 1))); do
      a=$((1 + t * chunk))
      "$celkit" -q render "$scene" --frames "$a-$((a + chunk - 1))" --cache "$work/cache" --from-cache \
        -o "$work/out/f_%03d.png" --backend "$backend" &
    done
    wait
    times+=("$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')")
  done
  t=$(printf '%s\n' "${times[@]}" | median)
  [ -n "$base" ] || base=$t
  printf '  %d task(s) of %2d frames: %6.2f s  speed-up %.2fx\n' "$tasks" "$chunk" "$t" "$(awk -v a="$base" -v b="$t" 'BEGIN { print a / b }')"
done

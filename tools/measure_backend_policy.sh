#!/usr/bin/env bash
# Re-measures the `--backend auto` table (tools/backend_policy.cpp, the README's table): each command's
# whole wall time with --backend cpu and --backend gpu, alternating, median of N runs (default 5), and
# the ratio gpu / cpu. Run from the repository root after building the release preset, on an idle
# machine; paste the figures into both places by hand (the table is reviewed, not generated).
#   tools/measure_backend_policy.sh [runs [operation ...]]   e.g. 5 diffuse render
set -euo pipefail
runs=${1:-5}
shift $(( $# > 0 ? 1 : 0 ))
only=("$@")
celkit=build/release/tools/celkit
[[ -x $celkit ]] || { echo "measure_backend_policy.sh: build the release preset first ($celkit is missing)" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
frame=assets/samples/character/frame01.png
cartoon=assets/clipart/beethoveo_ganson.png
declare -a names=(
  "filter gaussian" "filter log" "filter log4x" "distance" "diffuse" "paint" "segment" "extract" "compose"
  "vectorize" "render")
declare -a cmds=(
  "filter gaussian $frame $out/g.exr --sigma 2"
  "filter log $frame $out/l.exr --sigma 2"
  "filter log4x $frame $out/l4.exr --sigma 1"
  "distance $frame $out/d.exr"
  "diffuse assets/samples/diffuse_holes.png $out/f.png"
  "paint assets/samples/character/scene.json -o $out/p.png"
  "segment $cartoon --labels $out/s.png"
  "extract $cartoon --select assets/samples/beethoven/head.json -o $out/e.png"
  "compose assets/samples/beethoven/composition.json -o $out/c.png"
  "vectorize $cartoon -o $out/v.svg"
  "render assets/samples/character/scene.json --frame 1 -o $out/r.png")
ms() {  # wall milliseconds of one run
  local t0 t1
  t0=$(date +%s%N)
  # shellcheck disable=SC2086
  $celkit $1 --backend "$2" >/dev/null 2>&1 || { echo "measure_backend_policy.sh: failed: celkit $1 --backend $2" >&2; exit 1; }
  t1=$(date +%s%N)
  echo $(( (t1 - t0) / 1000000 ))
}
median() { sort -n | awk '{v[NR]=$1} END {print v[int((NR + 1) / 2)]}'; }
printf '%-16s %8s %8s %7s\n' operation "cpu ms" "gpu ms" ratio
for i in "${!names[@]}"; do
  if ((${#only[@]})); then
    keep=0
    for o in "${only[@]}"; do [[ $o == "${names[$i]}" ]] && keep=1; done
    ((keep)) || continue
  fi
  : >"$out/cpu" ; : >"$out/gpu"
  for ((k = 0; k < runs; ++k)); do
    ms "${cmds[$i]}" cpu >>"$out/cpu"
    ms "${cmds[$i]}" gpu >>"$out/gpu"
  done
  c=$(median <"$out/cpu"); g=$(median <"$out/gpu")
  printf '%-16s %8d %8d %6.2fx\n' "${names[$i]}" "$c" "$g" "$(awk -v g="$g" -v c="$c" 'BEGIN {print g / c}')"
done

#!/usr/bin/env bash
# The farm stages on a real Slurm (issue 25): a single-node cluster on this machine
# (tools/slurm_local.sh: munged, slurmctld and slurmd on localhost), the 12-frame sample rendered by
# `celkit farm slurm --chunk 4 --submit` (one chain job, an array of 3 render tasks after it, the
# manifest job after them), every frame byte-equal to `celkit render --frames 1-12` in one go, the
# manifest's checksums equal to sha256sum's, one log per task, the job names in squeue and in the
# cluster's job-completion log, and one chunk
# run again alone. A daemon that cannot start fails the test, saying why; the daemons stop at the end.
# Usage: farm_slurm_test.sh CELKIT ASSETS_DIR SOURCE_DIR
set -uo pipefail
celkit=$1
scene=$2/samples/character/scene.json
local_cluster="$3/tools/slurm_local.sh"
work=$(mktemp -d /tmp/celkit_farm.XXXXXX)
failures=0
cleanup() {
  bash "$local_cluster" stop "$work/cluster"
  rm -rf "$work"
}
trap cleanup EXIT
check() {  # check NAME COMMAND...
  local name=$1
  shift
  if "$@"; then echo "ok   $name"; else echo "FAIL $name"; failures=$((failures + 1)); fi
}
wait_for_queue() {  # until no job is left, at most $1 s
  for _ in $(seq "$(($1 * 2))"); do
    [ -z "$(squeue -h 2> /dev/null)" ] && return 0
    sleep 0.5
  done
  echo "jobs still queued after $1 s:"
  squeue
  return 1
}

env_line=$(bash "$local_cluster" start "$work/cluster") || { echo "FAIL the local Slurm cluster did not start (above: why)"; exit 1; }
eval "$env_line"
echo "cluster up: $SLURM_CONF"

# The one-machine shortcut, the reference.
"$celkit" -q render "$scene" --frames 1-12 -o "$work/ref/f_%03d.png" --backend cpu || { echo "FAIL reference render"; exit 1; }

cd "$work"
check "farm slurm writes and submits" "$celkit" farm slurm "$scene" --frames 1-12 --chunk 4 -o "$work/out/f_%03d.png" \
  --cache "$work/cache" --dir "$work/job" --backend cpu --submit
squeue -h -o %j > names.txt
check "squeue names the stages" grep -q "^celkit-chain-character$" names.txt
check "squeue names the render array" grep -q "^celkit-render-character$" names.txt
check "squeue names the manifest job" grep -q "^celkit-manifest-character$" names.txt
check "the jobs finish" wait_for_queue 600
# The cluster's record of finished jobs (jobcomp/filetxt: what sacct reads from a database elsewhere).
jobcomp_names() {
  local name
  for name in celkit-chain-character celkit-render-character celkit-manifest-character; do
    grep -q " Name=$name JobState=COMPLETED" "$work/cluster/jobcomp.log" || { echo "no completed $name in jobcomp.log"; return 1; }
  done
}
check "the job-completion log names the finished stages" jobcomp_names
frames_equal() {
  local k
  for k in $(seq -f %03g 1 12); do
    cmp -s "$work/ref/f_$k.png" "$work/out/f_$k.png" || { echo "frame $k differs or is missing"; return 1; }
  done
}
check "12 frames, byte-equal to the one-go render" frames_equal
check "one log per task" test "$(ls job/logs/render_*_[012].log job/logs/chain_*.log job/logs/manifest_*.log 2> /dev/null | wc -l)" -eq 5
check "the render tasks ran from the cache" grep -q "cached chain" job/logs/render_*_1.log
check "the manifest is written" test -s job/manifest.json
manifest_sums() {
  python3 - "$work/job/manifest.json" << 'PY' || return 1
import json, subprocess, sys
m = json.load(open(sys.argv[1]))
frames = m["frames"]
assert [f["frame"] for f in frames] == list(range(1, 13)), "frames 1-12"
for f in frames:
    want = subprocess.run(["sha256sum", f["output"]], capture_output=True, text=True, check=True).stdout.split()[0]
    assert f["sha256"] == want, f
    assert f["node"] and f["seconds"] > 0 and f["finished"], f
PY
}
check "the manifest's checksums are sha256sum's, with node and time" manifest_sums

# One chunk again, alone: frames 5-8 (task 1) lost, resubmitted, the manifest run again.
rm -f out/f_005.png out/f_007.png
check "the manifest refuses missing frames" bash -c "! '$celkit' farm manifest --frames 1-12 -o '$work/out/f_%03d.png' --records job/records 2> missing.txt"
check "and names them" grep -q "frames 5, 7 of 1-12 missing" missing.txt
check "one chunk resubmitted alone" sbatch --quiet --array=1 job/render.sbatch
check "it finishes" wait_for_queue 300
check "the frames are back, byte-equal" frames_equal
check "the manifest job again" sbatch --quiet --wait job/finish.sbatch

# The render stage refuses frames the chain has not reached, in one line, before any work.
check "render --from-cache refuses a missing state" bash -c "! '$celkit' render '$scene' --frames 3-4 --cache '$work/empty' --from-cache -o '$work/x/f_%03d.png' 2> refused.txt"
check "naming what to run" grep -q "run \`celkit chain" refused.txt
check "and writes nothing" test ! -e "$work/x"

if [ "$failures" -ne 0 ]; then
  echo "$failures check(s) failed; logs:"
  tail -n 5 job/logs/*.log
  exit 1
fi
echo "all farm checks passed"

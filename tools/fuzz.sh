#!/usr/bin/env bash
# Runs every libFuzzer target for SECONDS each (default 60), on seeds from the bundled assets and the
# corpus kept in build/fuzz/corpus/; prints each target's executions and stops at the first crash
# (its input is saved as build/fuzz/crash-<target>-*). Builds the fuzz preset first (clang).
#   tools/fuzz.sh 60                 every target, 60 s each
#   tools/fuzz.sh 600 fuzz_scene     one target
#   FUZZ_RUNS=1000000 tools/fuzz.sh  a number of executions per target instead of a time
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    targets=(fuzz_scene fuzz_composition fuzz_selection fuzz_png fuzz_jpeg fuzz_exr fuzz_pfm fuzz_render fuzz_segcache)
fi
if [ ! -f build/fuzz/build.ninja ]; then cmake --preset fuzz >/dev/null; fi
cmake --build build/fuzz >/dev/null
out=build/fuzz
seeds=$out/seeds
rm -rf "$seeds"
"$out/tests/fuzz/celkit-fuzz-seeds" assets "$seeds"
# detect_leaks=0: the tiny leaks a fuzzer would report come from libraries' one-time state.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=0 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
status=0
for t in "${targets[@]}"; do
    kind=${t#fuzz_}
    corpus=$out/corpus/$t
    mkdir -p "$corpus"
    limit=(-max_total_time="$seconds")
    if [ -n "${FUZZ_RUNS:-}" ]; then limit=(-runs="$FUZZ_RUNS"); fi
    # One input at most 64 kB, 1 s; JSON targets get the JSON dictionary.
    dict=()
    case $kind in scene | composition | selection | render) dict=(-dict=tests/fuzz/json.dict) ;; esac
    log=$out/$t.log
    if "$out/tests/fuzz/$t" "${limit[@]}" "${dict[@]}" -max_len=65536 -timeout=5 -rss_limit_mb=2048 \
        -print_final_stats=1 -artifact_prefix="$out/crash-$t-" "$corpus" "$seeds/$kind" >"$log" 2>&1; then
        runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
        secs=$(grep -o 'Done [0-9]* runs in [0-9]* second' "$log" | grep -o 'in [0-9]*' | grep -o '[0-9]*' || echo "$seconds")
        cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo '?')
        printf '%-18s ok: %s executions in %s s, coverage %s edges, corpus %s inputs\n' "$t" "$runs" "$secs" "$cov" \
            "$(ls "$corpus" | wc -l)"
    else
        printf '%-18s FAILED (see %s):\n' "$t" "$log"
        grep -E 'ERROR|SUMMARY|runtime error|Test unit written' "$log" | head -5
        status=1
    fi
done
exit $status

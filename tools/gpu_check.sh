#!/usr/bin/env bash
# The real-GPU check (issue 19, item 7): on a machine with a Vulkan GPU, in at most 8 minutes, builds the
# release preset if it is not built, runs the CPU-vs-GPU conformance tests on the chosen device with the
# validation layer on, runs the benches at 720x576 and 2048x2048, and writes one markdown report naming the
# device, the driver, the CPU and every figure (the bench outputs verbatim). Exits 1 when a conformance
# test fails, 2 when there is nothing to test with (no build, no device), 0 otherwise; a bench cut short
# by its time limit is noted in the report.
#
#   tools/gpu_check.sh [--quick] [--device SPEC] [--build-dir DIR] [REPORT.md]
#
# --quick: 720x576 only, one run per bench (a try-out, e.g. on lavapipe). --device: CELKIT_DEVICE for
# every step (index or name substring, see `celkit devices`). --build-dir (or CELKIT_BUILD_DIR): an
# existing build to use instead of build/release. The report defaults to gpu-check-report.md.
set -uo pipefail

usage() { sed -n '9,13p' "$0" | sed 's/^# \{0,1\}//'; }

quick=0
report=gpu-check-report.md
build_dir=${CELKIT_BUILD_DIR:-}
while [ $# -gt 0 ]; do
    case $1 in
        --quick) quick=1 ;;
        --device) export CELKIT_DEVICE=${2:?--device needs a value}; shift ;;
        --build-dir) build_dir=${2:?--build-dir needs a value}; shift ;;
        -h|--help) usage; exit 0 ;;
        -*) echo "gpu_check.sh: unknown option $1" >&2; usage >&2; exit 2 ;;
        *) report=$1 ;;
    esac
    shift
done

root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root" || exit 2
report=$(realpath -m -- "$report")
work=$(mktemp -d "${TMPDIR:-/tmp}/celkit-gpu-check.XXXXXX")
trap 'rm -rf "$work"' EXIT

# Time: 480 s in all. Each step gets its own limit, cut to what is left (less a reserve for the report).
total_s=480
reserve_s=15
limit() {  # limit STEP_MAX -> seconds this step may take (0: no time left)
    local left=$((total_s - reserve_s - SECONDS))
    [ "$left" -lt 0 ] && left=0
    if [ "$1" -lt "$left" ]; then echo "$1"; else echo "$left"; fi
}
progress() { printf '[gpu-check %d:%02d] %s\n' $((SECONDS / 60)) $((SECONDS % 60)) "${*//\*\*/}"; }

# run_step NAME MAX_S CMD...: output (stdout and stderr) in $work/NAME.log, rc in $work/NAME.rc,
# seconds in $work/NAME.s; rc 124 = cut short by its limit, 125 = not run (no time left).
run_step() {
    local name=$1 max=$2 t start
    shift 2
    t=$(limit "$max")
    start=$SECONDS
    if [ "$t" -lt 5 ]; then
        echo "(not run: the 8-minute budget was spent)" >"$work/$name.log"
        echo 125 >"$work/$name.rc"
    else
        timeout --kill-after=10 "$t" "$@" >"$work/$name.log" 2>&1
        local rc=$?
        [ "$rc" -eq 137 ] && rc=124
        echo "$rc" >"$work/$name.rc"
    fi
    echo $((SECONDS - start)) >"$work/$name.s"
    echo "$t" >"$work/$name.limit"
    return "$(cat "$work/$name.rc")"
}
status_of() {  # status_of NAME -> a few words for the report
    local rc
    rc=$(cat "$work/$1.rc")
    case $rc in
        0) echo "ok, $(cat "$work/$1.s") s" ;;
        124) echo "**cut short after $(cat "$work/$1.limit") s** (its time limit)" ;;
        125) echo "**not run** (the 8-minute budget was spent)" ;;
        *) echo "**failed** (exit status $rc, $(cat "$work/$1.s") s)" ;;
    esac
}

# 1. The build.
build_note=""
if [ -z "$build_dir" ]; then
    build_dir=$root/build/release
    if [ ! -x "$build_dir/tools/celkit" ] || [ ! -x "$build_dir/tests/celkit_tests" ]; then
        progress "building the release preset (cmake --preset release && cmake --build --preset release)"
        run_step build 300 bash -c 'cmake --preset release && cmake --build --preset release'
        build_note="built now: $(status_of build)"
    else
        build_note="already built"
    fi
else
    build_dir=$(realpath -m -- "$build_dir")
    build_note="given with --build-dir / CELKIT_BUILD_DIR"
fi
celkit=$build_dir/tools/celkit
tests=$build_dir/tests/celkit_tests
if [ ! -x "$celkit" ] || [ ! -x "$tests" ]; then
    echo "gpu_check.sh: no celkit and celkit_tests in $build_dir ($build_note)" >&2
    [ -f "$work/build.log" ] && tail -n 30 "$work/build.log" >&2
    exit 2
fi
progress "using $build_dir ($build_note)"

# 2. The machine: device, driver, CPU.
run_step devices 30 "$celkit" devices
if [ "$(cat "$work/devices.rc")" -ne 0 ]; then
    echo "gpu_check.sh: celkit devices failed:" >&2
    cat "$work/devices.log" >&2
    exit 2
fi
device=$(sed -n 's/^chosen: [0-9]* //p' "$work/devices.log")
device_type=$(sed -n 's/^\*.*  \(discrete GPU\|integrated GPU\|virtual GPU\|CPU\|other\) *$/\1/p' "$work/devices.log")
progress "device: $device ($device_type)"
if command -v vulkaninfo >/dev/null; then
    timeout 30 vulkaninfo --summary 2>/dev/null | sed -n '/^Devices:/,$p' >"$work/vulkaninfo.log"
    validation_layer=$(timeout 30 vulkaninfo --summary 2>/dev/null | grep -c VK_LAYER_KHRONOS_validation)
else
    echo "(vulkaninfo is not installed: Debian package vulkan-tools)" >"$work/vulkaninfo.log"
    validation_layer=unknown
fi
cpu_model=$(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -n 1)
cores=$(nproc)
commit=$(git rev-parse HEAD 2>/dev/null || echo unknown)
changed=$(git status --porcelain --untracked-files=no 2>/dev/null | wc -l)
started=$(date -u +%Y-%m-%dT%H:%M:%SZ)

# 3. The conformance tests: every test whose fixture runs on the GPU (tests/gpu_test.hpp: validation on,
# a validation error fails the test), CPU reference against GPU path.
conformance='Conformance|Gpu|PackRgba8|RenderFrame|RenderSurface|Transfer\.|Validation\.'
ctest --test-dir "$build_dir" -N -R "$conformance" >"$work/list.log" 2>&1
count=$(sed -n 's/^Total Tests: //p' "$work/list.log")
progress "conformance: $count tests on $device, validation on"
# (The GPU fixture turns validation on itself; CELKIT_VALIDATION=1 covers the command-line tests too.)
run_step conformance 150 env CELKIT_VALIDATION=1 ctest --test-dir "$build_dir" -R "$conformance" -j "$cores" \
    --output-on-failure --timeout 120
conformance_rc=$(cat "$work/conformance.rc")
conformance_line=$(grep -E 'tests passed|tests failed' "$work/conformance.log" | tail -n 1)
progress "conformance: ${conformance_line:-no summary} ($(status_of conformance))"

# 4. The benches, without the validation layer (it would time its own checks): per size, repeats sized
# so that each fits its limit on a real GPU (the CPU reference dominates at 2048x2048: Eigen's direct
# solve takes seconds).
unset CELKIT_VALIDATION
benches=()
bench() {  # bench NAME MAX_S ARGS...: one bench run, recorded under NAME
    local name=$1 max=$2
    shift 2
    benches+=("$name")
    echo "celkit $*" >"$work/$name.cmd"
    progress "celkit $* (limit $(limit "$max") s)"
    run_step "$name" "$max" "$celkit" "$@"
    progress "  $(status_of "$name")"
}
sizes=(720x576 2048x2048)
[ "$quick" -eq 1 ] && sizes=(720x576)
for size in "${sizes[@]}"; do
    # r: runs of the solver benches, f: of the filter and distance benches, t: seconds each may take.
    if [ "$quick" -eq 1 ]; then r=1 f=1 t=60; elif [ "$size" = 720x576 ]; then r=3 f=5 t=60; else r=1 f=1 t=100; fi
    bench "laplace-$size" "$t" bench laplace --sizes "$size" --methods multigrid direct --repeat "$r"
    bench "render-$size" "$t" bench render --sizes "$size" --repeat "$r"
    bench "filters-$size" "$t" bench filters --sizes "$size" --repeat "$f"
    bench "distance-$size" "$t" bench distance --sizes "$size" --repeat "$f"
done

# 5. The report.
{
    echo "# celkit real-GPU check"
    echo
    if [ "$device_type" = CPU ]; then
        echo "**The chosen device is a CPU implementation of Vulkan, not a real GPU.**"
        echo
    fi
    echo "- device: $device ($device_type)${CELKIT_DEVICE:+, CELKIT_DEVICE=$CELKIT_DEVICE}"
    echo "- CPU: ${cpu_model:-unknown}, $cores cores"
    echo "- date: $started"
    echo "- git commit: $commit$([ "$changed" -gt 0 ] && echo " with $changed changed tracked files")"
    echo "- build: $build_dir ($build_note; celkit built $(date -u -r "$celkit" +%Y-%m-%dT%H:%M:%SZ))"
    echo "- mode: $([ "$quick" -eq 1 ] && echo "--quick (720x576 only, one run per bench)" || echo full)"
    echo "- validation layer: $([ "$validation_layer" = unknown ] && echo unknown || { [ "$validation_layer" -gt 0 ] && echo "VK_LAYER_KHRONOS_validation present" || echo "**VK_LAYER_KHRONOS_validation missing**"; })"
    echo "- whole check: $SECONDS s of the 480 s budget"
    echo
    echo "## Device"
    echo
    echo '```'
    echo "\$ celkit devices"
    cat "$work/devices.log"
    echo '```'
    echo
    echo "Driver (\`vulkaninfo --summary\`, its Devices section):"
    echo
    echo '```'
    cat "$work/vulkaninfo.log"
    echo '```'
    echo
    echo "## Conformance (CPU reference vs GPU path, validation layer on)"
    echo
    echo "\`ctest -R '$conformance'\`: $count tests, $(status_of conformance): ${conformance_line:-no summary}"
    echo
    echo '```'
    if [ "$conformance_rc" -eq 0 ]; then tail -n 3 "$work/conformance.log"; else tail -n 60 "$work/conformance.log"; fi
    echo '```'
    echo
    echo "## Benches"
    echo
    echo "Validation layer off. Each output is verbatim; its header says what it times."
    for name in "${benches[@]}"; do
        echo
        echo "### \`$(cat "$work/$name.cmd")\`"
        echo
        echo "$(status_of "$name")"
        echo
        echo '```'
        cat "$work/$name.log"
        echo '```'
    done
} >"$report"
progress "report: $report"

if [ "$conformance_rc" -ne 0 ]; then
    progress "FAILED: conformance tests ($(status_of conformance))"
    exit 1
fi
exit 0

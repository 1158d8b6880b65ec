#!/usr/bin/env bash
# End-to-end checks of the `celkit` command line as a user meets it: help, the bundled sample, and bad
# input (one clear line on stderr, non-zero exit, no output file, an existing file left untouched).
# Usage: cli_test.sh CELKIT ASSETS_DIR
set -u
celkit=$1
assets=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export CELKIT_VALIDATION=1
failures=0
pass=0

check() {  # check NAME CONDITION...
    local name=$1; shift
    if "$@"; then pass=$((pass + 1)); else echo "FAIL: $name"; failures=$((failures + 1)); fi
}

# expect_fail NAME OUTPUT_PATH PATTERN ARGS...: non-zero exit, one stderr line matching PATTERN, no OUTPUT.
expect_fail() {
    local name=$1 out=$2 pattern=$3; shift 3
    "$celkit" "$@" >"$work/stdout" 2>"$work/stderr"
    local rc=$?
    check "$name: non-zero exit" test "$rc" -ne 0
    check "$name: message matches '$pattern'" grep -qiE -- "$pattern" "$work/stderr"
    check "$name: one line on stderr" test "$(wc -l <"$work/stderr")" -le 1
    if [ -n "$out" ]; then check "$name: no output file" test ! -e "$out"; fi
}

sample="$assets/clipart/crawfish1_bw_ganson.png"

# Exit codes (README, "Command line"): 0 done, 1 bad input, 2 usage, 3 the Vulkan device.
exit_code() { local want=$1; shift; "$celkit" "$@" >/dev/null 2>&1; test $? -eq "$want"; }
check "exit 0: --version" exit_code 0 --version
check "exit 2: an unknown option" exit_code 2 filter --bogus
check "exit 2: a missing argument" exit_code 2 render -o
check "exit 1: a missing scene" exit_code 1 render "$work/no_such_scene.json" -o "$work/none.png"
# Progress only on a terminal; --quiet: nothing on stdout (before or after the subcommand).
"$celkit" segment "$sample" --labels "$work/q.png" --backend cpu >"$work/q.out" 2>"$work/q.err"
check "segment: a summary line, no progress off a terminal" test "$(wc -l <"$work/q.out")" -eq 1 -a ! -s "$work/q.err"
check "--quiet: nothing on stdout" test -z "$("$celkit" --quiet segment "$sample" --labels "$work/q.png" --backend cpu)"
check "--quiet after the subcommand" test -z "$("$celkit" compose "$assets/samples/beethoven/composition.json" -o "$work/q.png" -q --backend cpu)"
without_driver() { env VK_ICD_FILENAMES=/nonexistent.json VK_DRIVER_FILES=/nonexistent.json "$celkit" "$@" >/dev/null 2>&1; test $? -eq 3; }
check "exit 3: --backend gpu without a Vulkan driver" without_driver filter gaussian \
    "$assets/samples/character/frame01.png" "$work/none.exr" --sigma 2 --backend gpu

check "help" "$celkit" --help >/dev/null
"$celkit" filter --help >"$work/help" 2>&1
check "filter help lists --sigma" grep -q -- "--sigma" "$work/help"
check "bench help" "$celkit" bench --help >/dev/null
check "bench laplace runs" "$celkit" bench laplace --sizes 33x21 --repeat 1 --methods multigrid,direct,cg >/dev/null
check "bench paint runs" "$celkit" bench paint --sizes 64x48 --repeat 1 >/dev/null
check "bench render runs" "$celkit" bench render --sizes 96x80 --repeat 1 >/dev/null
check "bench animation runs" "$celkit" bench animation --frames 3 --repeat 1 >/dev/null

# celkit paint on the bundled scene, and bad scenes.
scene="$assets/samples/crawfish_scene.json"
check "paint help" "$celkit" paint --help >/dev/null
check "paint sample" "$celkit" paint "$scene" -o "$work/painted.png" --labels "$work/labels.png" --backend cpu
check "paint wrote the frame" test -s "$work/painted.png"
check "paint wrote the labels" test -s "$work/labels.png"
check "paint sample on the gpu" "$celkit" paint "$scene" -o "$work/painted_gpu.exr" --backend gpu
frame_abs="$(cd "$assets/clipart" && pwd)/crawfish1_bw_ganson.png"
sed -e 's/"label": "tail"/"label": "tial"/' -e "s|\.\./clipart/crawfish1_bw_ganson.png|$frame_abs|" "$scene" >"$work/typo.json"
expect_fail "paint unknown label" "$work/p1.png" 'scribbles\[[0-9]+\]\.label' paint "$work/typo.json" -o "$work/p1.png"
sed -e 's/\[15, 15\]/[9000, 15]/' -e "s|\.\./clipart/crawfish1_bw_ganson.png|$frame_abs|" "$scene" >"$work/outside.json"
expect_fail "paint point outside the frame" "$work/p2.png" "outside frame 1" paint "$work/outside.json" -o "$work/p2.png"
expect_fail "paint missing scene" "$work/p3.png" "no_such.json" paint "$work/no_such.json" -o "$work/p3.png"
expect_fail "paint labels not png" "$work/p4.png" "16-bit PNG" paint "$scene" -o "$work/p4.png" --labels "$work/l.exr"
# celkit render: the bundled sample with no arguments (written to the current directory), passes, and
# bad input (nothing written).
char="$assets/samples/character"
check "render help" "$celkit" render --help >/dev/null
(cd "$work" && "$celkit" render --backend cpu >"$work/render.log" 2>&1)
check "render without arguments writes celkit-render.png" test -s "$work/celkit-render.png"
check "render says where" grep -q "celkit-render.png" "$work/render.log"
check "render says which backend and why" grep -qF "rendered on cpu (asked for) in " "$work/render.log"
check "render sample on the gpu with passes" "$celkit" render "$char/scene.json" -o "$work/frame.exr" --passes "$work/passes" --stats --backend gpu
for pass_file in labels.png depth.exr normals.exr uv.exr shading.exr ao.exr color.png; do
    check "render pass $pass_file" test -s "$work/passes/$pass_file"
done
mkdir -p "$work/char" && cp -r "$char/." "$work/char/"
sed -e 's/"front": \[440, 262\], "back": \[372, 250\]/"front": [272, 270], "back": [372, 250]/' "$char/scene.json" >"$work/char/cycle.json"
expect_fail "render depth cycle" "$work/c1.png" "contradict.*depth\[" render "$work/char/cycle.json" -o "$work/c1.png" --backend cpu --passes "$work/c1passes"
check "render depth cycle: no passes" test ! -e "$work/c1passes"
rm "$work/char/textures/dots.png"
expect_fail "render missing texture" "$work/c2.png" "labels\[7\]\.texture.*dots.png" render "$work/char/scene.json" -o "$work/c2.png"
echo "not a png" >"$work/char/textures/dots.png"
expect_fail "render corrupt texture" "$work/c3.png" "labels\[7\]\.texture" render "$work/char/scene.json" -o "$work/c3.png" --backend cpu
expect_fail "render bad output format" "$work/c4.jpg" "png.*exr" render "$char/scene.json" -o "$work/c4.jpg"
expect_fail "render frame out of range" "$work/c5.png" "frame 99" render "$char/scene.json" -o "$work/c5.png" --frame 99
expect_fail "render frame 0 (frames count from 1)" "$work/c6.png" "frame" render "$char/scene.json" -o "$work/c6.png" --frame 0
# Animation: a range with a pattern, the cache (a second run reuses it and gives identical frames),
# and bad ranges.
check "render frames 1-3" "$celkit" render "$char/scene.json" --frames 1-3 -o "$work/seq/f_%03d.png" --cache "$work/cache" --backend cpu --passes "$work/seqpasses"
check "render frame 3 written" test -s "$work/seq/f_003.png"
check "render passes per frame" test -s "$work/seqpasses/002/uv.exr"
"$celkit" render "$char/scene.json" --frames 3 -o "$work/seq2/f_%03d.png" --cache "$work/cache" --backend cpu >"$work/cached.log" 2>&1
check "render from the cache says so" grep -q "cached chain" "$work/cached.log"
check "render from the cache is identical" cmp -s "$work/seq/f_003.png" "$work/seq2/f_003.png"
check "render only the range" test ! -e "$work/seq2/f_001.png"
check "render created the output directory" test -d "$work/seq"
# The key covers the options: thin-plate over a harmonic cache is a clean thin-plate render.
check "render thin-plate over the harmonic cache" "$celkit" render "$char/scene.json" --frames 3 -o "$work/tp/f_%03d.png" --cache "$work/cache" --extrapolation thin-plate --backend cpu
check "render thin-plate clean" "$celkit" render "$char/scene.json" --frames 3 -o "$work/tpclean/f_%03d.png" --extrapolation thin-plate --backend cpu
check "render thin-plate over the cache is the clean one" cmp -s "$work/tp/f_003.png" "$work/tpclean/f_003.png"
# Two runs of different keys on one cache at once (twice: the second finds the first's entries): each
# gives its clean frames; an entry the other one replaced under it is recomputed, never used.
for round in 1 2; do
    "$celkit" render "$char/scene.json" --frames 1-3 -o "$work/conc_a/f_%03d.png" --cache "$work/conc_cache" --backend cpu >/dev/null 2>&1 &
    pa=$!
    "$celkit" render "$char/scene.json" --frames 1-3 -o "$work/conc_b/f_%03d.png" --cache "$work/conc_cache" --extrapolation thin-plate --backend cpu >/dev/null 2>&1 &
    pb=$!
    ra=0; rb=0
    wait "$pa" || ra=$?
    wait "$pb" || rb=$?
    check "render concurrently on one cache ($round): both succeed" test "$ra" -eq 0 -a "$rb" -eq 0
    check "render concurrently on one cache ($round): harmonic frames are the clean ones" cmp -s "$work/seq/f_003.png" "$work/conc_a/f_003.png"
    check "render concurrently on one cache ($round): thin-plate frames are the clean ones" cmp -s "$work/tpclean/f_003.png" "$work/conc_b/f_003.png"
done
# Killed at any moment (another run on the same cache, SIGKILL between or during its renames), the
# cache still gives the clean run's frames: a manifest whose images were replaced is not trusted.
for delay in 0.3 0.7 1.1; do
    "$celkit" render "$char/scene.json" --frames 1-3 -o "$work/killed/f_%03d.png" --cache "$work/cache" --extrapolation thin-plate --backend cpu >/dev/null 2>&1 &
    victim=$!
    sleep "$delay"
    kill -9 "$victim" 2>/dev/null
    wait "$victim" 2>/dev/null
    check "render after a kill at ${delay} s" "$celkit" render "$char/scene.json" --frames 1-3 -o "$work/after/f_%03d.png" --cache "$work/cache" --backend cpu
    for f in 001 002 003; do
        check "render after a kill at ${delay} s: frame $f is the clean one" cmp -s "$work/seq/f_$f.png" "$work/after/f_$f.png"
    done
done
expect_fail "render frames out of range" "$work/r1_001.png" "frames 1-" render "$char/scene.json" --frames 2-99 -o "$work/r1_%03d.png"
expect_fail "render range without a pattern" "$work/r2.png" "pattern" render "$char/scene.json" --frames 1-2 -o "$work/r2.png"
expect_fail "render bad pattern" "$work/r3.png" "%d-style" render "$char/scene.json" --frames 1-2 -o "$work/r3_%s.png"
"$celkit" filter gaussian --sigma 1 "$sample" "$work/char/other_size.png" >/dev/null 2>&1
sed -e 's/"frame02.png"/"other_size.png"/' "$work/char/scene.json" >"$work/char/sizes.json"
cp "$char/textures/dots.png" "$work/char/textures/dots.png"
sed -e 's/"pins": \[\]/"pins": [{"frame": 2, "from": [340, 260], "to": [900, 260]}]/' "$char/scene.json" >"$work/char/badpin.json"
expect_fail "render pin outside the frame" "$work/r5_002.png" "pins\[0\]\.to.*outside" render "$work/char/badpin.json" --frames 1-2 -o "$work/r5_%03d.png" --backend cpu
expect_fail "render frames of different sizes" "$work/r4_002.png" "one size" render "$work/char/sizes.json" --frames 1-2 -o "$work/r4_%03d.png" --backend cpu
# Values a later stage would refuse or overflow on (issue 21: 1e30 crashed, 1e6 hung) name their field.
sed -e 's/"radius": 10/"radius": 1e30/' "$char/scene.json" >"$work/char/huge_ao.json"
expect_fail "render occlusion radius 1e30" "$work/r6.png" "occlusion\.radius: must be in \[0\.2, 200\]" render "$work/char/huge_ao.json" -o "$work/r6.png" --backend cpu
sed -e 's/"radius": 10/"radius": 1000000/' "$char/scene.json" >"$work/char/wide_ao.json"
expect_fail "render occlusion radius 1e6" "$work/r7.png" "occlusion\.radius" render "$work/char/wide_ao.json" -o "$work/r7.png" --backend gpu
check "devices" "$celkit" devices >"$work/devices"
check "devices marks the chosen one" grep -q '^\*' "$work/devices"

for op in gaussian log log4x; do
    for backend in cpu gpu; do
        out="$work/$op-$backend.exr"
        "$celkit" filter "$op" --sigma 1.5 --backend "$backend" "$sample" "$out" >/dev/null 2>"$work/stderr"
        check "$op $backend runs" test -s "$out"
        check "$op $backend: no validation errors" test ! -s "$work/stderr"
    done
done
# The summary line says which backend ran and why; --backend auto follows the chosen device's type
# (a CPU implementation such as lavapipe only for the operations `celkit devices` lists as GPU).
chosen_name=$(sed -n 's/^chosen: [0-9]* //p' "$work/devices" | sed 's/ (CELKIT_DEVICE=.*)$//')
chosen_type=$(sed -n 's/^\*.*  \(discrete GPU\|integrated GPU\|virtual GPU\|CPU\|other\) *$/\1/p' "$work/devices")
"$celkit" filter gaussian --sigma 1 --backend cpu "$sample" "$work/why.exr" >"$work/stdout"
check "summary: cpu asked for" grep -qF "gaussian on cpu (asked for), " "$work/stdout"
"$celkit" filter gaussian --sigma 1 --backend gpu "$sample" "$work/why.exr" >"$work/stdout"
check "summary: gpu asked for names the device" grep -qF "gaussian on gpu (asked for; $chosen_name, " "$work/stdout"
"$celkit" filter gaussian --sigma 1 "$sample" "$work/why.exr" >"$work/stdout" 2>"$work/stderr"
computing=$(grep -E '^[* ] [0-9]+ ' "$work/devices" | grep -vc "no compute queue")
if [ "$chosen_type" = CPU ]; then
    if grep -q -- "--backend auto: the GPU path for [^;]*filter gaussian" "$work/devices"; then
        expected="gaussian on gpu (measured faster than the CPU path for filter gaussian; $chosen_name, a CPU implementation)"
    elif [ "$computing" -eq 1 ]; then
        expected="gaussian on cpu (the only Vulkan device is a CPU implementation), "
    else
        expected="gaussian on cpu (the chosen Vulkan device is a CPU implementation), "
    fi
elif [ "$chosen_type" = other ]; then
    expected="gaussian on gpu ($chosen_name, device type other)"
else
    expected="gaussian on gpu ($chosen_name, $chosen_type)"
fi
check "summary: auto on a $chosen_type device ($(cat "$work/stdout"))" grep -qF "$expected" "$work/stdout"
check "summary: auto with a device: nothing on stderr" test ! -s "$work/stderr"
"$celkit" distance --method jfa "$sample" "$work/why.exr" >"$work/stdout"
check "summary: jfa runs on the GPU only" grep -qF "jfa on gpu (jfa runs on the GPU only; $chosen_name, " "$work/stdout"
# Without a Vulkan driver (the loader pointed at none) auto takes the CPU and says why; gpu fails.
VK_ICD_FILENAMES="$work/no-icd.json" VK_DRIVER_FILES="$work/no-icd.json" \
    "$celkit" filter gaussian --sigma 1 "$sample" "$work/why-none.exr" >"$work/stdout" 2>"$work/stderr"
check "summary: no Vulkan device" grep -qF "gaussian on cpu (no Vulkan device), " "$work/stdout"
check "no Vulkan device: a note on stderr" grep -q "note: .*using the CPU backend" "$work/stderr"
VK_ICD_FILENAMES="$work/no-icd.json" VK_DRIVER_FILES="$work/no-icd.json" \
    expect_fail "gpu without a Vulkan device" "$work/why-gpu.exr" "Vulkan" filter gaussian --sigma 1 --backend gpu "$sample" "$work/why-gpu.exr"
"$celkit" filter log --sigma 1 "$sample" "$work/view.png" >/dev/null && check "png view written" test -s "$work/view.png"
"$celkit" filter log --mask --sigma 1 "$sample" "$work/mask.pfm" >/dev/null && check "mask written" test -s "$work/mask.pfm"

expect_fail "missing input" "$work/o1.exr" "no such file" filter log --sigma 1 "$work/nope.png" "$work/o1.exr"
expect_fail "unknown output extension" "$work/o2.tiff" "extension" filter log --sigma 1 "$sample" "$work/o2.tiff"
expect_fail "jpeg output" "$work/o3.jpg" "jpeg" filter log --sigma 1 "$sample" "$work/o3.jpg"
expect_fail "sigma zero" "$work/o4.exr" "sigma" filter gaussian --sigma 0 "$sample" "$work/o4.exr"
expect_fail "sigma absurd" "$work/o5.exr" "sigma" filter gaussian --sigma 1e6 "$sample" "$work/o5.exr"
expect_fail "sigma not a number" "$work/o6.exr" "sigma" filter gaussian --sigma abc "$sample" "$work/o6.exr"
expect_fail "unknown backend" "$work/o7.exr" "backend" filter log --sigma 1 --backend tpu "$sample" "$work/o7.exr"
expect_fail "unknown operator" "$work/o8.exr" "operator|gaussian" filter sobel --sigma 1 "$sample" "$work/o8.exr"
head -c 3000 /dev/urandom >"$work/corrupt.png"
expect_fail "corrupt input" "$work/o9.exr" "corrupt|not a" filter log --sigma 1 "$work/corrupt.png" "$work/o9.exr"
head -c 200 "$sample" >"$work/truncated.png"
expect_fail "truncated input" "$work/o10.exr" "corrupt|truncated|not a" filter log --sigma 1 "$work/truncated.png" "$work/o10.exr"
expect_fail "output directory missing" "" "" filter log --sigma 1 "$sample" "$work/missing/dir/out.exr"
check "nothing created in a missing directory" test ! -e "$work/missing"

# diffuse: harmonic fill of the transparent pixels (synthetic inputs from tools/make_diffuse_samples.py).
holes="$assets/samples/diffuse_holes.png"
"$celkit" diffuse --help >"$work/help" 2>&1
check "diffuse help lists --tolerance" grep -q -- "--tolerance" "$work/help"
"$celkit" diffuse --backend cpu "$holes" "$work/fill-cpu.png" >"$work/stdout" 2>"$work/stderr"
check "diffuse cpu writes a PNG" test -s "$work/fill-cpu.png"
check "diffuse cpu: summary names the method" grep -q "direct on cpu" "$work/stdout"
check "diffuse cpu: nothing on stderr" test ! -s "$work/stderr"
"$celkit" diffuse --backend cpu --method cg --tolerance 1e-6 "$holes" "$work/fill-cg.exr" >"$work/stdout"
check "diffuse cg writes an EXR" test -s "$work/fill-cg.exr"
check "diffuse cg: summary names the method" grep -q "cg on cpu" "$work/stdout"
"$celkit" diffuse --backend cpu "$assets/samples/diffuse_grey_alpha.png" "$work/fill-grey.pfm" >/dev/null
check "diffuse grey+alpha 16-bit writes a PFM" test -s "$work/fill-grey.pfm"
"$celkit" diffuse --backend cpu "$work/fill-cpu.png" "$work/refill.png" >"$work/stdout"
check "diffuse of an opaque image solves nothing" grep -q " 0 iterations" "$work/stdout"
"$celkit" diffuse --backend gpu "$holes" "$work/fill-gpu.png" >/dev/null 2>"$work/stderr"
check "diffuse gpu writes a PNG" test -s "$work/fill-gpu.png"
check "diffuse gpu: no validation errors" test ! -s "$work/stderr"

expect_fail "diffuse without alpha" "$work/d1.png" "no alpha channel" diffuse --backend cpu "$sample" "$work/d1.png"
expect_fail "diffuse all transparent" "$work/d2.png" "no known pixel" diffuse --backend cpu "$assets/samples/diffuse_transparent.png" "$work/d2.png"
expect_fail "diffuse jpeg output" "$work/d3.jpg" "jpeg" diffuse "$holes" "$work/d3.jpg"
expect_fail "diffuse unknown output extension" "$work/d4.tga" "extension" diffuse "$holes" "$work/d4.tga"
expect_fail "diffuse missing input" "$work/d5.png" "no such file" diffuse "$work/nope.png" "$work/d5.png"
expect_fail "diffuse unknown method" "$work/d6.png" "method" diffuse --method sor "$holes" "$work/d6.png"
expect_fail "diffuse bad tolerance" "$work/d7.png" "tolerance" diffuse --tolerance -1 "$holes" "$work/d7.png"
echo "keep me" >"$work/existing.png"
expect_fail "diffuse failure keeps existing output" "" "no known pixel" diffuse --backend cpu "$assets/samples/diffuse_transparent.png" "$work/existing.png"
check "diffuse: existing output untouched" grep -q "keep me" "$work/existing.png"

# distance: distance transform of the line art (dark pixels), CPU and GPU, and its bad input.
blank="$assets/samples/diffuse_transparent.png"  # all transparent: white paper, no feature pixel
"$celkit" distance --help >"$work/help" 2>&1
check "distance help lists --method" grep -q -- "--method" "$work/help"
check "bench distance runs" "$celkit" bench distance --sizes 33x21 --repeat 1 >/dev/null
"$celkit" bench vectorize --sizes 97x81 --images none --repeat 1 >"$work/bench" 2>&1
check "bench vectorize runs" test $? -eq 0
check "bench vectorize compares with potrace (or says it cannot)" grep -q "potrace" "$work/bench"
expect_fail "bench vectorize of a missing image" "" "nope.png: no such file" bench vectorize --images "$work/nope.png" --sizes 8x8
"$celkit" distance --backend cpu "$sample" "$work/dist.exr" >"$work/stdout" 2>"$work/stderr"
check "distance cpu writes an EXR" test -s "$work/dist.exr"
check "distance cpu: summary names method and backend" grep -q "exact on cpu" "$work/stdout"
check "distance cpu: nothing on stderr" test ! -s "$work/stderr"
"$celkit" distance --backend cpu "$sample" "$work/dist.png" >/dev/null
check "distance cpu writes a PNG view" test -s "$work/dist.png"
"$celkit" distance --backend cpu --nearest "$work/near.exr" "$sample" "$work/dist2.pfm" >"$work/stdout"
check "distance --nearest writes an EXR" test -s "$work/near.exr"
check "distance --nearest: distances as PFM" test -s "$work/dist2.pfm"
"$celkit" distance --backend cpu --signed "$sample" "$work/signed.exr" >"$work/stdout"
check "distance --signed writes an EXR" test -s "$work/signed.exr"
check "distance --signed: summary says signed" grep -q "signed distance" "$work/stdout"
"$celkit" distance --method chamfer --nearest "$work/near-chamfer.pfm" "$sample" "$work/chamfer.png" >"$work/stdout"
check "distance chamfer writes a PNG" test -s "$work/chamfer.png"
check "distance chamfer: nearest as PFM" test -s "$work/near-chamfer.pfm"
check "distance chamfer runs on the CPU" grep -qF "chamfer on cpu (chamfer runs on the CPU only)" "$work/stdout"
if [ -s "$work/mask.pfm" ]; then
    "$celkit" distance --backend cpu --mask "$work/mask.pfm" "$work/from-mask.exr" >/dev/null
    check "distance --mask writes an EXR" test -s "$work/from-mask.exr"
fi
"$celkit" distance --backend cpu --allow-empty "$blank" "$work/empty.exr" >/dev/null
check "distance --allow-empty without features writes an EXR" test -s "$work/empty.exr"
for method in exact jfa; do
    "$celkit" distance --backend gpu --method "$method" --nearest "$work/near-$method-gpu.exr" "$sample" \
        "$work/dist-$method-gpu.exr" >/dev/null 2>"$work/stderr"
    check "distance gpu $method runs" test -s "$work/dist-$method-gpu.exr"
    check "distance gpu $method: nearest written" test -s "$work/near-$method-gpu.exr"
    check "distance gpu $method: no validation errors" test ! -s "$work/stderr"
done

expect_fail "distance missing input" "$work/x1.exr" "no such file" distance "$work/nope.png" "$work/x1.exr"
expect_fail "distance --nearest png" "$work/x2.exr" "nearest.*exr" distance --nearest "$work/x2n.png" "$sample" "$work/x2.exr"
check "distance --nearest png: no nearest file" test ! -e "$work/x2n.png"
expect_fail "distance unknown method" "$work/x3.exr" "method" distance --method manhattan "$sample" "$work/x3.exr"
expect_fail "distance threshold 2" "$work/x4.exr" "threshold" distance --threshold 2 "$sample" "$work/x4.exr"
expect_fail "distance no feature" "$work/x5.exr" "no feature pixel" distance --backend cpu "$blank" "$work/x5.exr"
expect_fail "distance no feature (gpu)" "$work/x5g.exr" "no feature pixel" distance --backend gpu "$blank" "$work/x5g.exr"
expect_fail "distance jfa on cpu" "$work/x6.exr" "jfa.*gpu" distance --method jfa --backend cpu "$sample" "$work/x6.exr"
expect_fail "distance chamfer on gpu" "$work/x7.exr" "chamfer.*cpu" distance --method chamfer --backend gpu "$sample" "$work/x7.exr"
# empty.exr holds +inf everywhere: as a --mask every pixel is a feature.
expect_fail "distance signed, all features" "$work/x8.exr" "every pixel is a feature" distance --backend cpu --signed --mask "$work/empty.exr" "$work/x8.exr"
expect_fail "distance jpeg output" "$work/x9.jpg" "jpeg" distance "$sample" "$work/x9.jpg"
echo "keep me" >"$work/existing-dist.exr"
expect_fail "distance failure keeps existing output" "" "no feature pixel" distance --backend cpu "$blank" "$work/existing-dist.exr"
check "distance: existing output untouched" grep -q "keep me" "$work/existing-dist.exr"

# Issue 21: values that were accepted and misread, outputs that overwrote each other or were half written.
expect_fail "render pattern %% has no frame number" "$work/pp_%.png" "pattern" render "$char/scene.json" --frames 1-2 -o "$work/pp_%%.png" --backend cpu
expect_fail "render pattern %%d has no frame number" "$work/pp_%d.png" "pattern" render "$char/scene.json" --frames 1-2 -o "$work/pp_%%d.png" --backend cpu
expect_fail "render --frames with a space" "$work/sp_001.png" "no spaces" render "$char/scene.json" --frames ' 1-2' -o "$work/sp_%03d.png" --backend cpu
for t in nan -1 inf; do
    expect_fail "filter log --mask --threshold $t" "$work/thr.png" "threshold" filter log --mask --threshold "$t" --sigma 1 "$sample" "$work/thr.png"
done
expect_fail "segment a region both fore- and background" "$work/fb.png" "both name region 3" segment "$sample" --foreground 3 --background 3 --labels "$work/fb.png" --backend cpu
expect_fail "segment two outputs, one file" "$work/same.png" "same file" segment "$sample" --labels "$work/same.png" --preview "$work/./same.png" --backend cpu
expect_fail "segment an output in a missing directory" "$work/first.png" "--preview: the directory" segment "$sample" --labels "$work/first.png" --preview "$work/nodir/p.png" --backend cpu
expect_fail "distance --nearest is the output" "$work/dd.exr" "same file" distance --nearest "$work/./dd.exr" "$sample" "$work/dd.exr"
mkdir -p "$work/passdir"
expect_fail "render -o inside its own passes" "$work/passdir/color.png" "same file" render "$char/scene.json" -o "$work/passdir/color.png" --passes "$work/passdir" --backend cpu
check "render -o inside its own passes: no pass written" test ! -e "$work/passdir/labels.png"

for be in cpu gpu; do
    expect_fail "diffuse --tolerance 0 ($be)" "$work/tol0-$be.exr" "tolerance" diffuse --backend "$be" --tolerance 0 "$holes" "$work/tol0-$be.exr"
done
mkdir -p "$work/char/dirframe.png"
sed -e 's/"frame02.png"/"dirframe.png"/' "$char/scene.json" >"$work/char/dirframe.json"
expect_fail "render a directory as a frame" "$work/df.png" "frames\[1\]: \"dirframe.png\" is a directory" render "$work/char/dirframe.json" -o "$work/df.png" --backend cpu
long=$(head -c 20000 /dev/zero | tr '\0' 'x')
sed -e "s/\"label\": \"skin\"/\"label\": \"$long\"/" "$char/scene.json" >"$work/char/longlabel.json"
expect_fail "render an unknown 20 kB label name" "$work/ll.png" "no label named .*\(20000 bytes\)" render "$work/char/longlabel.json" -o "$work/ll.png" --backend cpu
check "render an unknown 20 kB label name: the message is short" test "$(wc -c <"$work/stderr")" -lt 400
printf 'Pf\n4 3\n-1.0\n' >"$work/nan.pfm"
head -c 48 /dev/zero | tr '\0' '\377' >>"$work/nan.pfm"  # 0xffffffff: NaN
expect_fail "segment a NaN image" "$work/nan.png" "finite pixel values" segment "$work/nan.pfm" --labels "$work/nan.png" --backend cpu

# The pixel budget: refused before allocating, with what would be needed.
CELKIT_MAX_PIXELS=1M expect_fail "segment over the pixel budget (environment)" "$work/bud.png" "at 4x is 5.11 Mpx \(limit 1.05 Mpx\); use --supersample 1" segment "$sample" --labels "$work/bud.png" --backend cpu
check "segment within the budget at 1x" "$celkit" segment "$sample" --labels "$work/bud1.png" --supersample 1 --max-pixels 1M --backend cpu
expect_fail "filter input over the pixel budget" "$work/bud.exr" "555x576 is 319680 px \(limit 1000 px\)" filter gaussian --sigma 1 "$sample" "$work/bud.exr" --max-pixels 1000
expect_fail "a bad --max-pixels" "" "max-pixels" segment "$sample" --max-pixels 12x

echo "keep me" >"$work/existing.exr"
expect_fail "failure keeps existing output" "" "corrupt|not a" filter log --sigma 1 "$work/corrupt.png" "$work/existing.exr"
check "existing output untouched" grep -q "keep me" "$work/existing.exr"
check "no temporary files left" test -z "$(find "$work" -name '*.tmp*' -o -name '.*celkit*' | head -1)"

echo "$pass passed, $failures failed"
[ "$failures" -eq 0 ]

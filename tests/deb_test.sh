#!/usr/bin/env bash
# The .deb (README, "Use as a library"): `cpack -G DEB` of this build into a temporary directory; the
# package declares its Debian dependencies and, unpacked, holds a working usr/bin/celkit, the library
# with its CMake package and celkit.pc, and the bundled sample. Arguments: BUILD_DIR.
set -euo pipefail
build=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/out" > "$work/cpack.log" || { cat "$work/cpack.log"; exit 1; }
deb=$(find "$work/out" -maxdepth 1 -name 'celkit_*.deb')
[ -n "$deb" ] || { echo "cpack made no .deb"; cat "$work/cpack.log"; exit 1; }
depends=$(dpkg-deb -f "$deb" Depends)
for d in libvulkan1 libpng16-16 libstdc++6 libvulkan-dev; do
  case ", $depends," in *", $d"[\ ,]*) ;; *) echo "Depends lacks $d: $depends"; exit 1 ;; esac
done
dpkg-deb -x "$deb" "$work/root"
for f in usr/bin/celkit usr/share/celkit/samples/character/scene.json usr/include/celkit/ops/gaussian_blur.hpp; do
  test -e "$work/root/$f" || { echo "the .deb lacks $f"; exit 1; }
done
find "$work/root/usr" -name celkitConfig.cmake | grep -q . || { echo "the .deb lacks celkitConfig.cmake"; exit 1; }
find "$work/root/usr" -name celkit.pc | grep -q . || { echo "the .deb lacks celkit.pc"; exit 1; }
"$work/root/usr/bin/celkit" --version
echo "deb test: ok ($(basename "$deb"); Depends: $depends)"

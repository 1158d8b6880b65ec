#!/usr/bin/env bash
# The installed tree in use (README, "Use as a library"): stage `cmake --install` of this build, then
# build tests/consumer against it twice, through find_package(celkit) and through pkg-config, run it,
# and run the installed `celkit --version`. Arguments: BUILD_DIR SOURCE_DIR; CELKIT_CONSUMER_FLAGS:
# extra compile/link flags (the sanitizer builds' -fsanitize=...).
set -euo pipefail
build=$1 source=$2
flags=${CELKIT_CONSUMER_FLAGS:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
test -x "$work/prefix/bin/celkit"
test -f "$work/prefix/share/celkit/samples/character/scene.json"
version=$("$work/prefix/bin/celkit" --version)
expected=$(sed -n 's/^project(celkit VERSION \([0-9.]*\).*/\1/p' "$source/CMakeLists.txt")
[ "$version" = "celkit $expected" ] || { echo "installed celkit --version says '$version', expected 'celkit $expected'"; exit 1; }

cmake -S "$source/tests/consumer" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" \
      > "$work/configure.log" || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/consumer" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/consumer/consumer"

pc=$(find "$work/prefix" -name celkit.pc)
export PKG_CONFIG_PATH=$(dirname "$pc")
# shellcheck disable=SC2046,SC2086
g++ -std=c++20 -O1 $flags "$source/tests/consumer/main.cpp" -o "$work/consumer_pc" $(pkg-config --cflags --libs celkit)
"$work/consumer_pc"
module_dir=$(find "$work/prefix" -name 'celkit.cpython-*.so' -printf '%h\n' | head -n 1)
if [ -n "$module_dir" ]; then  # the Python module, importable from the prefix
  module_version=$(PYTHONPATH=$module_dir /usr/bin/python3 -c 'import celkit; print(celkit.__version__)')
  [ "$module_version" = "$expected" ] || { echo "installed Python module says '$module_version'"; exit 1; }
  version="$version; python module $module_version"
fi
echo "install test: ok (find_package and pkg-config consumers, celkit --version = $version)"

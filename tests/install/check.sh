#!/usr/bin/env bash
# Install the built tree into a temporary prefix, build tests/install/consumer against it with
# find_package(pickopt), run it and check its output (the AUBO-i5 flange height at q = 0).
set -euo pipefail
build_dir=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$source_dir/tests/install/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log"
cmake --build "$work/build" > "$work/build.log"
out=$("$work/build/consumer")
[ "$out" = "1.0085" ] || { echo "consumer printed '$out', expected 1.0085"; exit 1; }
echo "find_package(pickopt) consumer OK: $out"

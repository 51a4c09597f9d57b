#!/usr/bin/env bash
# Installs the build into a fresh prefix, builds examples/consumer against it with
# find_package(graspless CONFIG) and runs it on a shipped scene; also checks the pkg-config file.
# Usage: install_and_consume.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -euo pipefail
source_dir=$1 build_dir=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
test -x "$work/prefix/bin/graspless"
"$work/prefix/bin/graspless" --version
cmake -S "$source_dir/examples/consumer" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log"
cmake --build "$work/consumer" -j2 > "$work/build.log"
"$work/consumer/plan_and_replay" "$source_dir/assets/scenes/plan_a.json"
PKG_CONFIG_PATH="$work/prefix/lib/pkgconfig" pkg-config --cflags --libs graspless | grep -q graspless_planner
echo "install and consume: ok"

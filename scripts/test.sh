#!/usr/bin/env bash
# Installs the dependencies, builds everything (library, polycut, examples, tests), runs the whole
# test suite with ctest and builds the Doxygen manual (which must produce no warning).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
scripts/install-dependencies.sh
build="${POLYCUBE_BUILD_DIR:-$root/build}"
jobs="$(nproc)"
start=$(date +%s)
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DPOLYCUBE_BUILD_TESTS=ON -DPOLYCUBE_BUILD_EXAMPLES=ON
cmake --build "$build" -j"$jobs"
ctest --test-dir "$build" --output-on-failure -j"$jobs"
cmake --build "$build" --target doc
echo "test.sh: all tests passed and the manual built without warnings in $(( $(date +%s) - start )) s"

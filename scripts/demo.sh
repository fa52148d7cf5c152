#!/usr/bin/env bash
# Installs the dependencies, builds `polycut` and runs it on the embedded default mesh
# (examples/data/elephant.off, from CGAL's data set). Extra arguments go to polycut.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
scripts/install-dependencies.sh
build="${POLYCUBE_BUILD_DIR:-$root/build}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target polycut -j"$(nproc)"
out="$root/polycut_out/elephant"
"$build/src/polycut" examples/data/elephant.off -o "$out" "$@"
echo
echo "Results are in $out:"
ls -1 "$out" | sed 's/^/  /'

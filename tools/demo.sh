#!/usr/bin/env bash
# The README's main job: install, build, and run the bulk swimmer demo
# (examples/bulk/in.bulk) with the drop-in launcher build/lmp_sandswim.
#   bash tools/demo.sh [extra lmp arguments, e.g. -var strokes 5]
# NP=2 runs it under mpirun on 2 ranks.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build="${BUILD_DIR:-build}"
bash tools/install-deps.sh
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j"$(nproc)"
cd examples/bulk
if [ "${NP:-1}" -gt 1 ]; then
  if [ "$(id -u)" = "0" ]; then
    export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  fi
  exec mpirun -np "$NP" --oversubscribe "$root/$build/lmp_sandswim" -in in.bulk "$@"
fi
exec "$root/$build/lmp_sandswim" -in in.bulk "$@"

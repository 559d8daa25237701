#!/usr/bin/env bash
# The README's test command: install the Debian packages, build, run every test.
#   bash tools/test.sh            (from the repository root)
# BUILD_DIR overrides the build directory (default: build).
set -euo pipefail
cd "$(dirname "$0")/.."
build="${BUILD_DIR:-build}"
bash tools/install-deps.sh
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j"$(nproc)"
# the SLURM test fails, not skips, when SLURM cannot start (the packages are installed above)
export SANDSWIM_REQUIRE_SLURM=1
ctest --test-dir "$build" --output-on-failure --timeout 3000

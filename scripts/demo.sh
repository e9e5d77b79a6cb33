#!/usr/bin/env bash
# The main job: installs what is missing, builds pbdvr, and regenerates the thesis report
# (reports/thesis/) from the bundled data and the synthetic experiments (fixed seeds).
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-$(nproc)}
scripts/install-deps.sh
# A fresh build folder is configured for Ninja (both cores busy on the unity batches); one that
# exists keeps its generator.
generator=""
[ -f build/CMakeCache.txt ] || generator="-GNinja"
cmake $generator -S . -B build -DCMAKE_BUILD_TYPE=Release > build.configure.log 2>&1 \
  || { cat build.configure.log; exit 1; }
cmake --build build -j"$JOBS" --target pbdvr
build/bin/pbdvr report thesis -o reports/thesis "$@"
echo "demo: open reports/thesis/README.md"

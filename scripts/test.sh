#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test:
#   1. Release build of everything, all ctest suites (unit, cli, slow), the Python tests;
#   2. AddressSanitizer + UndefinedBehaviorSanitizer build of the unit tests (clang when
#      present), run;
#   3. libFuzzer targets (CSV importer, session reader; built in stage 2) for a bounded time, when
#      clang is present;
#   4. clang-format check of every C++ file.
# Environment: JOBS (default: nproc), FUZZ_SECONDS (default 10 per target), SKIP_SANITIZERS=1.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-$(nproc)}
FUZZ_SECONDS=${FUZZ_SECONDS:-10}
fuzz_bin=""  # where the fuzz targets are, once a stage has built them
start=$(date +%s)
stamp() { echo "== [$(( $(date +%s) - start ))s] $*"; }
# A fresh build folder is configured for Ninja (scripts/install-deps.sh installs it); one that
# exists keeps its generator, so `cmake -S . -B build` as in the README still works on it.
generator() { [ -f "$1/CMakeCache.txt" ] || echo "-GNinja"; }

# The sanitizer build (stage 2), after every Release-build test. Tried and measured beside them
# (in the background, at nice 19): beside the Release tests, the capture, emulator and browser
# tests, which run in real time, missed samples and frames (six failures in one clean run);
# beside the workflow test, that test took 222 s instead of 101 s (Slurm's daemons are other
# sessions, which nice does not rank) and the build 690 s instead of 551 s. Its output goes to
# build-asan.build.log, printed if it fails; its process group ends with the script.
sanitizer_pid=""
sanitizer_cxx="c++"
fuzz_targets=()
start_sanitizer_build() {
  # clang when present (the fuzz stage needs it anyway): it builds the unit tests under
  # ASan+UBSan in about a quarter less CPU than GCC 12 (1416 s against 1800-2000 s measured on
  # the 2-core machine); the draws of every random generator are sequenced, so both compilers
  # give the same data.
  local sanitizer_compiler=()
  if command -v clang++ > /dev/null 2>&1; then
    sanitizer_compiler=(-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang)
    sanitizer_cxx="clang++"
  fi
  # With clang the libFuzzer targets are built here too (coverage only in the two libraries they
  # fuzz), instead of in a third build that compiled core and session again.
  if [ "$sanitizer_cxx" = "clang++" ]; then
    sanitizer_compiler+=(-DPBDVR_BUILD_FUZZERS=ON)
    fuzz_targets=(fuzz_csv fuzz_session)
  fi
  stamp "sanitizer build (ASan + UBSan, $sanitizer_cxx)"
  # The viewer's unit tests make their data with the Release build's pbdvr (PBDVR_TEST_BINARY):
  # the command-line program is not compiled a second time for them.
  # Its own process group (set -m), which the EXIT trap ends if the script stops first.
  set -m
  (
    cmake $(generator build-asan) -S . -B build-asan "${sanitizer_compiler[@]}" \
      -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1" -DPBDVR_SANITIZE=ON \
      -DPBDVR_BUILD_BENCHMARKS=OFF -DPBDVR_TEST_BINARY="$PWD/build/bin/pbdvr" \
      && cmake --build build-asan -j"$JOBS" --target pbdvr_unit_tests \
        "${fuzz_targets[@]}"
  ) > build-asan.build.log 2>&1 &
  sanitizer_pid=$!
  set +m
}
deps_pid=""
trap '[ -z "$sanitizer_pid" ] || kill -- -"$sanitizer_pid" 2> /dev/null || true
      [ -z "$deps_pid" ] || wait "$deps_pid" || true' EXIT
# wait_or_stop PID LOG WHAT: waits for a background stage; if it failed, prints the end of its
# log and stops the script.
wait_or_stop() {
  local status=0
  wait "$1" || status=$?
  if [ "$status" -ne 0 ]; then
    tail -n 150 "$2"
    echo "$3 failed (whole log: $2)" >&2
    exit 1
  fi
}
wait_for_sanitizer_build() {
  local pid=$sanitizer_pid
  sanitizer_pid=""
  wait_or_stop "$pid" build-asan.build.log "sanitizer build"
  stamp "sanitizer build done ($(grep -c '^\[' build-asan.build.log) steps)"
  [ ${#fuzz_targets[@]} -eq 0 ] || fuzz_bin=build-asan/bin
}

stamp "dependencies (build)"
scripts/install-deps.sh --build-only
# The packages only the tests need (chromium, Octave, Slurm, Snakemake, clang, ...) install
# while the Release build compiles: on a fresh machine they were most of the dependency stage
# (about 250 s here), which dpkg spends mostly unpacking and byte-compiling on one core. The
# build reads none of them. If the script stops first, the EXIT trap waits for it: a dpkg
# stopped halfway would leave the machine's packages half-configured.
stamp "dependencies (tests, in the background: install-deps.log)"
scripts/install-deps.sh > install-deps.log 2>&1 &
deps_pid=$!
wait_for_test_dependencies() {
  local pid=$deps_pid
  deps_pid=""
  wait_or_stop "$pid" install-deps.log "installing the test dependencies"
  stamp "dependencies (tests) done: $(tail -n 1 install-deps.log)"
}

stamp "release build"
# Unity builds (PBDVR_UNITY_BUILD): names that would clash in a batch, before the compiler.
/usr/bin/python3 scripts/check_unity_names.py
# Sources are listed in CMake, never globbed: a file no CMakeLists.txt names would not be built.
/usr/bin/python3 scripts/check_sources_listed.py
# No arrow back up: a module includes only those before it (CONTRIBUTING.md's module order).
/usr/bin/python3 scripts/check_module_order.py
# The benchmarks are built and run by scripts/bench.sh, not here: no test runs them, and they
# were 53 s of the build's compile time.
cmake $(generator build) -S . -B build -DCMAKE_BUILD_TYPE=Release -DPBDVR_BUILD_BENCHMARKS=OFF \
  > build.configure.log 2>&1 || { cat build.configure.log; exit 1; }
cmake --build build -j"$JOBS"
wait_for_test_dependencies

stamp "test readers (npm ci)"
npm ci --prefix tests/export/mcap_reader --no-audit --no-fund > /dev/null
# The viewer's packages (three, esbuild, Prettier, playwright-core for its browser test) were
# installed by the build's pbdvr_viewer_web (npm ci from apps/viewer/package-lock.json).

stamp "tests (release)"
ctest --test-dir build --output-on-failure -j"$JOBS" --timeout 600

# Python bindings against the CLI of the same build (python/README.md). Debian's interpreter;
# pytest exits 5 when it collects nothing, which fails this stage like any other failure.
stamp "tests (python)"
PYTHONPATH=build/python /usr/bin/python3 -m pytest -q -p no:cacheprovider python/tests
stamp "batch workflow (Snakemake locally and through a local Slurm)"
tests/workflow/run.sh

if [ "${SKIP_SANITIZERS:-0}" != "1" ]; then
  start_sanitizer_build
  wait_for_sanitizer_build
  stamp "tests (sanitizers)"
  # The unit tests, less eight that repeat one algorithm over many seeds or scenes (3 to 50 s
  # each under the sanitizers, 190 s of the stage's 465 s): they run in the Release stage, and
  # their code runs here in the smaller tests of the same modules.
  heavy='^(BaumWelch\.HeldOutLikelihoodNearTheGeneratingModel|BaumWelch\.SplitAndMergeHelpOnAnErgodicModel'
  heavy+='|Ch3Seeds\.EveryExperimentRecognisedOnSeeds1To5'
  heavy+='|Repair\.CollidingSectionIsReplannedAndTheRestKept|ProgramSim\.ThesisSceneWithPegInHoleRunsAtTheDocumentedPlacement'
  heavy+='|ProgramSim\.UnreachablePlaceIsNamed|LiveState\.OnlineGraspingGivesTheOfflineEvents'
  heavy+='|Selection\.WigglyDemoIsRejectedOnVariedRoutes)$'
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan -L unit -E "$heavy" --output-on-failure -j"$JOBS" --timeout 900
fi

if command -v clang++ > /dev/null 2>&1; then
  stamp "fuzzing (${FUZZ_SECONDS}s per target)"
  if [ -z "$fuzz_bin" ]; then
    # No sanitizer stage (SKIP_SANITIZERS=1): a build of the two fuzzed libraries only.
    fuzz_bin=build-fuzz/bin
    cmake $(generator build-fuzz) -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ \
      -DCMAKE_C_COMPILER=clang \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPBDVR_BUILD_FUZZERS=ON -DPBDVR_BUILD_TESTS=OFF \
      -DPBDVR_BUILD_BENCHMARKS=OFF -DPBDVR_ONLY="core;session" -DPBDVR_ONLY_COMMANDS="session" \
      > build-fuzz.configure.log 2>&1 || { cat build-fuzz.configure.log; exit 1; }
    cmake --build build-fuzz -j"$JOBS" --target fuzz_csv fuzz_session
  fi
  corpus=$(mktemp -d)
  mkdir -p "$corpus/csv" "$corpus/session"
  cp tests/fuzz/corpus/csv/* "$corpus/csv/"
  # Session seeds are made, not stored: real session files from the CSV seeds, by the Release
  # binary (the fuzz build compiles only the two fuzz targets).
  build/bin/pbdvr import tests/fuzz/corpus/csv/demos.csv -o "$corpus/session/demos.db"
  build/bin/pbdvr import tests/fuzz/corpus/csv/tracker.csv -o "$corpus/session/tracker.db"
  # Both targets at once, one per core (each fuzzer is single-threaded).
  fuzz() {
    "$fuzz_bin/fuzz_$1" -max_total_time="$FUZZ_SECONDS" -max_len=131072 -print_final_stats=0 \
      "$corpus/$1" > "$corpus/$1.log" 2>&1 || { cat "$corpus/$1.log"; return 1; }
    tail -n 2 "$corpus/$1.log"
  }
  fuzz csv &
  csv_pid=$!
  fuzz session &
  session_pid=$!
  fuzz_status=0
  wait "$csv_pid" || fuzz_status=1
  wait "$session_pid" || fuzz_status=1
  [ "$fuzz_status" -eq 0 ] || { echo "fuzzing found a failure (above)" >&2; exit 1; }
  rm -rf "$corpus" /tmp/pbdvr-fuzz-*
else
  stamp "fuzzing skipped: clang++ not found"
fi

stamp "clang-format check"
files=$(git ls-files '*.cc' '*.h' | grep -E '^(src|apps|tests|python)/')
clang-format --dry-run --Werror $files
# JavaScript (the MCAP test reader, the viewer and its browser test): Prettier from their lock
# files.
(cd tests/export/mcap_reader && npx --no-install prettier --check "*.mjs")
apps/viewer/node_modules/.bin/prettier --config apps/viewer/.prettierrc.json --check \
  "apps/viewer/src/*.js" "apps/viewer/src/*.css" apps/viewer/index.html \
  "apps/viewer/tools/*.mjs" "tests/viewer/browser/*.mjs" scripts/viewer-screenshots.mjs
stamp "all tests passed"

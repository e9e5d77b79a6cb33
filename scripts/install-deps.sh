#!/usr/bin/env bash
# Installs every Debian 12 package pbdvr builds, tests and draws figures with.
# Idempotent: when every package is already present it does nothing. Only apt-get, only Debian.
# Usage: scripts/install-deps.sh [--build-only]
set -euo pipefail

# What the Release build needs (compiler, libraries, Python headers for the bindings).
BUILD_PACKAGES=(
  # build tools
  build-essential cmake pkg-config git
  # Ninja compiles a module's objects while the modules it needs still link (Make waits for
  # them), which keeps both cores busy on the unity batches: scripts/test.sh and demo.sh use it
  ninja-build
  # numerics and geometry
  libeigen3-dev libceres-dev libsuitesparse-dev libopencv-dev libnlopt-cxx-dev
  libompl-dev libfcl-dev libccd-dev liburdfdom-dev libboost-dev libboost-math-dev
  # OMPL's CMake config links these without libompl-dev pulling them in
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libboost-program-options-dev libode-dev
  # storage, CLI, config, formatting
  libzstd-dev liblz4-dev zlib1g-dev
  libsqlite3-dev sqlite3 libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libfmt-dev
  libspdlog-dev
  # tests and benchmarks (compiled in the build)
  libgtest-dev libgmock-dev libbenchmark-dev python3
  # MATLAB .mat (v5/v7/v7.3) and NumPy .npz import
  libmatio-dev libzip-dev
  # Python bindings (python/)
  pybind11-dev python3-dev
)
# What only running the tests, the sanitizer and format checks and the figures needs.
TEST_PACKAGES=(
  # the sanitizer and fuzz builds (clang, its sanitizer runtimes) and the format check
  clang clang-format libclang-rt-14-dev
  # figures; the independent readers in the export tests: PyYAML; Node.js runs the MCAP
  # reader (npm ci)
  python3-matplotlib python3-numpy python3-yaml
  # the viewer's browser tests (tests/viewer/browser): Debian's chromium, headless, driven by
  # playwright-core from npm; fonts for the page's text in its screenshots
  chromium fonts-dejavu-core
  # Octave and h5py write the .mat test files
  octave python3-h5py
  # the Python side-by-side of the learning pipeline (scripts/bench_python_pipeline.py)
  python3-scipy python3-sklearn
  # the Python bindings' tests
  python3-pytest
  # batch workflow (workflow/): Snakemake, and a local single-node Slurm with accounting for
  # its tests (scripts/slurm-local.sh; iproute2 for its loopback-only network namespace)
  snakemake slurmctld slurmd slurmdbd slurm-client munge mariadb-server iproute2
)
# --build-only: the first group alone (scripts/test.sh installs the second during the build).
PACKAGES=("${BUILD_PACKAGES[@]}")
case "${1:-}" in
  --build-only) ;;
  "") PACKAGES+=("${TEST_PACKAGES[@]}") ;;
  *) echo "usage: scripts/install-deps.sh [--build-only]" >&2; exit 2 ;;
esac

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# Node.js and npm: the machine's own when present (any recent version), else Debian's.
if ! command -v node > /dev/null 2>&1 || ! command -v npm > /dev/null 2>&1; then
  PACKAGES+=(nodejs npm)
  missing+=(nodejs npm)
fi

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} missing packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"

#!/usr/bin/env bash
# MCAP export checked by an independent reader (ctest: export.mcap_independent_reader).
# Needs Node.js and the reader's packages: `npm ci --prefix tests/export/mcap_reader`
# (scripts/test.sh runs it). Usage: mcap_test.sh PBDVR_BINARY
set -euo pipefail
pbdvr=$1
py=${PBDVR_PYTHON:-python3}
here=$(cd "$(dirname "$0")" && pwd)
if [ ! -d "$here/mcap_reader/node_modules/@mcap/core" ]; then
  echo "mcap_test: run 'npm ci --prefix tests/export/mcap_reader' first" >&2
  exit 1
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
read_mcap() { node "$here/mcap_reader/read_mcap.mjs" "$1" > "$2"; }

# A session with glove, tracker, objects, object poses, events and frames.
"$pbdvr" synth ch3-exp2 --seed 3 -o "$tmp/raw.db" > /dev/null
"$pbdvr" grasping "$tmp/raw.db" -o "$tmp/take.db" > /dev/null  # events, contacts, object poses
for c in zstd lz4 none; do
  "$pbdvr" export "$tmp/take.db" --what mcap --mcap.compression "$c" --mcap.chunk_kib 64 \
    -o "$tmp/take_$c.mcap" > /dev/null
done
read_mcap "$tmp/take_zstd.mcap" "$tmp/take_zstd.json"
"$py" "$here/compare_mcap.py" session "$tmp/take.db" "$tmp/take_zstd.json"
for c in lz4 none; do
  read_mcap "$tmp/take_$c.mcap" "$tmp/take_$c.json"
  "$py" "$here/compare_mcap.py" session "$tmp/take.db" "$tmp/take_$c.json"
done

# Same input, same bytes.
"$pbdvr" export "$tmp/take.db" --what mcap --mcap.chunk_kib 64 -o "$tmp/again.mcap" > /dev/null
cmp "$tmp/take_zstd.mcap" "$tmp/again.mcap"

# A simulation and a trajectory with its joint trajectory.
"$pbdvr" tasks "$tmp/take.db" -o "$tmp/program.json" > /dev/null
"$pbdvr" simulate "$tmp/program.json" --robot puma560 -o "$tmp/sim" > /dev/null || true
if [ -f "$tmp/sim/joints.json" ]; then
  "$pbdvr" export "$tmp/sim" --what mcap -o "$tmp/sim.mcap" > /dev/null
  read_mcap "$tmp/sim.mcap" "$tmp/sim.json"
  "$py" "$here/compare_mcap.py" simulate "$tmp/sim" "$tmp/sim.json"
else
  echo "mcap_test: simulate wrote no joints.json" >&2
  exit 1
fi
echo "mcap_test: all MCAP checks passed"

#!/usr/bin/env bash
# ctest viewer.browser: the viewer page in Debian's headless chromium (playwright-core from
# apps/viewer's lock file; scripts/test.sh runs its npm ci, and so does the pbdvr_viewer_web
# build). Makes a ch3-exp2 session, a ch4-exp4 learn folder, a ch4-exp3 curve and a ch3-exp1
# simulation with pbdvr, then viewer_test.mjs opens them exported and served.
# Usage: run.sh PBDVR_BINARY BUNDLE_DIR
set -euo pipefail
pbdvr=$(realpath "$1")
bundle=$(realpath "$2")
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
py=${PBDVR_PYTHON:-/usr/bin/python3}
if [ ! -d "$root/apps/viewer/node_modules/playwright-core" ]; then
  echo "viewer test: run 'npm ci --prefix apps/viewer' first (or build pbdvr_viewer_web)" >&2
  exit 1
fi
for f in index.html viewer.js; do
  [ -f "$bundle/$f" ] || { echo "viewer test: $bundle/$f missing (build pbdvr_viewer_web)" >&2; exit 1; }
done
# Optional: where to write a screenshot of the ch3-exp2 session (README's picture).
shot=""
if [ -n "${PBDVR_VIEWER_SCREENSHOT:-}" ]; then shot=$(realpath -m "$PBDVR_VIEWER_SCREENSHOT"); fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
"$pbdvr" synth ch3-exp2 --seed 1 -o session.db > /dev/null
"$pbdvr" grasping session.db -o grasped.db > /dev/null  # the same virtual grasping the viewer runs
"$pbdvr" synth ch4-exp4 --seed 1 -o demos.csv > /dev/null
"$pbdvr" learn demos.csv -o learn > /dev/null
"$pbdvr" synth ch4-exp3 --seed 1 -o exp3 > /dev/null
"$pbdvr" nurbs fit exp3/demo.csv --method errbound --degree 3 --tolerance 0.005 -o curve.json \
  > /dev/null
# The editor's simulation check needs a scene: the experiment's box obstacle on a table.
"$py" - exp3/obstacle.json exp3/scene.json <<'PY'
import json, sys
o = json.load(open(sys.argv[1]))
table = {"name": "table", "role": "table", "shape": "plane", "colour": "grey",
         "pose": {"t": [0.35, 0.0, 0.0], "q": [1, 0, 0, 0]}, "size": {"x": 1.0, "y": 1.0}}
box = {"name": o["name"], "role": "obstacle", "shape": "box", "colour": "red",
       "pose": {"t": o["center"], "q": [1, 0, 0, 0]}, "size": dict(zip("xyz", o["size"]))}
json.dump({"name": "ch4-exp3", "objects": [table, box]}, open(sys.argv[2], "w"))
PY
"$pbdvr" synth ch3-exp1 --seed 1 -o exp1.db > /dev/null
"$pbdvr" tasks exp1.db --recompute --workspace "$root/datasets/scenes/ch3-exp1.json" \
  -o program.json > /dev/null
"$pbdvr" simulate program.json --robot puma560 -o sim > /dev/null

node "$here/nurbs_check.mjs" "$pbdvr" curve.json "$tmp"
cat > inputs.json <<JSON
{"pbdvr": "$pbdvr", "python": "$py", "truth": "$here/inputs_truth.py", "dir": "$tmp",
 "session": "$tmp/session.db", "grasped": "$tmp/grasped.db", "learn": "$tmp/learn", "demos": "$tmp/demos.csv",
 "curve": "$tmp/curve.json", "curve_scene": "$tmp/exp3/scene.json", "simulation": "$tmp/sim", "scene_exp1":
 "$root/datasets/scenes/ch3-exp1.json", "scene_exp2": "$root/datasets/scenes/ch3-exp2.json",
 "screenshot": "$shot"}
JSON
node "$here/viewer_test.mjs" "$bundle" "$tmp" inputs.json

#!/usr/bin/env bash
# Load time and frame rate of a 30-minute session in the viewer (issue 13: "opens in under 5 s
# and plays at 60 frames/s"): the ch3-exp2 session's tracker and glove records tiled to 1800 s
# (216,000 FASTRAK records at 120 Hz, 270,000 CyberGlove records at 150 Hz), imported, then
# opened exported and served in headless chromium. A measurement, not a ctest (about a minute).
# Usage: long_session.sh PBDVR_BINARY [MINUTES]
set -euo pipefail
pbdvr=$(realpath "$1")
minutes=${2:-30}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
py=${PBDVR_PYTHON:-/usr/bin/python3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
"$pbdvr" synth ch3-exp2 --seed 1 -o short.db > /dev/null
"$pbdvr" export short.db --what tracker -o tracker.csv > /dev/null
"$pbdvr" export short.db --what glove -o glove.csv > /dev/null
"$py" - "$minutes" <<'PY'
import csv, sys
seconds = float(sys.argv[1]) * 60
def tile(src, dst, tcol, rate):
    with open(src) as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    t0, t1 = float(body[0][tcol]), float(body[-1][tcol])
    period = t1 - t0 + 1.0 / rate
    count = int(round(seconds * rate))
    with open(dst, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(head)
        n = k = 0
        while n < count:
            for r in body:
                if n == count:
                    break
                r = list(r)
                r[tcol] = f"{float(r[tcol]) + k * period:.6f}"
                w.writerow(r)
                n += 1
            k += 1
tile("tracker.csv", "tracker_long.csv", 2, 120)
tile("glove.csv", "glove_long.csv", 1, 150)
PY
"$pbdvr" import tracker_long.csv glove_long.csv -o long.db > /dev/null
# The import has no registration: the short session's world_from_transmitter goes with it.
"$py" -c "
import sqlite3
a, b = sqlite3.connect('short.db'), sqlite3.connect('long.db')
b.executemany('INSERT OR REPLACE INTO frames VALUES (?, ?, ?)', a.execute('SELECT * FROM frames'))
b.commit()"
scene="$root/datasets/scenes/ch3-exp2.json"
start=$(date +%s.%N)
"$pbdvr" view long.db --scene "$scene" --export long.html > /dev/null
echo "pbdvr view --export: $(echo "$(date +%s.%N) - $start" | bc) s, $(du -m long.html | cut -f1) MB"
node "$here/long_session.mjs" "$pbdvr" "$tmp/long.db" "$scene" "$tmp/long.html"

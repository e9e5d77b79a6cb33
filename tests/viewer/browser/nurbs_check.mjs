// The page's NURBS evaluation (apps/viewer/src/nurbs.js, used while a control point is dragged)
// against the C++ library's: `pbdvr nurbs eval` on the fitted curve and on a rational variant,
// and local support: after `pbdvr nurbs edit --move`, the curve changes only on
// [u_i, u_{i+p+1}]. Usage: node nurbs_check.mjs PBDVR CURVE.json TMPDIR
import fs from "node:fs";
import path from "node:path";
import { execFileSync } from "node:child_process";
import { curvePoint, supportOf, domain } from "../../../apps/viewer/src/nurbs.js";

const [pbdvr, curvePath, tmp] = process.argv.slice(2);
const SAMPLES = 101;
let failures = 0;
const check = (ok, what) => {
  if (!ok) failures++;
  console.log(`${ok ? "ok  " : "FAIL"} nurbs: ${what}`);
};

function evalCpp(file) {
  const out = path.join(tmp, path.basename(file, ".json") + "_eval.csv");
  execFileSync(pbdvr, ["nurbs", "eval", file, "--samples", String(SAMPLES), "-o", out]);
  const [header, ...rows] = fs.readFileSync(out, "utf8").trim().split("\n");
  const cols = header.split(",");
  return rows.map((r) => {
    const v = r.split(",").map(Number);
    return {
      u: v[cols.indexOf("u")],
      p: [v[cols.indexOf("x")], v[cols.indexOf("y")], v[cols.indexOf("z")]],
    };
  });
}

function largestGap(curve, rows) {
  let worst = 0;
  for (const { u, p } of rows) {
    const q = curvePoint(curve, u);
    worst = Math.max(worst, Math.hypot(q[0] - p[0], q[1] - p[1], q[2] - p[2]));
  }
  return worst;
}

const curve = JSON.parse(fs.readFileSync(curvePath, "utf8"));
const gap = largestGap(curve, evalCpp(curvePath));
check(gap < 1e-9, `page and C++ agree on the fitted curve (largest gap ${gap.toExponential(2)} m)`);

const rational = structuredClone(curve);
rational.weights = curve.control_points.map((_, i) => 1 + 0.5 * Math.sin(i));
const rationalPath = path.join(tmp, "rational.json");
fs.writeFileSync(rationalPath, JSON.stringify(rational));
const rgap = largestGap(rational, evalCpp(rationalPath));
check(
  rgap < 1e-9,
  `page and C++ agree on a rational curve (largest gap ${rgap.toExponential(2)} m)`,
);

// Local support: move the control point with the shortest support (so that part of the curve
// must stay) with the C++ editor, and compare the two curves.
const spans = curve.control_points.map((_, i) => supportOf(curve, i));
const index = spans.reduce(
  (best, s, i) => (s[1] - s[0] < spans[best][1] - spans[best][0] ? i : best),
  0,
);
const movedPath = path.join(tmp, "moved_cpp.json");
execFileSync(pbdvr, [
  "nurbs",
  "edit",
  curvePath,
  "--move",
  String(index),
  "0.01",
  "-0.02",
  "0.03",
  "-o",
  movedPath,
]);
const moved = JSON.parse(fs.readFileSync(movedPath, "utf8"));
const [u0, u1] = supportOf(curve, index);
const [a, b] = domain(curve);
check(u1 - u0 < b - a, `point ${index}'s support [${u0}, ${u1}] is part of the domain`);
let outside = 0;
let inside = 0;
for (let s = 0; s <= 400; s++) {
  const u = a + ((b - a) * s) / 400;
  const p = curvePoint(curve, u);
  const q = curvePoint(moved, u);
  const d = Math.hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);
  if (u < u0 || u > u1) outside = Math.max(outside, d);
  else inside = Math.max(inside, d);
}
check(
  outside < 1e-12,
  `moving point ${index} leaves the curve outside [${u0.toFixed(3)}, ${u1.toFixed(3)}] (${outside.toExponential(2)} m)`,
);
check(inside > 1e-3, `and moves it inside (${(inside * 1000).toFixed(1)} mm)`);
process.exit(failures ? 1 : 0);

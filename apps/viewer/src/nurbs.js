// NURBS curves in the curve JSON of `pbdvr nurbs fit` ({degree, knots, control_points, weights?},
// datasets/README.md), evaluated in the page so that the editor redraws the curve while a control
// point is dragged. Rational points are evaluated by de Boor's algorithm on homogeneous
// coordinates (w x, w y, w z, w); the C++ side samples the same curve for the document's
// samples_m, and the browser test compares the two.

export function validateCurve(c) {
  const p = c.degree;
  if (!Number.isInteger(p) || p < 1) throw new Error("curve: 'degree' must be an integer >= 1");
  const n = c.control_points.length;
  if (c.knots.length !== n + p + 1) {
    throw new Error(`curve: ${c.knots.length} knots for ${n} control points of degree ${p}`);
  }
  if (c.weights && c.weights.length !== n) throw new Error("curve: one weight per control point");
}

// Knot span index k with U[k] <= u < U[k+1], restricted to [p, n-1] (n control points) so that
// u at the end of the domain belongs to the last non-empty span.
export function findSpan(knots, p, n, u) {
  if (u >= knots[n]) return n - 1;
  if (u <= knots[p]) return p;
  let lo = p;
  let hi = n;
  while (hi - lo > 1) {
    const mid = (lo + hi) >>> 1;
    if (knots[mid] <= u) lo = mid;
    else hi = mid;
  }
  return lo;
}

// Point of the curve at parameter u, written into out[0..2].
export function curvePoint(c, u, out = [0, 0, 0], scratch = null) {
  const p = c.degree;
  const U = c.knots;
  const P = c.control_points;
  const W = c.weights;
  const n = P.length;
  const k = findSpan(U, p, n, u);
  const d = scratch && scratch.length >= 4 * (p + 1) ? scratch : new Float64Array(4 * (p + 1));
  for (let j = 0; j <= p; j++) {
    const i = k - p + j;
    const w = W ? W[i] : 1;
    d[4 * j] = P[i][0] * w;
    d[4 * j + 1] = P[i][1] * w;
    d[4 * j + 2] = P[i][2] * w;
    d[4 * j + 3] = w;
  }
  for (let r = 1; r <= p; r++) {
    for (let j = p; j >= r; j--) {
      const i = k - p + j;
      const den = U[i + p - r + 1] - U[i];
      const a = den > 0 ? (u - U[i]) / den : 0;
      for (let m = 0; m < 4; m++) d[4 * j + m] = (1 - a) * d[4 * (j - 1) + m] + a * d[4 * j + m];
    }
  }
  const w = d[4 * p + 3];
  out[0] = d[4 * p] / w;
  out[1] = d[4 * p + 1] / w;
  out[2] = d[4 * p + 2] / w;
  return out;
}

export function domain(c) {
  return [c.knots[c.degree], c.knots[c.control_points.length]];
}

// count points at equal parameter steps over [u0, u1] (default: the whole domain), as a flat
// Float32Array of x, y, z.
export function sampleCurve(c, count, u0 = null, u1 = null) {
  const [a, b] = domain(c);
  const lo = u0 == null ? a : Math.max(a, u0);
  const hi = u1 == null ? b : Math.min(b, u1);
  const out = new Float32Array(3 * count);
  const pt = [0, 0, 0];
  const scratch = new Float64Array(4 * (c.degree + 1));
  for (let s = 0; s < count; s++) {
    const u = count > 1 ? lo + ((hi - lo) * s) / (count - 1) : lo;
    curvePoint(c, u, pt, scratch);
    out[3 * s] = pt[0];
    out[3 * s + 1] = pt[1];
    out[3 * s + 2] = pt[2];
  }
  return out;
}

// Local support: control point i moves the curve only for u in [U_i, U_{i+p+1}].
export function supportOf(c, i) {
  const [a, b] = domain(c);
  return [Math.max(a, c.knots[i]), Math.min(b, c.knots[i + c.degree + 1])];
}

export function cloneCurve(c) {
  const out = {
    degree: c.degree,
    knots: c.knots.slice(),
    control_points: c.control_points.map((q) => q.slice()),
  };
  if (c.weights) out.weights = c.weights.slice();
  for (const key of Object.keys(c)) if (!(key in out)) out[key] = structuredClone(c[key]);
  return out;
}

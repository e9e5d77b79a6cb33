// Pose tracks: a clock (ascending sample times) and 7 floats per sample (x, y, z, qw, qx, qy, qz,
// world_from_node). Sampling at time t finds the bracketing samples by binary search (tracks of a
// long session hold ~10^5 samples) with a cached last index so that playback, which moves forward
// a little each frame, usually finds it in one step; positions interpolate linearly, rotations by
// spherical interpolation along the shorter arc.

export class Track {
  constructor(times, poses, id) {
    if (poses.length !== times.length * 7) {
      throw new Error(`node ${id}: track has ${poses.length / 7} poses for ${times.length} times`);
    }
    this.times = times;
    this.poses = poses;
    this.last = 0;
  }

  // Index i with times[i] <= t < times[i+1], clamped to [0, n-1].
  index(t) {
    const times = this.times;
    const n = times.length;
    if (n === 0) return -1;
    if (t <= times[0]) return 0;
    if (t >= times[n - 1]) return n - 1;
    let i = this.last;
    if (i < n - 1 && times[i] <= t && t < times[i + 1]) return i;
    if (i + 1 < n - 1 && times[i + 1] <= t && t < times[i + 2]) return (this.last = i + 1);
    let lo = 0;
    let hi = n - 1; // invariant: times[lo] <= t < times[hi]
    while (hi - lo > 1) {
      const mid = (lo + hi) >>> 1;
      if (times[mid] <= t) lo = mid;
      else hi = mid;
    }
    return (this.last = lo);
  }

  // Writes the pose at time t into out (length 7) and returns out.
  sample(t, out) {
    const i = this.index(t);
    const p = this.poses;
    if (i < 0) return null;
    const n = this.times.length;
    if (i >= n - 1 || t <= this.times[0]) {
      for (let k = 0; k < 7; k++) out[k] = p[i * 7 + k];
      return out;
    }
    const t0 = this.times[i];
    const t1 = this.times[i + 1];
    const s = t1 > t0 ? (t - t0) / (t1 - t0) : 0;
    const a = i * 7;
    const b = a + 7;
    for (let k = 0; k < 3; k++) out[k] = p[a + k] + s * (p[b + k] - p[a + k]);
    slerp(p, a + 3, b + 3, s, out, 3);
    return out;
  }
}

// Spherical interpolation of quaternions (w, x, y, z) stored at q[a..a+3] and q[b..b+3].
export function slerp(q, a, b, s, out, o) {
  let bw = q[b];
  let bx = q[b + 1];
  let by = q[b + 2];
  let bz = q[b + 3];
  const aw = q[a];
  const ax = q[a + 1];
  const ay = q[a + 2];
  const az = q[a + 3];
  let dot = aw * bw + ax * bx + ay * by + az * bz;
  if (dot < 0) {
    // q and -q are the same rotation: take the shorter way round.
    dot = -dot;
    bw = -bw;
    bx = -bx;
    by = -by;
    bz = -bz;
  }
  let ka;
  let kb;
  if (dot > 0.9995) {
    ka = 1 - s;
    kb = s;
  } else {
    const theta = Math.acos(dot);
    const sin = Math.sin(theta);
    ka = Math.sin((1 - s) * theta) / sin;
    kb = Math.sin(s * theta) / sin;
  }
  let w = ka * aw + kb * bw;
  let x = ka * ax + kb * bx;
  let y = ka * ay + kb * by;
  let z = ka * az + kb * bz;
  const norm = Math.hypot(w, x, y, z) || 1;
  out[o] = w / norm;
  out[o + 1] = x / norm;
  out[o + 2] = y / norm;
  out[o + 3] = z / norm;
}

// Highlights over time ([{t0_s, t1_s, color}]): the colour active at t, or null. Sorted by t0 at
// load; a node has few of them (contacts, collisions), so a scan from the sorted start is enough.
export function activeHighlight(highlights, t) {
  if (!highlights) return null;
  let colour = null;
  for (const h of highlights) {
    if (h.t0_s > t) break;
    if (t <= h.t1_s) colour = h.color;
  }
  return colour;
}

// Scene documents made here, not by pbdvr: they test the page's own reading of the format
// (both numeric encodings, tracks, highlights, curves) and its load time on a document the size
// of a 30-minute session, independently of the C++ writer.

function b64(typed) {
  return Buffer.from(typed.buffer, typed.byteOffset, typed.byteLength).toString("base64");
}

// A hand whose segments and an object move along x: node "cube" goes from x = 0 to x = 0.5 over
// [0, 10] s; "seg0".."seg{segments-1}" circle around it. Poses are float32 base64 ("f32:"),
// the clock float64 ("f64:").
export function movingScene({ seconds = 10, rate = 60, segments = 3 } = {}) {
  const n = Math.round(seconds * rate) + 1;
  const times = new Float64Array(n);
  for (let i = 0; i < n; i++) times[i] = i / rate;
  const track = (f) => {
    const poses = new Float32Array(7 * n);
    for (let i = 0; i < n; i++) {
      const p = f(times[i]);
      poses.set(p, 7 * i);
    }
    return "f32:" + b64(poses);
  };
  const nodes = [
    {
      id: "cube",
      layer: "objects",
      label: "cube",
      shape: { type: "box", size_m: [0.05, 0.05, 0.05] },
      color: "#d08040",
      track: { clock: "display", poses: track((t) => [(0.5 * t) / seconds, 0, 0.025, 1, 0, 0, 0]) },
      highlights: [{ t0_s: 2, t1_s: 3, color: "#ff0000" }],
      info: { mass_kg: 0.1 },
    },
  ];
  for (let s = 0; s < segments; s++) {
    nodes.push({
      id: `seg${s}`,
      layer: "hand",
      label: `segment ${s}`,
      shape: { type: "capsule", radius_m: 0.008, length_m: 0.03 },
      color: "#e8c4a0",
      track: {
        clock: "display",
        poses: track((t) => {
          const a = t + (2 * Math.PI * s) / segments;
          const h = a / 2;
          return [
            (0.5 * t) / seconds + 0.1 * Math.cos(a),
            0.1 * Math.sin(a),
            0.1,
            Math.cos(h),
            0,
            0,
            Math.sin(h),
          ];
        }),
      },
    });
  }
  return {
    format: "pbdvr-view-scene",
    version: 1,
    title: "made: moving scene",
    frame: "world",
    units: { length: "m", time: "s" },
    sources: [],
    time: { start_s: 0, end_s: seconds },
    clocks: { display: "f64:" + b64(times) },
    layers: [
      { id: "objects", label: "Objects", visible: true },
      { id: "hand", label: "Hand", visible: true },
      { id: "demos", label: "Demonstrations", visible: true },
      { id: "curves", label: "Curves", visible: true },
      { id: "control_points", label: "Control points", visible: true },
    ],
    nodes,
    polylines: [
      {
        id: "demo0",
        layer: "demos",
        label: "demo 0",
        points_m: [0, 0, 0, 0.2, 0.1, 0.1, 0.4, 0, 0],
        color: "#40a0ff",
        width_px: 2,
        dashed: false,
        info: { cluster: 0 },
      },
    ],
    curves: [
      {
        id: "c0",
        layer: "curves",
        label: "cluster 0",
        nurbs: {
          degree: 3,
          knots: [0, 0, 0, 0, 0.5, 1, 1, 1, 1],
          control_points: [
            [0, 0, 0],
            [0.1, 0.2, 0.1],
            [0.2, 0.2, 0.2],
            [0.3, -0.1, 0.1],
            [0.4, 0, 0],
          ],
          weights: [1, 1, 2, 1, 1],
        },
        color: "#ffd24a",
        editable: true,
        info: {},
      },
    ],
    markers: [
      {
        id: "goal",
        layer: "objects",
        label: "goal",
        position_m: [0.4, 0, 0],
        color: "#ff4040",
        info: {},
      },
    ],
    events: [
      { t_s: 1, kind: "grasp", label: "grasp cube" },
      { t_s: 6, kind: "release", label: "release cube" },
      { t_s: 4, t_end_s: 4.5, kind: "gap", label: "tracker gap" },
    ],
    legend: [{ label: "cube", color: "#d08040" }],
    summary: "made scene",
  };
}

// A document the size of a 30-minute session at the display rate: 108,000 frames x 25 nodes.
export function largeScene({ minutes = 30, rate = 60, nodeCount = 25 } = {}) {
  return movingScene({ seconds: minutes * 60, rate, segments: nodeCount - 1 });
}

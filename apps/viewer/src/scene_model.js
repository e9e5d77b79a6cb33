// The scene document turned into three.js objects, one group per layer. The page draws what the
// document says: poses, highlights and curve samples come from C++; only the editor's curve is
// re-evaluated here (nurbs.js) while its control points move.
import * as THREE from "three";
import { numbers, tuples } from "./arrays.js";
import { Track, activeHighlight } from "./tracks.js";
import { shapeGeometry, nodeMaterial } from "./shapes.js";
import { makeLine, setLinePoints } from "./lines.js";
import { cloneCurve, sampleCurve, validateCurve } from "./nurbs.js";

const CURVE_SAMPLES = 200;

function setPose(object, p, o = 0) {
  object.position.set(p[o], p[o + 1], p[o + 2]);
  object.quaternion.set(p[o + 4], p[o + 5], p[o + 6], p[o + 3]); // three: (x, y, z, w)
}

export class SceneModel {
  constructor(doc) {
    this.doc = doc;
    this.root = new THREE.Group();
    this.layers = new Map();
    this.nodes = new Map();
    this.polylines = new Map();
    this.curves = new Map();
    this.markers = new Map();
    this.pickables = [];
    this.scratch = new Float64Array(7);
    for (const l of doc.layers || []) this.layer(l.id, l.label, l.visible !== false);
    const clocks = new Map();
    this.clocks = clocks;
    for (const [id, times] of Object.entries(doc.clocks || {})) {
      clocks.set(id, numbers(times, `clocks.${id}`));
    }
    for (const n of doc.nodes || []) this.addNode(n, clocks);
    for (const p of doc.polylines || []) this.addPolyline(p);
    for (const c of doc.curves || []) this.addCurve(c);
    for (const m of doc.markers || []) this.addMarker(m);
  }

  layer(id, label = id, visible = true) {
    let l = this.layers.get(id);
    if (!l) {
      const group = new THREE.Group();
      group.name = `layer:${id}`;
      group.visible = visible;
      this.root.add(group);
      l = { id, label, visible, group, count: 0 };
      this.layers.set(id, l);
    }
    return l;
  }

  setLayerVisible(id, visible) {
    const l = this.layers.get(id);
    if (!l) return;
    l.visible = visible;
    l.group.visible = visible;
  }

  pickable(object, kind, item) {
    object.userData.pick = { kind, id: item.id, label: item.label || item.id, info: item.info };
    this.pickables.push(object);
  }

  addNode(n, clocks) {
    const material = nodeMaterial(n.color, n.opacity);
    const mesh = new THREE.Mesh(shapeGeometry(n.shape, n.id), material);
    mesh.name = n.id;
    const entry = { item: n, mesh, material, base: material.color.clone(), track: null };
    if (n.track) {
      const times = clocks.get(n.track.clock);
      if (!times) throw new Error(`node ${n.id}: unknown clock "${n.track.clock}"`);
      entry.track = new Track(times, tuples(n.track.poses, 7, `node ${n.id} poses`), n.id);
    }
    if (n.pose) setPose(mesh, n.pose);
    if (n.highlights) {
      entry.highlights = n.highlights
        .map((h) => ({ t0_s: h.t0_s, t1_s: h.t1_s, color: new THREE.Color(h.color) }))
        .sort((a, b) => a.t0_s - b.t0_s);
    }
    const l = this.layer(n.layer || "objects");
    l.group.add(mesh);
    l.count++;
    this.nodes.set(n.id, entry);
    this.pickable(mesh, "node", n);
  }

  addPolyline(p) {
    const points = tuples(p.points_m, 3, `polyline ${p.id}`);
    if (points.length < 3) return;
    const line = makeLine(points, { color: p.color, width: p.width_px || 2, dashed: !!p.dashed });
    line.name = p.id;
    const l = this.layer(p.layer || "demos");
    l.group.add(line);
    l.count++;
    this.polylines.set(p.id, { item: p, line });
    this.pickable(line, "polyline", p);
  }

  addCurve(c) {
    validateCurve(c.nurbs);
    const nurbs = cloneCurve(c.nurbs);
    const samples = c.samples_m
      ? tuples(c.samples_m, 3, `curve ${c.id} samples`)
      : sampleCurve(nurbs, CURVE_SAMPLES);
    const line = makeLine(samples, { color: c.color || "#ffd24a", width: 3 });
    line.name = c.id;
    const l = this.layer(c.layer || "curves");
    l.group.add(line);
    l.count++;
    const cp = this.layer("control_points");
    const handles = [];
    const radius = this.controlPointRadius(nurbs);
    const geometry = new THREE.SphereGeometry(radius, 16, 12);
    nurbs.control_points.forEach((q, i) => {
      const m = new THREE.Mesh(
        geometry,
        new THREE.MeshStandardMaterial({ color: c.color || "#ffd24a", emissive: 0x222222 }),
      );
      m.position.set(q[0], q[1], q[2]);
      m.name = `${c.id}[${i}]`;
      m.userData.controlPoint = { curve: c.id, index: i };
      cp.group.add(m);
      cp.count++;
      handles.push(m);
      const w = nurbs.weights ? nurbs.weights[i] : 1;
      this.pickable(m, "control point", {
        id: m.name,
        label: `${c.label || c.id}: control point ${i}`,
        info: { x_m: q[0], y_m: q[1], z_m: q[2], weight: w },
      });
    });
    const polygon = makeLine(nurbs.control_points.flat(), {
      color: "#8a8f98",
      width: 1,
      dashed: true,
    });
    cp.group.add(polygon);
    const entry = { item: c, nurbs, line, handles, polygon, editable: !!c.editable };
    this.curves.set(c.id, entry);
    this.pickable(line, "curve", c);
  }

  controlPointRadius(nurbs) {
    const box = new THREE.Box3();
    for (const q of nurbs.control_points) box.expandByPoint(new THREE.Vector3(...q));
    const size = box.getSize(new THREE.Vector3()).length();
    return Math.min(0.02, Math.max(0.004, size / 80));
  }

  // Redraws a curve from its (edited) NURBS: the curve line, its control points, the polygon.
  refreshCurve(id) {
    const e = this.curves.get(id);
    setLinePoints(e.line, sampleCurve(e.nurbs, CURVE_SAMPLES));
    setLinePoints(e.polygon, e.nurbs.control_points.flat());
    e.nurbs.control_points.forEach((q, i) => {
      e.handles[i].position.set(q[0], q[1], q[2]);
      const pick = e.handles[i].userData.pick;
      pick.info = {
        x_m: q[0],
        y_m: q[1],
        z_m: q[2],
        weight: e.nurbs.weights ? e.nurbs.weights[i] : 1,
      };
    });
  }

  addMarker(m) {
    const geometry = new THREE.OctahedronGeometry(0.012);
    const mesh = new THREE.Mesh(
      geometry,
      new THREE.MeshStandardMaterial({ color: m.color || "#ff4040", emissive: 0x331010 }),
    );
    mesh.position.set(...m.position_m);
    mesh.name = m.id;
    const l = this.layer(m.layer || "markers");
    l.group.add(mesh);
    l.count++;
    this.markers.set(m.id, { item: m, mesh });
    this.pickable(mesh, "marker", m);
  }

  // Applies tracks and highlights for time t.
  update(t) {
    const p = this.scratch;
    for (const e of this.nodes.values()) {
      if (e.track && e.track.sample(t, p)) setPose(e.mesh, p);
      if (e.highlights) {
        const c = activeHighlight(e.highlights, t);
        e.material.color.copy(c || e.base);
        e.material.emissive.set(c ? 0x401010 : 0x000000);
      }
    }
  }

  // Live frames (live.js) set poses and highlight colours directly; null restores the colour.
  setNodePose(id, p) {
    const e = this.nodes.get(id);
    if (e && p && p.length === 7) setPose(e.mesh, p);
  }

  setNodeHighlight(id, colour) {
    const e = this.nodes.get(id);
    if (!e) return;
    if (colour) e.material.color.set(colour);
    else e.material.color.copy(e.base);
  }

  // The colour a node is drawn with now ("#rrggbb"), for the tests.
  nodeColor(id) {
    const e = this.nodes.get(id);
    return e ? `#${e.material.color.getHexString()}` : null;
  }

  nodePose(id) {
    const e = this.nodes.get(id);
    if (!e) return null;
    const { position: x, quaternion: q } = e.mesh;
    return [x.x, x.y, x.z, q.w, q.x, q.y, q.z];
  }

  // Counts for window.pbdvrViewer.summary() (datasets/README.md, "Page test interface").
  summary() {
    const nodesIn = (layer) => [...this.nodes.values()].filter((e) => e.item.layer === layer);
    let controlPoints = 0;
    for (const c of this.curves.values()) controlPoints += c.handles.length;
    const layers = {};
    for (const l of this.layers.values()) layers[l.id] = l.count;
    return {
      nodes: this.nodes.size,
      layers,
      objects: nodesIn("objects").map((e) => e.item.id),
      handSegments: nodesIn("hand").length,
      demos: [...this.polylines.values()].filter((p) => p.item.layer === "demos").length,
      controlPoints,
      robotLinks: nodesIn("robot").length,
    };
  }
}

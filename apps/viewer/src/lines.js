// Polylines with a width in pixels (WebGL's own lines are always 1 px): three's Line2. Their
// materials need the canvas size, kept in one list that the view updates on resize.
import * as THREE from "three";
import { Line2 } from "three/examples/jsm/lines/Line2.js";
import { LineGeometry } from "three/examples/jsm/lines/LineGeometry.js";
import { LineMaterial } from "three/examples/jsm/lines/LineMaterial.js";

const materials = new Set();
const resolution = new THREE.Vector2(800, 600);

export function setLineResolution(width, height) {
  resolution.set(width, height);
  for (const m of materials) m.resolution.copy(resolution);
}

export function makeLine(points, { color = "#ffffff", width = 2, dashed = false } = {}) {
  const material = new LineMaterial({
    color: new THREE.Color(color),
    linewidth: width,
    dashed,
    dashSize: 0.02,
    gapSize: 0.012,
    worldUnits: false,
  });
  material.resolution.copy(resolution);
  materials.add(material);
  const line = new Line2(new LineGeometry(), material);
  setLinePoints(line, points);
  return line;
}

// points: flat x, y, z values. A line needs two points: a single one is doubled.
export function setLinePoints(line, points) {
  let p = points;
  if (p.length === 3) p = [...p, ...p];
  const geometry = new LineGeometry();
  geometry.setPositions(p instanceof Float32Array ? p : Float32Array.from(p));
  line.geometry.dispose();
  line.geometry = geometry;
  if (line.material.dashed) line.computeLineDistances();
}

export function disposeLine(line) {
  line.geometry.dispose();
  materials.delete(line.material);
  line.material.dispose();
}

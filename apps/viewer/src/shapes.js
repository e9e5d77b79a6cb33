// Node shapes of the scene document, centred on the node frame. three.js builds cylinders and
// capsules along y; the document's axis is the node's z, so their geometry is turned once here.
import * as THREE from "three";
import { numbers } from "./arrays.js";

export function shapeGeometry(shape, id) {
  const what = `node ${id}: shape`;
  if (!shape || typeof shape.type !== "string") throw new Error(`${what}: no "type"`);
  switch (shape.type) {
    case "box": {
      const [x, y, z] = shape.size_m;
      return new THREE.BoxGeometry(x, y, z);
    }
    case "sphere":
      return new THREE.SphereGeometry(shape.radius_m, 24, 16);
    case "cylinder":
      return new THREE.CylinderGeometry(shape.radius_m, shape.radius_m, shape.length_m, 24).rotateX(
        Math.PI / 2,
      );
    case "capsule":
      // length_m is the straight part between the two hemisphere centres (FCL's convention).
      return new THREE.CapsuleGeometry(shape.radius_m, shape.length_m, 6, 16).rotateX(Math.PI / 2);
    case "mesh": {
      const g = new THREE.BufferGeometry();
      g.setAttribute(
        "position",
        new THREE.BufferAttribute(Float32Array.from(numbers(shape.positions_m, what)), 3),
      );
      if (shape.indices) g.setIndex(Array.from(numbers(shape.indices, what), (v) => v | 0));
      g.computeVertexNormals();
      return g;
    }
    default:
      throw new Error(`${what}: unknown type "${shape.type}"`);
  }
}

export function nodeMaterial(color, opacity) {
  const o = opacity == null ? 1 : opacity;
  return new THREE.MeshStandardMaterial({
    color: new THREE.Color(color || "#9aa4b0"),
    roughness: 0.6,
    metalness: 0.05,
    transparent: o < 1,
    opacity: o,
    depthWrite: o >= 1,
  });
}

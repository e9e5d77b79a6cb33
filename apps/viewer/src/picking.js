// Click to pick: a click that did not drag the camera picks the nearest visible item under the
// pointer (node, demonstration polyline, curve, control point or marker).
import * as THREE from "three";

export class Picker {
  constructor(view, model, onPick) {
    this.view = view;
    this.model = model;
    this.onPick = onPick;
    this.raycaster = new THREE.Raycaster();
    this.raycaster.params.Line2 = { threshold: 6 };
    const canvas = view.renderer.domElement;
    let down = null;
    canvas.addEventListener("pointerdown", (e) => (down = [e.clientX, e.clientY]));
    canvas.addEventListener("pointerup", (e) => {
      if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4) return;
      const hit = this.pickAt(e.clientX, e.clientY);
      this.onPick(hit ? hit.object.userData.pick : null, hit);
    });
  }

  pickAt(clientX, clientY) {
    const rect = this.view.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(
      ((clientX - rect.left) / rect.width) * 2 - 1,
      -((clientY - rect.top) / rect.height) * 2 + 1,
    );
    this.raycaster.setFromCamera(ndc, this.view.camera);
    this.raycaster.camera = this.view.camera;
    const visible = this.model.pickables.filter((o) => isShown(o));
    const hits = this.raycaster.intersectObjects(visible, false);
    return hits.length ? hits[0] : null;
  }
}

function isShown(object) {
  for (let o = object; o; o = o.parent) if (!o.visible) return false;
  return true;
}

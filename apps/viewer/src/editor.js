// NURBS editor (thesis experiment 3, figure 4.11): drag a control point (in the plane facing the
// camera; with Shift along world z), or type its coordinates and weight; the curve is
// re-evaluated as it moves and the span the point changes is highlighted: by local support,
// control point i moves the curve only on [u_i, u_{i+p+1}]. Undo/redo keep whole curve
// snapshots (a few dozen points). Save asks the server, which checks and writes the file; the
// page never writes anything itself.
import * as THREE from "three";
import { el } from "./dom.js";
import { cloneCurve, sampleCurve, supportOf } from "./nurbs.js";
import { makeLine, setLinePoints } from "./lines.js";

const SPAN_COLOUR = "#ff4fd8";

export class Editor {
  constructor(root, doc, model, view) {
    this.edit = doc.edit;
    this.model = model;
    this.view = view;
    this.entry = model.curves.get(doc.edit.curve);
    if (!this.entry) throw new Error(`edit: no curve "${doc.edit.curve}" in the document`);
    this.undoStack = [];
    this.redoStack = [];
    this.selected = -1;
    this.span = makeLine([0, 0, 0], { color: SPAN_COLOUR, width: 6 });
    this.span.visible = false;
    this.span.renderOrder = 2;
    model.layer("curves").group.add(this.span);
    this.build(root);
    this.installDrag();
    // With --scene/--robot the document carries the simulation verdict of the curve as loaded.
    if (doc.edit.check) this.showVerdict({ ok: true, status: null, check: doc.edit.check });
    window.addEventListener("keydown", (e) => {
      if (!(e.ctrlKey || e.metaKey) || e.target.tagName === "INPUT") return;
      if (e.key === "z" && !e.shiftKey) this.undo();
      else if (e.key === "y" || (e.key === "z" && e.shiftKey)) this.redo();
      else return;
      e.preventDefault();
    });
  }

  get nurbs() {
    return this.entry.nurbs;
  }

  build(root) {
    const coord = (axis) => {
      const input = el("input", { type: "number", step: "0.001", "data-axis": axis });
      input.addEventListener("change", () => this.typed());
      return input;
    };
    this.inputs = [coord(0), coord(1), coord(2)];
    this.weight = el("input", { id: "edit-weight", type: "number", step: "0.05", min: "0.01" });
    this.weight.addEventListener("change", () => this.typed());
    this.pointLabel = el("div", { class: "edit-point" }, "select a control point");
    this.verdict = el("div", { id: "edit-verdict", class: "verdict" });
    this.undoButton = el("button", { id: "undo", onclick: () => this.undo() }, "Undo");
    this.redoButton = el("button", { id: "redo", onclick: () => this.redo() }, "Redo");
    this.saveButton = el("button", { id: "save", onclick: () => this.save() }, "Save");
    root.append(
      el("h2", {}, "NURBS editor"),
      el("div", { class: "hint" }, "drag a point (Shift: along z) · span it changes in pink"),
      this.pointLabel,
      el(
        "div",
        { class: "coords" },
        "x ",
        this.inputs[0],
        " y ",
        this.inputs[1],
        " z ",
        this.inputs[2],
        " m",
      ),
      el("div", { class: "coords" }, "weight ", this.weight),
      el("div", { class: "buttons" }, this.undoButton, this.redoButton, this.saveButton),
      this.verdict,
    );
    this.refreshButtons();
  }

  installDrag() {
    const canvas = this.view.renderer.domElement;
    const raycaster = new THREE.Raycaster();
    const plane = new THREE.Plane();
    const hitPoint = new THREE.Vector3();
    let drag = null;
    const ray = (e) => {
      const r = canvas.getBoundingClientRect();
      const ndc = new THREE.Vector2(
        ((e.clientX - r.left) / r.width) * 2 - 1,
        -((e.clientY - r.top) / r.height) * 2 + 1,
      );
      raycaster.setFromCamera(ndc, this.view.camera);
      return raycaster;
    };
    canvas.addEventListener(
      "pointerdown",
      (e) => {
        if (e.button !== 0) return;
        const hits = ray(e).intersectObjects(
          this.entry.handles.filter((h) => h.parent.visible),
          false,
        );
        if (!hits.length) return;
        const index = hits[0].object.userData.controlPoint.index;
        this.select(index);
        const start = hits[0].object.position.clone();
        const normal = new THREE.Vector3();
        if (e.shiftKey) {
          // A vertical plane facing the camera: the pointer then moves the point along z only.
          this.view.camera.getWorldDirection(normal);
          normal.z = 0;
          if (normal.lengthSq() < 1e-9) normal.set(0, 1, 0);
          normal.normalize();
        } else {
          this.view.camera.getWorldDirection(normal);
        }
        plane.setFromNormalAndCoplanarPoint(normal, start);
        drag = { index, start, vertical: e.shiftKey, moved: false, pointer: e.pointerId };
        this.view.controls.enabled = false;
        canvas.setPointerCapture(e.pointerId);
        e.stopImmediatePropagation();
      },
      { capture: true },
    );
    canvas.addEventListener("pointermove", (e) => {
      if (!drag) return;
      if (!ray(e).ray.intersectPlane(plane, hitPoint)) return;
      const p = drag.vertical
        ? [drag.start.x, drag.start.y, hitPoint.z]
        : [hitPoint.x, hitPoint.y, hitPoint.z];
      if (!drag.moved) this.pushUndo();
      drag.moved = true;
      this.apply(drag.index, p);
    });
    const end = () => {
      if (!drag) return;
      canvas.releasePointerCapture(drag.pointer);
      drag = null;
      this.view.controls.enabled = true;
    };
    canvas.addEventListener("pointerup", end);
    canvas.addEventListener("pointercancel", end);
  }

  select(index) {
    this.selected = index;
    this.entry.handles.forEach((h, i) =>
      h.material.emissive.set(i === index ? 0x884400 : 0x222222),
    );
    this.showSelection();
    this.showSpan(index);
  }

  showSelection() {
    const i = this.selected;
    if (i < 0) return;
    const q = this.nurbs.control_points[i];
    this.pointLabel.textContent = `control point ${i} of ${this.nurbs.control_points.length}`;
    this.inputs.forEach((input, k) => (input.value = q[k].toFixed(4)));
    this.weight.value = String(this.nurbs.weights ? this.nurbs.weights[i] : 1);
  }

  showSpan(index) {
    const [u0, u1] = supportOf(this.nurbs, index);
    setLinePoints(this.span, sampleCurve(this.nurbs, 80, u0, u1));
    this.span.visible = true;
    this.span.userData.support = [u0, u1];
  }

  typed() {
    if (this.selected < 0) return;
    const p = this.inputs.map((input) => Number(input.value));
    const w = Number(this.weight.value);
    if (p.some((x) => !Number.isFinite(x)) || !(w > 0)) {
      this.showSelection();
      return;
    }
    this.pushUndo();
    if (w !== (this.nurbs.weights ? this.nurbs.weights[this.selected] : 1)) {
      if (!this.nurbs.weights) this.nurbs.weights = this.nurbs.control_points.map(() => 1);
      this.nurbs.weights[this.selected] = w;
    }
    this.apply(this.selected, p);
  }

  // What a drag does (window.pbdvrViewer.moveControlPoint): one undo step, then the move.
  move(index, p) {
    if (!(index >= 0 && index < this.nurbs.control_points.length)) {
      throw new Error(`control point ${index}: the curve has ${this.nurbs.control_points.length}`);
    }
    this.pushUndo();
    this.select(index);
    this.apply(index, p);
  }

  apply(index, p) {
    this.nurbs.control_points[index] = [p[0], p[1], p[2]];
    this.model.refreshCurve(this.entry.item.id);
    if (this.selected === index) this.showSelection();
    this.showSpan(index);
  }

  pushUndo() {
    this.undoStack.push(cloneCurve(this.nurbs));
    this.redoStack.length = 0;
    this.refreshButtons();
  }

  restore(from, to) {
    if (!from.length) return;
    to.push(cloneCurve(this.nurbs));
    this.entry.nurbs = from.pop();
    this.model.refreshCurve(this.entry.item.id);
    this.showSelection();
    if (this.selected >= 0) this.showSpan(this.selected);
    this.refreshButtons();
  }

  undo() {
    this.restore(this.undoStack, this.redoStack);
  }

  redo() {
    this.restore(this.redoStack, this.undoStack);
  }

  refreshButtons() {
    this.undoButton.disabled = !this.undoStack.length;
    this.redoButton.disabled = !this.redoStack.length;
  }

  // The curve JSON as `nurbs fit` writes it: weights only when the curve is rational.
  curveJson() {
    const c = this.nurbs;
    const out = {
      degree: c.degree,
      knots: c.knots.slice(),
      control_points: c.control_points.map((q) => q.slice()),
    };
    if (c.weights && c.weights.some((w) => w !== 1)) out.weights = c.weights.slice();
    return out;
  }

  async save() {
    const url = new URL(this.edit.save_url, window.location.href);
    if (this.edit.token) url.searchParams.set("token", this.edit.token);
    this.verdict.className = "verdict pending";
    this.verdict.textContent = "saving…";
    this.saveButton.disabled = true;
    let result;
    try {
      const res = await fetch(url, {
        method: "POST",
        headers: { "Content-Type": "application/json", "X-Pbdvr-Token": this.edit.token || "" },
        body: JSON.stringify(this.curveJson()),
      });
      const text = await res.text();
      let body = null;
      try {
        body = JSON.parse(text);
      } catch {
        body = { error: text };
      }
      // pbdvr's server answers {"saved": true, "check"?} or 400 {"error": one line}; 403 is text.
      result = { status: res.status, ok: res.ok && body.saved !== false && !body.error, ...body };
    } catch (err) {
      result = { status: 0, ok: false, message: `no answer from the server: ${err.message}` };
    }
    this.saveButton.disabled = false;
    this.showVerdict(result);
    this.lastSave = result;
    return result;
  }

  showVerdict(r) {
    this.verdict.replaceChildren();
    const check = r.check || null;
    const good = r.ok && (!check || check.passed !== false);
    this.verdict.className = `verdict ${good ? "ok" : "bad"}`;
    if (r.status != null) {
      this.verdict.append(
        el("div", {}, r.ok ? `saved ${r.file || ""}` : `refused (HTTP ${r.status})`),
      );
    }
    const message = r.error || r.message;
    if (message) this.verdict.append(el("div", {}, message));
    if (check) {
      this.verdict.append(
        el(
          "div",
          {},
          `simulation${check.robot ? ` (${check.robot})` : ""}: ${check.passed ? "passed" : "failed"}`,
        ),
      );
      if (check.summary) this.verdict.append(el("div", { class: "hint" }, check.summary));
      const failed = check.failed_waypoints || [];
      if (failed.length) {
        const list = failed
          .slice(0, 12)
          .map((w) => w.index)
          .join(", ");
        const more = failed.length > 12 ? ` and ${failed.length - 12} more` : "";
        this.verdict.append(el("div", {}, `failing waypoints: ${list}${more}`));
      }
      this.showColliding(failed);
    }
  }

  // Colliding waypoints from the server's verdict, drawn as red points on the curve.
  showColliding(list) {
    if (this.collidingGroup) this.collidingGroup.removeFromParent();
    this.collidingGroup = new THREE.Group();
    const geometry = new THREE.SphereGeometry(0.008, 12, 8);
    const material = new THREE.MeshStandardMaterial({ color: 0xff2020, emissive: 0x600000 });
    for (const w of list) {
      const p = Array.isArray(w) ? w : w && w.position_m;
      if (!p || p.length !== 3) continue;
      const m = new THREE.Mesh(geometry, material);
      m.position.set(p[0], p[1], p[2]);
      this.collidingGroup.add(m);
    }
    this.model.layer("markers").group.add(this.collidingGroup);
  }
}

// pbdvr viewer page (issue 13): loads the scene document, builds the three.js scene, and wires
// the timeline, layers, picking, the NURBS editor (document has `edit`) and the live view
// (document has `live`). window.pbdvrViewer is the test interface of datasets/README.md.
import * as THREE from "three";
import css from "./styles.css";
import { el } from "./dom.js";
import { loadDocument } from "./load.js";
import { SceneModel } from "./scene_model.js";
import { View } from "./view.js";
import { Panel } from "./panel.js";
import { Timeline } from "./timeline.js";
import { Picker } from "./picking.js";
import { Editor } from "./editor.js";
import { Live } from "./live.js";
import { downloadScreenshot } from "./screenshot.js";

function layout() {
  document.head.append(el("style", {}, css));
  const stage = el("div", { id: "stage" });
  const side = el("aside", { id: "panel" });
  const bar = el("footer", { id: "timeline" });
  const status = el("div", { id: "status" });
  document.body.append(el("div", { id: "app" }, side, el("main", {}, stage, status), bar));
  return { stage, side, bar, status };
}

function fail(api, ui, what, err) {
  api.error = `${what}: ${String((err && err.message) || err)}`;
  ui.status.textContent = api.error;
  ui.status.classList.add("error");
}

async function start() {
  const api = { ready: false, error: null };
  window.pbdvrViewer = api;
  const ui = layout();
  let loaded;
  try {
    const t0 = performance.now();
    loaded = await loadDocument(window);
    api.loadMs = performance.now() - t0;
  } catch (err) {
    fail(api, ui, "cannot load the scene", err);
    return;
  }
  try {
    build(api, ui, loaded);
  } catch (err) {
    // A document the page cannot draw (bad shape, track length) or no WebGL in this browser.
    fail(api, ui, "cannot show the scene", err);
  }
}

function build(api, ui, loaded) {
  const { doc } = loaded;
  document.title = `${doc.title || "scene"} · pbdvr viewer`;
  const t1 = performance.now();
  const model = new SceneModel(doc);
  const view = new View(ui.stage);
  view.scene.add(model.root);
  view.frame(model.root);
  api.buildMs = performance.now() - t1;

  let frames = 0;
  const timeline = new Timeline(ui.bar, doc, {
    frameStep: Timeline.frameStepOf(model.clocks),
    onTime: (t) => model.update(t),
  });
  const panel = new Panel(ui.side, doc, model, {
    onScreenshot: () => downloadScreenshot(view, doc),
  });
  panel.setGrid(view.gridCell);
  new Picker(view, model, (pick) => panel.showPick(pick));
  const editor = doc.edit ? new Editor(ui.side, doc, model, view) : null;
  const live = doc.live ? new Live(ui.side, doc, { model, view, timeline }) : null;
  // The load time in its own span: figures hide it (scripts/viewer-screenshots.mjs), so that the
  // same scene gives the same picture on every regeneration.
  const loadMs = (api.loadMs + api.buildMs).toFixed(0);
  ui.status.replaceChildren(
    `${doc.summary || ""}  ·  ${loaded.mode} page`,
    el("span", { class: "load-time" }, `, loaded in ${loadMs} ms`),
  );
  model.update(timeline.t);

  window.addEventListener("keydown", (e) => {
    if (e.target.tagName === "INPUT" || e.target.tagName === "SELECT") return;
    // Space on a focused button already clicks it (play after clicking play would toggle twice).
    if (e.key === " " && e.target.tagName === "BUTTON") return;
    if (e.key === " ") timeline.toggle();
    else if (e.key === "ArrowRight") timeline.stepBy(1);
    else if (e.key === "ArrowLeft") timeline.stepBy(-1);
    else return;
    e.preventDefault();
  });

  let last = performance.now();
  const loop = (now) => {
    timeline.advance(Math.min(0.25, (now - last) / 1000));
    last = now;
    const frame = live ? live.applyPending() : null;
    view.render();
    frames++;
    if (frames === 1) api.ready = true;
    if (frame) requestAnimationFrame(() => live.drawn(frame));
    requestAnimationFrame(loop);
  };
  requestAnimationFrame(loop);

  Object.assign(api, {
    summary: () => ({ ...model.summary(), time_s: timeline.t, frames }),
    setTime: (t) => timeline.set(t),
    live: () => (live ? live.summary() : null),
    nodePose: (id) => model.nodePose(id),
    nodeColor: (id) => model.nodeColor(id),
    curve: (id) => {
      if (editor && id === doc.edit.curve) return editor.curveJson();
      const c = model.curves.get(id);
      return c ? structuredClone(c.nurbs) : null;
    },
    // Test aid beyond the contract: where a world point is on screen (client pixels), so that a
    // test can click an object or drag a control point with the real mouse.
    project: (p) => {
      const v = new THREE.Vector3(p[0], p[1], p[2]).project(view.camera);
      const r = view.renderer.domElement.getBoundingClientRect();
      return [r.left + ((v.x + 1) / 2) * r.width, r.top + ((1 - v.y) / 2) * r.height];
    },
    moveControlPoint: (id, index, p) => {
      if (!editor || id !== doc.edit.curve) throw new Error(`curve ${id} is not being edited`);
      editor.move(index, p);
    },
  });
}

if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
else start();

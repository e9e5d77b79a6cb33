// The page on documents made by made_scenes.mjs: decoding of both numeric encodings, tracks,
// layers, picking with the mouse, the timeline controls, the screenshot button and the
// editor's drag, undo and redo (saving is checked against pbdvr's server in served_checks).
import fs from "node:fs";
import path from "node:path";
import { exportPage } from "../../../apps/viewer/tools/chromium.mjs";
import { movingScene } from "./made_scenes.mjs";
import {
  boxPixels,
  colourPixels,
  openViewer,
  canvasStats,
  summary,
  nodePose,
  project,
  slideTo,
  distance,
  drag,
} from "./page_checks.mjs";

export async function madeChecks(context, bundle, tmp, R) {
  const doc = movingScene();
  doc.edit = { curve: "c0", save_url: "save", token: "made" };
  const file = path.join(tmp, "made.html");
  fs.writeFileSync(file, exportPage(bundle, doc));
  const page = await context.newPage();
  const requests = [];
  page.on("request", (r) => requests.push(r.url()));
  const state = await openViewer(page, `file://${file}`);
  R.check(
    !state.error && !state.errors.length,
    "made scene: page loads",
    state.error || state.errors.join("; "),
  );
  const s = await summary(page);
  R.check(
    s.nodes === 4 && s.handSegments === 3 && s.demos === 1 && s.controlPoints === 5,
    "made scene: summary counts nodes, hand segments, demos, control points",
    JSON.stringify(s),
  );
  R.check(
    JSON.stringify(s.objects) === '["cube"]' && s.layers.control_points === 5,
    "made scene: objects and layer counts",
    JSON.stringify(s.layers),
  );
  const before = await canvasStats(page);
  R.check(
    before.fraction > 0.02,
    "made scene: canvas is not blank",
    `${(before.fraction * 100).toFixed(1)}% drawn`,
  );

  // Tracks: the cube goes from x = 0 to 0.5 over 10 s (float32 poses, float64 clock).
  await slideTo(page, 5.004);
  const cube = await nodePose(page, "cube");
  R.check(
    Math.abs(cube[0] - 0.2502) < 1e-5 && Math.abs(cube[2] - 0.025) < 1e-6,
    "made scene: time slider moves the cube along its track",
    `x ${cube[0].toFixed(5)}`,
  );
  const seg = await nodePose(page, "seg0");
  const a = 5.004;
  const expect = [0.25 * (a / 5) + 0.1 * Math.cos(a), 0.1 * Math.sin(a), 0.1];
  R.check(
    distance(seg, expect) < 2e-4,
    "made scene: a hand segment interpolates between samples",
    `${(distance(seg, expect) * 1000).toFixed(3)} mm off`,
  );
  const qnorm = Math.hypot(seg[3], seg[4], seg[5], seg[6]);
  R.check(
    Math.abs(qnorm - 1) < 1e-6 && Math.abs(Math.abs(seg[3]) - Math.abs(Math.cos(a / 2))) < 1e-3,
    "made scene: orientation slerped",
    `qw ${seg[3].toFixed(4)}`,
  );
  const readout = await page.textContent("#time-readout");
  R.check(readout.startsWith("5.004 s"), "made scene: current time shown", readout);

  await page.click("#step-forward");
  const stepped = (await summary(page)).time_s;
  R.check(
    Math.abs(stepped - (5.004 + 1 / 60)) < 1e-9,
    "made scene: frame step is one display sample",
    `${stepped.toFixed(4)} s`,
  );

  // Play at 2x from the start until half a second of scene has passed, pause.
  // (A loaded CI machine is slow to answer clicks, so the check waits on the page's time.)
  await page.selectOption("#speed", "2");
  await slideTo(page, 0);
  const wall0 = Date.now();
  await page.click("#play");
  await page.waitForFunction(() => window.pbdvrViewer.summary().time_s > 0.5);
  await page.click("#play");
  const wall = (Date.now() - wall0) / 1000;
  const played = (await summary(page)).time_s;
  await page.waitForTimeout(300);
  const still = (await summary(page)).time_s;
  // Frames longer than 0.25 s are clamped, so a slow machine plays slower, never faster.
  R.check(
    played > 0.5 && played <= 2 * wall + 1e-6 && still === played,
    "made scene: play at 2x advances time, pause stops it",
    `${played.toFixed(2)} s of scene in ${wall.toFixed(2)} s`,
  );

  // Layers: hiding the hand changes the picture, showing it again restores it.
  await slideTo(page, 5);
  const shown = await canvasStats(page);
  await page.uncheck('input[data-layer="hand"]');
  const hidden = await canvasStats(page);
  await page.check('input[data-layer="hand"]');
  const again = await canvasStats(page);
  R.check(
    hidden.sum !== shown.sum && again.sum === shown.sum,
    "made scene: layer hand hides and shows",
    `${shown.drawn} / ${hidden.drawn} / ${again.drawn} pixels`,
  );

  // Picking: click the cube on screen, the panel shows its name and info.
  const cubeAt = await project(page, (await nodePose(page, "cube")).slice(0, 3));
  await page.mouse.click(cubeAt[0], cubeAt[1]);
  const info = await page.textContent(".info");
  R.check(
    info.includes("cube") && info.includes("mass_kg"),
    "made scene: click picks the cube and shows its info",
    info.slice(0, 60),
  );

  // A demonstration is picked by clicking its line (at its middle vertex).
  const demoAt = await project(page, [0.2, 0.1, 0.1]);
  await page.mouse.click(demoAt[0], demoAt[1]);
  const demoInfo = await page.textContent(".info");
  R.check(
    demoInfo.includes("demo 0") && demoInfo.includes("cluster"),
    "made scene: click picks a demonstration and shows its info",
    demoInfo.slice(0, 60),
  );

  // Highlights over time: the cube is red over [2, 3] s (as contacts light phalanges).
  const reddish = () => boxPixels(page, [141, 255, 0, 49, 0, 49]);
  await slideTo(page, 2.5);
  await canvasStats(page);
  const lit = await reddish();
  await slideTo(page, 3.5);
  await canvasStats(page);
  const unlit = await reddish();
  R.check(
    lit > unlit + 200,
    "made scene: a highlight colours its node over its interval only",
    `${lit} red pixels at 2.5 s, ${unlit} at 3.5 s`,
  );

  // Screenshot button: a PNG download of the canvas.
  const [download] = await Promise.all([
    page.waitForEvent("download"),
    page.click("button.screenshot"),
  ]);
  const png = await fs.promises.readFile(await download.path());
  R.check(
    png.subarray(1, 4).toString() === "PNG" && png.length > 10000,
    "made scene: screenshot button downloads a PNG",
    `${png.length} bytes`,
  );

  // Editor: drag control point 2 with the mouse; only it changes; undo, redo.
  const original = await page.evaluate(() => window.pbdvrViewer.curve("c0"));
  const pinkBefore = await colourPixels(page, [0xff, 0x4f, 0xd8]);
  const from = await project(page, original.control_points[2]);
  await drag(page, from, [from[0] + 40, from[1] - 30]);
  const dragged = await page.evaluate(() => window.pbdvrViewer.curve("c0"));
  const changed = dragged.control_points.map(
    (q, i) => distance(q, original.control_points[i]) > 1e-9,
  );
  R.check(
    changed[2] && changed.filter(Boolean).length === 1,
    "made scene: mouse drag moves control point 2 only",
    `moved ${(distance(dragged.control_points[2], original.control_points[2]) * 1000).toFixed(1)} mm`,
  );
  R.check(
    JSON.stringify(dragged.knots) === JSON.stringify(original.knots) &&
      JSON.stringify(dragged.weights) === JSON.stringify(original.weights),
    "made scene: knots and weights unchanged by the drag",
  );
  const pinkAfter = await colourPixels(page, [0xff, 0x4f, 0xd8]);
  R.check(
    pinkBefore === 0 && pinkAfter > 30,
    "made scene: the span the point changes is drawn in pink",
    `${pinkBefore} -> ${pinkAfter} pixels`,
  );
  const span = await page.textContent(".edit-point");
  R.check(span.includes("control point 2"), "made scene: the dragged point is selected", span);
  await page.click("#undo");
  const undone = await page.evaluate(() => window.pbdvrViewer.curve("c0"));
  R.check(
    JSON.stringify(undone) === JSON.stringify(original),
    "made scene: undo restores the curve",
  );
  await page.click("#redo");
  const redone = await page.evaluate(() => window.pbdvrViewer.curve("c0"));
  R.check(
    JSON.stringify(redone) === JSON.stringify(dragged),
    "made scene: redo reapplies the drag",
  );
  await page.fill("#edit-weight", "3");
  await page.dispatchEvent("#edit-weight", "change");
  const weighted = await page.evaluate(() => window.pbdvrViewer.curve("c0"));
  R.check(
    weighted.weights[2] === 3 &&
      weighted.weights.filter((w, i) => w !== original.weights[i]).length === 1,
    "made scene: weight edit changes that weight only",
  );

  // A document the page cannot draw says why on the page (and in the test interface).
  const bad = movingScene();
  bad.nodes[0].shape = { type: "torus" };
  const badFile = path.join(tmp, "bad.html");
  fs.writeFileSync(badFile, exportPage(bundle, bad));
  const badPage = await context.newPage();
  const badState = await openViewer(badPage, `file://${badFile}`);
  const shownError = await badPage.textContent("#status");
  R.check(
    /unknown type "torus"/.test(badState.error || "") && shownError.includes("torus"),
    "made scene: a bad document's error is shown",
    shownError,
  );
  await badPage.close();

  const external = requests.filter(
    (u) => !u.startsWith("file:") && !u.startsWith("data:") && !u.startsWith("blob:"),
  );
  R.check(
    external.length === 0,
    "made scene: the exported page makes no network request",
    external.join(" "),
  );
  await page.close();
}

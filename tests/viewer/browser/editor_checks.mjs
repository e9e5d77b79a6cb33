// The NURBS editor served by `pbdvr view CURVE --edit`: drag a control point with the mouse,
// save through the server, and check the file on disk (only that point changed, `pbdvr nurbs
// info` reads it); undo and save again restores it. Then the server's security rules.
import fs from "node:fs";
import path from "node:path";
import { execFileSync } from "node:child_process";
import { serveView } from "./pbdvr_cli.mjs";
import { openViewer, project, drag, distance } from "./page_checks.mjs";
import { securityChecks } from "./security_checks.mjs";

async function saveAndWait(page) {
  await page.click("#save");
  await page.waitForFunction(() => {
    const v = document.getElementById("edit-verdict");
    return v && !v.classList.contains("pending") && v.textContent.length > 0;
  });
  return {
    text: await page.textContent("#edit-verdict"),
    ok: await page.evaluate(() => document.getElementById("edit-verdict").classList.contains("ok")),
  };
}

export async function editorChecks(context, inputs, R) {
  const file = path.join(inputs.dir, "edited.json");
  fs.copyFileSync(inputs.curve, file);
  const original = JSON.parse(fs.readFileSync(file, "utf8"));
  const server = await serveView(inputs, [file], ["--edit"]);
  try {
    const page = await context.newPage();
    const state = await openViewer(page, server.url);
    R.check(
      !state.error && (await page.locator("#save").count()) === 1,
      "editor (served): page loads with the editor",
      state.error || "",
    );
    const curveId = await editedCurveId(page, server.url);
    const k = 2;
    const start = await page.evaluate(([c]) => window.pbdvrViewer.curve(c), [curveId]);
    R.check(
      start && JSON.stringify(start.control_points) === JSON.stringify(original.control_points),
      "editor (served): the page edits the curve from the file",
      `curve ${curveId}`,
    );
    const from = await project(page, start.control_points[k]);
    await drag(page, from, [from[0] + 45, from[1] - 35]);
    const moved = await page.evaluate(([c]) => window.pbdvrViewer.curve(c), [curveId]);
    const span = await page.textContent(".edit-point");
    R.check(
      span.includes(`control point ${k}`),
      "editor (served): mouse selects the control point",
      span,
    );
    const verdict = await saveAndWait(page);
    R.check(verdict.ok, "editor (served): save accepted", verdict.text);
    const saved = JSON.parse(fs.readFileSync(file, "utf8"));
    const changed = saved.control_points.map(
      (q, i) => JSON.stringify(q) !== JSON.stringify(original.control_points[i]),
    );
    R.check(
      changed[k] && changed.filter(Boolean).length === 1,
      `editor (served): the saved curve differs from the original in point ${k} only`,
      `moved ${(distance(saved.control_points[k], original.control_points[k]) * 1000).toFixed(1)} mm`,
    );
    R.check(
      JSON.stringify(saved.control_points[k]) === JSON.stringify(moved.control_points[k]),
      "editor (served): the file holds the point as dragged",
    );
    R.check(
      saved.degree === original.degree &&
        JSON.stringify(saved.knots) === JSON.stringify(original.knots) &&
        JSON.stringify(saved.weights) === JSON.stringify(original.weights),
      "editor (served): degree, knots and weights unchanged",
    );
    let info = "";
    try {
      info = execFileSync(inputs.pbdvr, ["nurbs", "info", file]).toString();
    } catch (err) {
      info = "";
    }
    R.check(
      /control points\s+\d+/.test(info),
      "editor (served): pbdvr nurbs info reads the saved curve",
      info.split("\n")[1] || "failed",
    );
    await page.click("#undo");
    const back = await saveAndWait(page);
    const restored = JSON.parse(fs.readFileSync(file, "utf8"));
    R.check(
      back.ok &&
        JSON.stringify(restored.control_points) === JSON.stringify(original.control_points),
      "editor (served): undo and save restore the original points",
    );
    // A curve the server refuses (a coordinate that is not a number): the page shows the
    // refusal and the server's message, the file stays as it was.
    const kept = fs.readFileSync(file);
    await page.evaluate(([c]) => window.pbdvrViewer.moveControlPoint(c, 0, [NaN, 0, 0]), [curveId]);
    const refused = await saveAndWait(page);
    R.check(
      !refused.ok &&
        /refused \(HTTP 400\)/.test(refused.text) &&
        /control_points\[0\]/.test(refused.text),
      "editor (served): a refused save shows the server's message",
      refused.text.slice(0, 100),
    );
    R.check(
      Buffer.compare(kept, fs.readFileSync(file)) === 0,
      "editor (served): the refused save left the file untouched",
    );
    await page.close();
    await securityChecks(inputs, server.url, file, R);
  } finally {
    await server.stop();
  }
  await checkedEditorChecks(context, inputs, R);
}

// With --robot and --scene each save re-runs the simulation: the page shows the verdict of the
// curve as loaded and of each save, and lists the failing waypoints the server names.
async function checkedEditorChecks(context, inputs, R) {
  const file = path.join(inputs.dir, "checked.json");
  fs.copyFileSync(inputs.curve, file);
  const server = await serveView(
    inputs,
    [file],
    ["--edit", "--robot", "puma560", "--scene", inputs.curve_scene],
  );
  try {
    const page = await context.newPage();
    const state = await openViewer(page, server.url);
    R.check(!state.error, "editor with simulation (served): page loads", state.error || "");
    const first = await page.textContent("#edit-verdict");
    R.check(
      /simulation \(puma560\): (passed|failed)/.test(first),
      "editor with simulation: the loaded curve's verdict shown",
      first.slice(0, 90),
    );
    const curveId = await editedCurveId(page, server.url);
    const start = await page.evaluate(([c]) => window.pbdvrViewer.curve(c), [curveId]);
    const from = await project(page, start.control_points[3]);
    await drag(page, from, [from[0], from[1] - 40]);
    const replies = [];
    page.on("response", async (r) => {
      if (r.request().method() === "POST") replies.push(await r.json());
    });
    const verdict = await saveAndWait(page);
    await page.waitForTimeout(100);
    const reply = replies[0];
    const failed = reply && reply.check ? reply.check.failed_waypoints.length : -1;
    const shown =
      reply &&
      reply.check &&
      (reply.check.passed
        ? /passed/.test(verdict.text)
        : /failed/.test(verdict.text) &&
          verdict.text.includes(`failing waypoints: ${reply.check.failed_waypoints[0].index}`));
    R.check(
      reply && reply.saved && shown,
      "editor with simulation: each save shows the server's verdict and failing waypoints",
      `${failed} failing waypoints; ${verdict.text.slice(0, 80)}`,
    );
    await page.close();
  } finally {
    await server.stop();
  }
}

// The curve the document says is being edited (`edit.curve`), from the served scene.json.
async function editedCurveId(page, url) {
  return page.evaluate(async (u) => {
    const s = new URL("scene.json", u);
    s.search = new URL(u).search;
    const doc = await (await fetch(s)).json();
    return doc.edit.curve;
  }, url);
}

// The viewer on pbdvr's own inputs, exported (`pbdvr view --export`) and served (`pbdvr view`):
// what the page shows against what the inputs hold (read by inputs_truth.py, not by pbdvr).
import fs from "node:fs";
import path from "node:path";
import { truth, exportView, serveView } from "./pbdvr_cli.mjs";
import { openViewer, canvasStats, summary, nodePose, slideTo, distance } from "./page_checks.mjs";
import { editorChecks } from "./editor_checks.mjs";

// Both forms of one input: the same checks on the exported file and on the served page.
async function bothModes(context, inputs, name, paths, R, checks) {
  const file = path.join(inputs.dir, `${name}.html`);
  exportView(inputs, paths, file);
  const server = await serveView(inputs, paths);
  try {
    for (const [mode, url] of [
      ["exported", `file://${file}`],
      ["served", server.url],
    ]) {
      const page = await context.newPage();
      const external = [];
      page.on("request", (r) => {
        const u = r.url();
        if (
          !u.startsWith("file:") &&
          !u.startsWith("data:") &&
          !u.startsWith(new URL(server.url).origin)
        )
          external.push(u);
      });
      const failedRequests = [];
      page.on("response", (r) => {
        if (r.status() >= 400) failedRequests.push(`${r.status()} ${r.url()}`);
      });
      const state = await openViewer(page, url);
      const label = `${name} (${mode})`;
      R.check(
        !state.error && !state.errors.length,
        `${label}: page loads`,
        state.error || state.errors.join("; ") || `ready in ${state.readyMs} ms`,
      );
      if (!state.error) {
        const pixels = await canvasStats(page);
        R.check(
          pixels.fraction > 0.02,
          `${label}: canvas is not blank`,
          `${(pixels.fraction * 100).toFixed(1)}% drawn`,
        );
        await checks(page, label, mode);
      }
      R.check(
        failedRequests.length === 0,
        `${label}: every request the page makes is answered`,
        failedRequests.join(" "),
      );
      R.check(
        external.length === 0,
        `${label}: no request leaves the page's own origin`,
        external.join(" "),
      );
      await page.close();
    }
  } finally {
    await server.stop();
  }
}

async function sessionChecks(context, inputs, R) {
  // A carry from the session's grasping (the viewer runs the same grasping on the raw session).
  const first = truth(inputs, "session", inputs.grasped);
  const grasp = first.events.find((e) => e.kind === "grasp");
  const release = first.events.find(
    (e) => e.kind === "release" && e.object === grasp.object && e.t_s > grasp.t_s,
  );
  const t0 = grasp.t_s - 0.5;
  const t1 = grasp.t_s + 0.25 * (release.t_s - grasp.t_s);
  const t2 = grasp.t_s + 0.75 * (release.t_s - grasp.t_s);
  const dt = 1 / 30;
  const t3 = release.t_s + 0.5;
  const T = truth(inputs, "session", inputs.grasped, [t0, t1, t1 - dt, t2, t2 - dt, t3]);
  await bothModes(
    context,
    inputs,
    "ch3-exp2-session",
    [inputs.session],
    R,
    async (page, label, mode) => {
      const s = await summary(page);
      R.check(
        JSON.stringify([...s.objects].sort()) === JSON.stringify(T.objects),
        `${label}: the session's objects`,
        s.objects.join(", "),
      );
      R.check(
        s.handSegments >= 16,
        `${label}: hand drawn as palm and phalanges`,
        `${s.handSegments} segments`,
      );
      R.check(s.layers.stations >= 1, `${label}: tracker stations`, `${s.layers.stations}`);
      const events = await page.locator(".events .event").count();
      R.check(
        events >= T.events.length,
        `${label}: timeline shows the grasps and releases`,
        `${events} events for ${T.events.length} in the session`,
      );

      const at = async (t) => {
        await slideTo(page, t);
        return {
          palm: await nodePose(page, "hand/palm"),
          object: await nodePose(page, grasp.object),
        };
      };
      const before = await at(t0);
      const a = await at(t1);
      const b = await at(t2);
      const key = (t) => String(t);
      const truthAt = (t) => T.object_poses[grasp.object][key(t)];
      // Between display samples the page interpolates; allow the motion over two display frames.
      const slack = (t) => distance(truthAt(t), truthAt(t - dt)) + 0.002;
      R.check(
        distance(before.object, truthAt(t0)) < 0.002,
        `${label}: ${grasp.object} at rest before its grasp`,
        `${(distance(before.object, truthAt(t0)) * 1000).toFixed(2)} mm off`,
      );
      R.check(
        distance(a.object, truthAt(t1)) < slack(t1) && distance(b.object, truthAt(t2)) < slack(t2),
        `${label}: slider moves ${grasp.object} as the session's grasping says`,
        `${(distance(a.object, truthAt(t1)) * 1000).toFixed(1)}, ${(distance(b.object, truthAt(t2)) * 1000).toFixed(1)} mm off`,
      );
      const after = await at(t3);
      R.check(
        distance(after.object, truthAt(t3)) < 0.002,
        `${label}: ${grasp.object} stays where it was released`,
        `${(distance(after.object, truthAt(t3)) * 1000).toFixed(2)} mm off`,
      );
      R.check(
        distance(a.object, b.object) > 0.05,
        `${label}: ${grasp.object} is carried`,
        `${(distance(a.object, b.object) * 100).toFixed(1)} cm`,
      );
      // The palm moves rigidly with the hand's tracker receiver: the receiver's position in the
      // palm frame is the same at t1 and t2.
      const inPalm = (palm, r) =>
        rotateInverse(palm.slice(3), [r[0] - palm[0], r[1] - palm[1], r[2] - palm[2]]);
      const o1 = inPalm(a.palm, T.receiver[key(t1)]);
      const o2 = inPalm(b.palm, T.receiver[key(t2)]);
      const rslack = distance(T.receiver[key(t2)], T.receiver[key(t2 - dt)]) + 0.003;
      R.check(
        distance(o1, o2) < rslack,
        `${label}: the palm follows the tracker station`,
        `receiver offset changes by ${(distance(o1, o2) * 1000).toFixed(1)} mm`,
      );
      R.check(
        distance(a.palm, b.palm) > 0.05 && distance(a.palm, a.object) < 0.25,
        `${label}: the hand moves with the object it holds`,
        `palm moved ${(distance(a.palm, b.palm) * 100).toFixed(1)} cm`,
      );
      if (mode === "exported" && inputs.screenshot) {
        await slideTo(page, t1);
        await page.waitForTimeout(200);
        await page.screenshot({ path: inputs.screenshot });
        R.note(`screenshot: ${inputs.screenshot}`);
      }
    },
  );
}

function rotateInverse(q, v) {
  // v rotated by the inverse of unit quaternion q = (w, x, y, z).
  const [w, x, y, z] = [q[0], -q[1], -q[2], -q[3]];
  const tx = 2 * (y * v[2] - z * v[1]);
  const ty = 2 * (z * v[0] - x * v[2]);
  const tz = 2 * (x * v[1] - y * v[0]);
  return [
    v[0] + w * tx + (y * tz - z * ty),
    v[1] + w * ty + (z * tx - x * tz),
    v[2] + w * tz + (x * ty - y * tx),
  ];
}

async function learnChecks(context, inputs, R) {
  const T = truth(inputs, "learn", inputs.learn);
  // The demonstrations CSV beside the folder: the viewer draws them coloured by cluster.
  await bothModes(
    context,
    inputs,
    "ch4-exp4-learn",
    [inputs.learn, inputs.demos],
    R,
    async (page, label) => {
      const s = await summary(page);
      R.check(
        s.demos === T.demos,
        `${label}: every demonstration drawn`,
        `${s.demos} of ${T.demos}`,
      );
      R.check(
        s.layers.curves === T.curves && s.controlPoints === T.control_points,
        `${label}: one NURBS per cluster with its control points`,
        `${s.layers.curves} curves, ${s.controlPoints} control points; the folder has ${T.curves}, ${T.control_points}`,
      );
      const legend = await page.textContent(".legend");
      R.check(
        /reject/i.test(legend) || /select/i.test(legend),
        `${label}: legend tells selected and rejected demonstrations apart`,
        legend.slice(0, 80),
      );
    },
  );
}

async function curveChecks(context, inputs, R) {
  const T = truth(inputs, "curve", inputs.curve);
  await bothModes(context, inputs, "ch4-exp3-curve", [inputs.curve], R, async (page, label) => {
    const s = await summary(page);
    R.check(
      s.controlPoints === T.control_points && s.layers.curves >= 1,
      `${label}: the curve and its control points`,
      `${s.controlPoints} of ${T.control_points}`,
    );
  });
}

// The document inside an exported page (for node ids the summary does not list).
export function exportedDocument(file) {
  const html = fs.readFileSync(file, "utf8");
  const m = html.match(/<script id="pbdvr-scene" type="application\/json">([\s\S]*?)<\/script>/);
  return JSON.parse(m[1]);
}

async function simulationChecks(context, inputs, R) {
  const T = truth(inputs, "simulation", inputs.simulation);
  let links = null;
  await bothModes(
    context,
    inputs,
    "ch3-exp1-simulation",
    [inputs.simulation],
    R,
    async (page, label) => {
      if (!links) {
        const doc = exportedDocument(path.join(inputs.dir, "ch3-exp1-simulation.html"));
        links = doc.nodes.filter((n) => n.layer === "robot" && n.track).map((n) => n.id);
      }
      const s = await summary(page);
      R.check(
        s.robotLinks === T.links.length && T.links.every((l) => links.some((id) => id.endsWith(l))),
        `${label}: the ${T.robot}'s links with a body`,
        `${s.robotLinks} robot nodes; the model has ${T.links.join(", ")}`,
      );
      const end = Number(await page.getAttribute("#time-slider", "max"));
      R.check(
        Math.abs(end - T.t_end) < 0.05,
        `${label}: timeline spans the joint trajectory`,
        `${end.toFixed(2)} s, joints.json ${T.t_end.toFixed(2)} s`,
      );
      const posesAt = async (t) => {
        await slideTo(page, t);
        return Promise.all(links.map((id) => nodePose(page, id)));
      };
      const p0 = await posesAt(0);
      const p1 = await posesAt(T.t_end / 2);
      const moved = p0.map((p, i) => distance(p, p1[i]));
      R.check(
        Math.max(...moved) > 0.02,
        `${label}: the slider moves the robot's links`,
        `largest move ${(Math.max(...moved) * 100).toFixed(1)} cm`,
      );
    },
  );
}

export async function pbdvrChecks(context, inputs, tmp, R) {
  for (const [name, step] of [
    ["session", sessionChecks],
    ["learn", learnChecks],
    ["curve", curveChecks],
    ["simulation", simulationChecks],
    ["editor and server", editorChecks],
  ]) {
    const t0 = Date.now();
    await step(context, inputs, R);
    R.note(`(${name}: ${((Date.now() - t0) / 1000).toFixed(1)} s)`);
  }
}

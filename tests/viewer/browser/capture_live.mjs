// `pbdvr capture --view` in the browser: the emulators replay the ch3-exp2 session (its own
// glove calibration and a registration, so the hand closes on the cylinder at 2.4 s), the
// capture serves the live page, and the page must connect, move the virtual hand with the
// frames, list the online grasp and release of the cylinder, show the status, and acknowledge
// its frames, from which the capture reports the latency from a sample's arrival to its frame on
// screen (printed here: the measurement of issue 13).
import { spawn, execFileSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import { openViewer, nodePose, distance } from "./page_checks.mjs";

function waitForFile(p, ms) {
  const t0 = Date.now();
  return new Promise((resolve) => {
    const poll = () => {
      if (fs.existsSync(p)) return resolve(true);
      if (Date.now() - t0 > ms) return resolve(false);
      setTimeout(poll, 50);
    };
    poll();
  });
}

export async function captureLiveChecks(context, inputs, tmp, R) {
  const { pbdvr, session } = inputs;
  const dir = path.join(tmp, "live");
  fs.mkdirSync(dir, { recursive: true });
  const run = (args) => execFileSync(pbdvr, args, { stdio: ["ignore", "pipe", "pipe"] });
  run(["synth", "registration-pairs", "--from", session, "-o", `${dir}/pairs.csv`]);
  run(["calibrate", "registration", `${dir}/pairs.csv`, "-o", `${dir}/reg.json`]);
  const rows = execFileSync("sqlite3", [
    session,
    "select offset, gain from calibration order by sensor",
  ])
    .toString()
    .trim()
    .split("\n")
    .map((l) => l.split("|").map(Number));
  fs.writeFileSync(
    `${dir}/cal.json`,
    JSON.stringify({
      format: "pbdvr-glove-calibration",
      version: 1,
      sensors: rows.length,
      right_handed: true,
      offset: rows.map((r) => r[0]),
      gain: rows.map((r) => r[1]),
    }),
  );
  const children = [];
  const start = (args) => {
    const c = spawn(pbdvr, args, { stdio: ["ignore", "pipe", "pipe"] });
    children.push(c);
    return c;
  };
  const page = await context.newPage();
  try {
    start(["emulate", "cyberglove", "--link", `${dir}/glove`, "--replay", session]);
    start(["emulate", "fastrak", "--link", `${dir}/tracker`, "--replay", session]);
    const linked =
      (await waitForFile(`${dir}/glove`, 10000)) && (await waitForFile(`${dir}/tracker`, 10000));
    R.check(linked, "live capture: emulators up");
    const capture = start([
      "capture",
      "--glove",
      `${dir}/glove`,
      "--tracker",
      `${dir}/tracker`,
      "--calibration",
      `${dir}/cal.json`,
      "--registration",
      `${dir}/reg.json`,
      "--scene",
      inputs.scene_exp2,
      "--duration",
      "7",
      "--view",
      "--no-open",
      "-o",
      `${dir}/take.db`,
    ]);
    let out = "";
    let err = "";
    capture.stdout.on("data", (d) => (out += d));
    capture.stderr.on("data", (d) => (err += d));
    let ended = false;
    const exited = new Promise((r) =>
      capture.on("exit", (code) => {
        ended = true;
        r(code);
      }),
    );
    for (let i = 0; i < 200 && !/token=[0-9a-f]+/.test(out); i++)
      await new Promise((r) => setTimeout(r, 50));
    const url = (out.match(/http:\/\/\S+token=[0-9a-f]+/) || [])[0];
    R.check(!!url, "live capture: prints the page URL", err);
    if (!url) return;
    const state = await openViewer(page, url);
    R.check(!state.error, "live capture: page loads", state.error || "");
    // The palm is sampled as frames arrive until it has moved or the capture has ended: how far
    // into the 7 s replay the page connects depends on the machine's load, and the hand rests at
    // times, so two fixed samples could both fall in a rest.
    const first = await nodePose(page, "hand/palm");
    let farthest = 0;
    let seen = 0;
    while (farthest <= 0.01 && !ended) {
      await page.waitForTimeout(100);
      const [pose, frames] = await Promise.all([
        nodePose(page, "hand/palm"),
        page.evaluate(() => window.pbdvrViewer.live().frames),
      ]);
      farthest = Math.max(farthest, distance(first, pose));
      seen = frames;
    }
    R.check(
      farthest > 0.01,
      "live capture: the virtual hand follows the tracker",
      `palm moved ${(farthest * 100).toFixed(1)} cm within ${seen} frames`,
    );
    await page
      .waitForFunction(
        () => /glove \d/.test(document.getElementById("live-status").textContent),
        null,
        {
          timeout: 5000,
        },
      )
      .catch(() => {});
    const status = await page.textContent("#live-status");
    R.check(
      /glove \d/.test(status) && /file /.test(status),
      "live capture: status shown while recording",
      status,
    );
    const code = await exited;
    R.check(code === 0, "live capture: capture exits 0", err);
    const live = await page.evaluate(() => window.pbdvrViewer.live());
    const kinds = live.events.map((e) => `${e.kind} ${e.object}`);
    R.check(
      kinds.join(",") === "grasp cylinder,release cylinder",
      "live capture: the online grasp and release of the cylinder are listed",
      kinds.join(", "),
    );
    const m = out.match(/median ([0-9.]+) ms, max ([0-9.]+) ms over (\d+) frames(.*)/);
    R.check(!!m, "live capture: latency measured from the page's acks", out);
    if (m) {
      R.note(
        `live capture latency, sample arrival to frame on screen: median ${m[1]} ms, max ${m[2]} ms over ${m[3]} frames (${live.frames} drawn)${m[4]}`,
      );
    }
  } finally {
    await page.close();
    for (const c of children) if (c.exitCode === null) c.kill("SIGTERM");
  }
}

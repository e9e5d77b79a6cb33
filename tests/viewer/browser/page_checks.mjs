// Checks on one open viewer page, shared by every section of viewer_test.mjs.

// Every check's line is kept and printed by report(), failures first: ctest (and CI) show a
// failing test's output from its beginning, and this test prints some 200 lines.
export class Results {
  constructor() {
    this.lines = [];
    this.failures = [];
  }
  check(ok, what, detail = "") {
    const line = `${ok ? "ok  " : "FAIL"} ${what}${detail ? ` (${detail})` : ""}`;
    this.lines.push(line);
    if (!ok) this.failures.push(line);
    return ok;
  }
  // A measured figure worth reading in the log (latency, timings), kept in order with the checks.
  note(text) {
    this.lines.push(`     ${text}`);
  }
  get failed() {
    return this.failures.length;
  }
  report() {
    console.log(`${this.lines.length - this.failed} passed, ${this.failed} failed`);
    for (const line of this.failures) console.log(line);
    if (this.failed) console.log("every check, in order:");
    for (const line of this.lines) console.log(line);
  }
}

// Waits for window.pbdvrViewer.ready (first frame drawn) or its load error.
export async function openViewer(page, url, timeout = 30000) {
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  const t0 = Date.now();
  await page.goto(url, { timeout });
  await page.waitForFunction(
    () => window.pbdvrViewer && (window.pbdvrViewer.ready || window.pbdvrViewer.error),
    null,
    { timeout },
  );
  const state = await page.evaluate(() => ({
    error: window.pbdvrViewer.error,
    loadMs: window.pbdvrViewer.loadMs,
    buildMs: window.pbdvrViewer.buildMs,
  }));
  return { ...state, errors, readyMs: Date.now() - t0 };
}

// The WebGL canvas's pixels as drawn now (the renderer keeps its drawing buffer): RGBA bytes,
// read in the page once and counted here.
async function readCanvas(page) {
  const { width, height, base64 } = await page.evaluate(() => {
    const c = document.querySelector("#stage canvas");
    const off = document.createElement("canvas");
    off.width = c.width;
    off.height = c.height;
    const g = off.getContext("2d");
    g.drawImage(c, 0, 0);
    const bytes = g.getImageData(0, 0, off.width, off.height).data;
    let text = "";
    for (let i = 0; i < bytes.length; i += 0x8000)
      text += String.fromCharCode.apply(null, bytes.subarray(i, i + 0x8000));
    return { width: c.width, height: c.height, base64: btoa(text) };
  });
  return { width, height, data: Buffer.from(base64, "base64") };
}

const nextFrames = (page) =>
  page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

// Counts the sampled pixels (every fifth) that differ from the clear colour after the next two
// frames; `sum` tells two pictures apart.
export async function canvasStats(page) {
  await nextFrames(page);
  const { width, height, data: d } = await readCanvas(page);
  let drawn = 0;
  let samples = 0;
  let sum = 0;
  for (let i = 0; i < d.length; i += 4 * 5) {
    samples++;
    const dist = Math.abs(d[i] - 0x1d) + Math.abs(d[i + 1] - 0x21) + Math.abs(d[i + 2] - 0x27);
    if (dist > 24) drawn++;
    sum = (sum * 31 + d[i] * 7 + d[i + 1] * 3 + d[i + 2]) % 1000000007;
  }
  return { drawn, samples, fraction: drawn / samples, sum, width, height };
}

// Pixels of the canvas whose channels all lie in a box [rLo, rHi, gLo, gHi, bLo, bHi]
// (inclusive), read back as drawn now.
export async function boxPixels(page, [rLo, rHi, gLo, gHi, bLo, bHi]) {
  const { data: d } = await readCanvas(page);
  let n = 0;
  for (let i = 0; i < d.length; i += 4) {
    const [r, g, b] = [d[i], d[i + 1], d[i + 2]];
    if (r >= rLo && r <= rHi && g >= gLo && g <= gHi && b >= bLo && b <= bHi) n++;
  }
  return n;
}

// Pixels of one colour (within tol per channel) in the canvas: e.g. the editor's pink span.
export async function colourPixels(page, [r, g, b], tol = 40) {
  await nextFrames(page);
  return boxPixels(page, [r - tol, r + tol, g - tol, g + tol, b - tol, b + tol]);
}

export const summary = (page) => page.evaluate(() => window.pbdvrViewer.summary());
export const nodePose = (page, id) => page.evaluate((i) => window.pbdvrViewer.nodePose(i), id);
export const project = (page, p) => page.evaluate((q) => window.pbdvrViewer.project(q), p);

// Moves the time slider as a user does (value + input event) and waits for a frame.
export async function slideTo(page, t) {
  await page.evaluate((v) => {
    const s = document.getElementById("time-slider");
    s.value = String(v);
    s.dispatchEvent(new Event("input", { bubbles: true }));
  }, t);
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(r)));
}

export function distance(a, b) {
  return Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

// Drags with the real mouse from screen point a to b in steps.
export async function drag(page, a, b, { shift = false } = {}) {
  if (shift) await page.keyboard.down("Shift");
  await page.mouse.move(a[0], a[1]);
  await page.mouse.down();
  for (let s = 1; s <= 8; s++)
    await page.mouse.move(a[0] + ((b[0] - a[0]) * s) / 8, a[1] + ((b[1] - a[1]) * s) / 8);
  await page.mouse.up();
  if (shift) await page.keyboard.up("Shift");
}

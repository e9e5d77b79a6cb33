#!/usr/bin/env node
// Screenshots of exported viewer pages (`pbdvr view ... --export PAGE.html`) in Debian's headless
// chromium, for the thesis report beside its matplotlib figures and for the README.
// Usage: node scripts/viewer-screenshots.mjs [--size 1200x760] [--time T_S] [--hide LAYER,...]
//          PAGE.html OUT.png [PAGE2.html OUT2.png ...]
// --time moves the time slider (seconds of the scene) before the picture; --hide unticks layers.
// Needs `npm ci --prefix apps/viewer` (the build of pbdvr_viewer_web does it). Exit 1 when a page
// fails to load or draws nothing.
import path from "node:path";
import { launch } from "../apps/viewer/tools/chromium.mjs";

function parse(argv) {
  const opt = { size: [1200, 760], time: null, hide: [], pairs: [] };
  const rest = [];
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === "--size") opt.size = argv[++i].split("x").map(Number);
    else if (a === "--time") opt.time = Number(argv[++i]);
    else if (a === "--hide") opt.hide = argv[++i].split(",").filter(Boolean);
    else if (a === "-h" || a === "--help") opt.help = true;
    else rest.push(a);
  }
  if (opt.help || rest.length === 0 || rest.length % 2 !== 0) {
    console.error(
      "usage: viewer-screenshots.mjs [--size WxH] [--time T_S] [--hide L1,L2] PAGE.html OUT.png ...",
    );
    process.exit(opt.help ? 0 : 2);
  }
  for (let i = 0; i < rest.length; i += 2)
    opt.pairs.push([path.resolve(rest[i]), path.resolve(rest[i + 1])]);
  return opt;
}

const opt = parse(process.argv.slice(2));
const { context, close } = await launch({ viewport: { width: opt.size[0], height: opt.size[1] } });
let failed = 0;
try {
  for (const [pageFile, out] of opt.pairs) {
    const page = await context.newPage();
    await page.goto(`file://${pageFile}`);
    await page.waitForFunction(
      () => window.pbdvrViewer && (window.pbdvrViewer.ready || window.pbdvrViewer.error),
      null,
      { timeout: 60000 },
    );
    const error = await page.evaluate(() => window.pbdvrViewer.error);
    if (error) {
      console.error(`${pageFile}: ${error}`);
      failed++;
      continue;
    }
    for (const layer of opt.hide) {
      const box = page.locator(`input[data-layer="${layer}"]`);
      if (await box.count()) await box.uncheck();
    }
    // A figure shows the scene, not how long this run took to load it: the same page gives the
    // same picture every time the report is regenerated.
    await page.addStyleTag({ content: ".load-time { visibility: hidden; }" });
    if (opt.time != null) await page.evaluate((t) => window.pbdvrViewer.setTime(t), opt.time);
    // Two animation frames: the new time's poses are drawn before the picture is taken.
    await page.evaluate(
      () => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))),
    );
    await page.screenshot({ path: out });
    console.log(out);
    await page.close();
  }
} finally {
  await close();
}
process.exit(failed ? 1 : 0);

// Opens a long session's page exported and served and prints the time to the first frame,
// the page's own document read and scene build times, the frame rate while playing and the
// cost of seeking. Usage: node long_session.mjs PBDVR SESSION.db SCENE.json PAGE.html
import { launch } from "../../../apps/viewer/tools/chromium.mjs";
import { serveView } from "./pbdvr_cli.mjs";

const [pbdvr, session, scene, exported] = process.argv.slice(2);
const server = await serveView({ pbdvr }, [session], ["--scene", scene]);
const { context, close } = await launch();
try {
  for (const [mode, url] of [
    ["exported", `file://${exported}`],
    ["served", server.url],
  ]) {
    const page = await context.newPage();
    const t0 = Date.now();
    await page.goto(url, { timeout: 120000 });
    await page.waitForFunction(
      () => window.pbdvrViewer && (window.pbdvrViewer.ready || window.pbdvrViewer.error),
      null,
      { timeout: 120000, polling: 20 },
    );
    const readyMs = Date.now() - t0;
    const st = await page.evaluate(() => ({
      error: window.pbdvrViewer.error,
      loadMs: window.pbdvrViewer.loadMs,
      buildMs: window.pbdvrViewer.buildMs,
      s: window.pbdvrViewer.summary(),
    }));
    if (st.error) throw new Error(`${mode}: ${st.error}`);
    const end = Number(await page.getAttribute("#time-slider", "max"));
    await page.click("#play");
    const f0 = await page.evaluate(() => window.pbdvrViewer.summary().frames);
    const w0 = Date.now();
    await page.waitForTimeout(3000);
    const fps =
      ((await page.evaluate(() => window.pbdvrViewer.summary().frames)) - f0) /
      ((Date.now() - w0) / 1000);
    await page.click("#play");
    // Random seeks: binary search in every track and the poses applied (no drawing).
    const seekMs = await page.evaluate((e) => {
      const t = performance.now();
      for (let i = 0; i < 1000; i++) window.pbdvrViewer.setTime(Math.random() * e);
      return (performance.now() - t) / 1000;
    }, end);
    console.log(
      `${mode}: first frame ${readyMs} ms after navigation (document read ${st.loadMs.toFixed(0)} ms, scene built ${st.buildMs.toFixed(0)} ms), ${st.s.nodes} nodes over ${end.toFixed(0)} s, ${fps.toFixed(1)} frames/s playing (SwiftShader, no GPU), ${seekMs.toFixed(3)} ms per seek`,
    );
    await page.close();
  }
} finally {
  await close();
  await server.stop();
}

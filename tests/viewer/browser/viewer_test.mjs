// Browser tests of the viewer (ctest viewer.browser, tests/viewer/browser/run.sh): one headless
// chromium for every check. Usage: node viewer_test.mjs BUNDLE_DIR TMPDIR [INPUTS.json]
// INPUTS.json (written by run.sh) names pbdvr, the inputs made with it and what they hold.
import fs from "node:fs";
import { launch } from "../../../apps/viewer/tools/chromium.mjs";
import { Results } from "./page_checks.mjs";
import { madeChecks } from "./made_checks.mjs";
import { liveChecks } from "./live_checks.mjs";

const [bundle, tmp, inputsPath] = process.argv.slice(2);
const R = new Results();
const t0 = Date.now();
const { context, close } = await launch();
try {
  await madeChecks(context, bundle, tmp, R);
  await liveChecks(context, bundle, R);
  if (inputsPath) {
    const inputs = JSON.parse(fs.readFileSync(inputsPath, "utf8"));
    const { pbdvrChecks } = await import("./pbdvr_checks.mjs");
    await pbdvrChecks(context, inputs, tmp, R);
    const { captureLiveChecks } = await import("./capture_live.mjs");
    await captureLiveChecks(context, inputs, tmp, R);
  }
} catch (err) {
  R.check(false, "viewer test ran to the end", err.stack || String(err));
} finally {
  await close();
}
R.note(`viewer browser test: ${((Date.now() - t0) / 1000).toFixed(1)} s`);
R.report();
process.exit(R.failed ? 1 : 0);

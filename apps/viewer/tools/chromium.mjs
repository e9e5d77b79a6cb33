// Debian's chromium, headless, driven by playwright-core (no browser download: the executable is
// the system's). The flags keep it off the network and deterministic; SwiftShader gives WebGL
// without a GPU.
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { createRequire } from "node:module";

// The viewer's own package (apps/viewer/package-lock.json) pins playwright-core.
const require = createRequire(new URL("../package.json", import.meta.url));
const { chromium } = require("playwright-core");

export const CHROMIUM = process.env.PBDVR_CHROMIUM || "/usr/bin/chromium";

export async function launch({ viewport = { width: 1200, height: 760 } } = {}) {
  if (!fs.existsSync(CHROMIUM)) {
    throw new Error(`${CHROMIUM} not found: scripts/install-deps.sh installs Debian's chromium`);
  }
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), "pbdvr-chromium-"));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    viewport,
    acceptDownloads: true,
    args: [
      "--no-sandbox",
      "--disable-gpu",
      "--disable-background-networking",
      "--disable-component-update",
      "--disable-sync",
      "--no-first-run",
      "--disable-quic",
      "--use-angle=swiftshader",
      "--enable-unsafe-swiftshader",
    ],
  });
  const close = async () => {
    await context.close();
    fs.rmSync(profile, { recursive: true, force: true });
  };
  return { context, close };
}

// The exported page as `pbdvr view --export` makes it (contract: datasets/README.md): viewer.js
// inlined and the marker replaced by the scene element. Used for hand-made documents.
export function exportPage(bundleDir, doc) {
  const html = fs.readFileSync(path.join(bundleDir, "index.html"), "utf8");
  const js = fs.readFileSync(path.join(bundleDir, "viewer.js"), "utf8");
  const json = JSON.stringify(doc).replace(/</g, "\\u003c");
  return html
    .replace(
      "<!--PBDVR_SCENE-->",
      () => `<script id="pbdvr-scene" type="application/json">${json}</script>`,
    )
    .replace(
      '<script src="viewer.js"></script>',
      () => `<script>${js.replace(/<\/script/gi, "<\\/script")}</script>`,
    );
}

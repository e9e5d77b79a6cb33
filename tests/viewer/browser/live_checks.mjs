// The page's live mode (document with `live`, as `capture --view` will serve it) against a
// small WebSocket server written here (RFC 6455 handshake and text frames) that speaks the
// message format proposed in apps/viewer/README.md: pose frames move the nodes, status is
// shown, and each drawn frame is acknowledged with its arrival time, from which the latency
// from a sample's arrival to its frame on screen is measured.
import crypto from "node:crypto";
import fs from "node:fs";
import http from "node:http";
import path from "node:path";
import { openViewer, nodePose, distance } from "./page_checks.mjs";
import { movingScene } from "./made_scenes.mjs";

function textFrame(text) {
  const data = Buffer.from(text);
  const head =
    data.length < 126
      ? Buffer.from([0x81, data.length])
      : Buffer.from([0x81, 126, data.length >> 8, data.length & 255]);
  return Buffer.concat([head, data]);
}

// Client frames are masked; returns the text messages in buf (whole frames only).
function readFrames(buf, out) {
  let o = 0;
  while (buf.length - o >= 6) {
    let len = buf[o + 1] & 127;
    let p = o + 2;
    if (len === 126) {
      len = buf.readUInt16BE(p);
      p += 2;
    }
    if (buf.length < p + 4 + len) break;
    const mask = buf.subarray(p, p + 4);
    const data = Buffer.from(buf.subarray(p + 4, p + 4 + len));
    for (let i = 0; i < len; i++) data[i] ^= mask[i & 3];
    if ((buf[o] & 15) === 1) out.push(data.toString());
    o = p + 4 + len;
  }
  return buf.subarray(o);
}

export async function liveChecks(context, bundle, R) {
  const token = "live-test-token";
  const doc = movingScene();
  delete doc.time;
  for (const n of doc.nodes) delete n.track;
  doc.nodes[0].pose = [0, 0, 0.025, 1, 0, 0, 0];
  const acks = [];
  let socket = null;
  let connectedWith = null;
  const server = http.createServer((req, res) => {
    const u = new URL(req.url, "http://x");
    const files = { "/": "index.html", "/viewer.js": "viewer.js" };
    if (files[u.pathname]) {
      res.writeHead(200, { "Content-Type": u.pathname === "/" ? "text/html" : "text/javascript" });
      return res.end(fs.readFileSync(path.join(bundle, files[u.pathname])));
    }
    if (u.pathname === "/scene.json" && u.searchParams.get("token") === token) {
      res.writeHead(200, { "Content-Type": "application/json" });
      return res.end(JSON.stringify(doc));
    }
    res.writeHead(404);
    res.end();
  });
  server.on("upgrade", (req, sock) => {
    connectedWith = new URL(req.url, "http://x");
    const accept = crypto
      .createHash("sha1")
      .update(req.headers["sec-websocket-key"] + "258EAFA5-E914-47DA-95CA-C5AB0DC85B11")
      .digest("base64");
    sock.write(
      `HTTP/1.1 101 Switching Protocols\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Accept: ${accept}\r\n\r\n`,
    );
    let pending = Buffer.alloc(0);
    sock.on("data", (d) => {
      const texts = [];
      pending = readFrames(Buffer.concat([pending, d]), texts);
      for (const t of texts) acks.push({ ...JSON.parse(t), received_unix_ms: Date.now() });
    });
    sock.on("error", () => {});
    socket = sock;
  });
  await new Promise((r) => server.listen(0, "127.0.0.1", r));
  const port = server.address().port;
  doc.live = {
    websocket_url: `ws://127.0.0.1:${port}/live`,
    token,
    fixtures: { peg: "cube", zone: "fixtures/zone", fixture: "sound+color", color: "#00c853" },
  };
  const page = await context.newPage();
  try {
    const state = await openViewer(page, `http://127.0.0.1:${port}/?token=${token}`);
    R.check(!state.error, "live: page loads", state.error || "");
    for (let i = 0; i < 100 && !socket; i++) await new Promise((r) => setTimeout(r, 50));
    R.check(
      socket && connectedWith.searchParams.get("token") === token,
      "live: page connects to the WebSocket with the token",
    );
    const send = (m) => socket.write(textFrame(JSON.stringify(m)));
    // 60 frames at 60 Hz moving the cube along x; the last one must be on screen.
    for (let k = 1; k <= 60; k++) {
      send({
        type: "frame",
        seq: k,
        t_s: k / 60,
        arrival_unix_ms: Date.now(),
        poses: { cube: [0.005 * k, 0, 0.025, 1, 0, 0, 0] },
      });
      await new Promise((r) => setTimeout(r, 1000 / 60));
    }
    send({
      type: "status",
      text: "recording",
      rates_hz: { glove: 149.8, tracker: 120.1 },
      gaps: 0,
      file_bytes: 3 * 1048576,
    });
    await page.waitForFunction(() =>
      document.getElementById("live-status").textContent.includes("tracker 120.1 Hz"),
    );
    await page.waitForTimeout(200);
    const cube = await nodePose(page, "cube");
    R.check(
      distance(cube, [0.3, 0, 0.025]) < 1e-9,
      "live: the newest pose frame is drawn",
      `cube at x ${cube[0].toFixed(3)}`,
    );
    const status = await page.textContent("#live-status");
    R.check(
      status.includes("glove 149.8 Hz") && status.includes("file 3.00 MiB"),
      "live: status shown",
      status,
    );
    // The fixture layer (capture --fixtures): the page colours the peg and sounds the tone the
    // server's feedback asks for, and takes the colour back when told.
    const base = await page.evaluate(() => window.pbdvrViewer.nodeColor("cube"));
    send({ type: "feedback", node: "cube", in_zone: true, color: "#00c853", tone_hz: 1000 });
    await page.waitForFunction(() => window.pbdvrViewer.live().fixtures.in_zone === true);
    const inZone = await page.evaluate(() => ({
      color: window.pbdvrViewer.nodeColor("cube"),
      tones: window.pbdvrViewer.live().fixtures.tones,
      line: !!document.getElementById("live-fixture"),
    }));
    send({ type: "feedback", node: "cube", in_zone: false, color: null });
    await page.waitForFunction(() => window.pbdvrViewer.live().fixtures.in_zone === false);
    const after = await page.evaluate(() => window.pbdvrViewer.nodeColor("cube"));
    R.check(
      inZone.line && inZone.color === "#00c853" && inZone.tones === 1 && after === base,
      "live: fixture feedback colours the peg, sounds once and is taken back",
      JSON.stringify({ base, inZone, after }),
    );
    const frames = acks.filter((a) => a.type === "ack");
    const latency = frames.map((a) => a.drawn_unix_ms - a.arrival_unix_ms).sort((a, b) => a - b);
    const median = latency[latency.length >> 1];
    R.check(
      frames.length > 10 && frames.every((a) => a.seq >= 1 && a.seq <= 60),
      "live: drawn frames acknowledged",
      `${frames.length} acks for 60 frames (newest-only drawing drops the rest)`,
    );
    R.note(
      `live latency, arrival to frame on screen: median ${median} ms, max ${latency[latency.length - 1]} ms (${frames.length} frames)`,
    );
  } finally {
    await page.close();
    if (socket) socket.destroy();
    server.close();
  }
}

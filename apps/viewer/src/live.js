// Live view while capturing (`pbdvr capture --view`): a WebSocket feeds pose frames, events and
// status. Every pose, grasp and contact arrives computed by C++; the page only draws them, and
// acknowledges each drawn frame so that the server can measure the latency from a sample's
// arrival to its frame on screen. Message format: apps/viewer/README.md ("Live messages").
import { el } from "./dom.js";

export function liveUrl(live, href) {
  const url = new URL(live.websocket_url, href);
  if (url.protocol === "http:") url.protocol = "ws:";
  if (url.protocol === "https:") url.protocol = "wss:";
  if (live.token) url.searchParams.set("token", live.token);
  return url.toString();
}

export class Live {
  constructor(root, doc, { model, view, timeline, onFrame }) {
    this.model = model;
    this.view = view;
    this.timeline = timeline;
    this.onFrame = onFrame;
    this.pending = null;
    this.frames = 0;
    this.latency = [];
    this.events = [];
    this.status = el("div", { id: "live-status", class: "live" }, "connecting…");
    this.eventList = el("ol", { id: "live-events", class: "live" });
    root.append(el("h2", {}, "Live"), this.status);
    // The peg-in-hole task of chapter 6 (capture --fixtures): the aid's state and each
    // attempt's outcome as the server decided them.
    this.fixtures = doc.live.fixtures || null;
    this.fixtureState = { in_zone: false, color: null, tones: 0, attempts: [] };
    if (this.fixtures) {
      this.fixtureLine = el(
        "div",
        { id: "live-fixture", class: "live" },
        `peg-in-hole, aid: ${this.fixtures.fixture}`,
      );
      root.append(this.fixtureLine);
    }
    root.append(this.eventList);
    this.url = liveUrl(doc.live, window.location.href);
    this.connect();
  }

  connect() {
    const ws = new WebSocket(this.url);
    this.ws = ws;
    ws.onopen = () => (this.status.textContent = "connected");
    ws.onclose = () => {
      // The last status stays readable after the capture ends.
      this.status.textContent = `disconnected: retrying in 1 s${this.lastStatus ? ` · last: ${this.lastStatus}` : ""}`;
      setTimeout(() => this.connect(), 1000);
    };
    ws.onmessage = (m) => {
      let msg;
      try {
        msg = JSON.parse(m.data);
      } catch {
        return;
      }
      this.handle(msg);
    };
  }

  handle(msg) {
    switch (msg.type) {
      case "frame":
        // Only the newest frame matters: one that arrives before the next paint replaces it.
        this.pending = msg;
        break;
      case "event":
        // Grasps, releases and trials as C++ decided them; listed newest first.
        this.events.push(msg);
        this.eventList.prepend(
          el("li", {}, `${Number(msg.t_s).toFixed(2)} s ${msg.label || msg.kind}`),
        );
        while (this.eventList.children.length > 50) this.eventList.lastChild.remove();
        if (this.timeline) this.timeline.addEvent(msg);
        if (msg.kind === "trial_success" || msg.kind === "trial_error") this.attempt(msg);
        break;
      case "status":
        this.showStatus(msg);
        break;
      case "feedback":
        this.feedback(msg);
        break;
      default:
        break;
    }
  }

  // Called by the render loop before it draws; returns the frame applied (or null).
  applyPending() {
    const f = this.pending;
    if (!f) return null;
    this.pending = null;
    const p = f.poses || {};
    for (const [id, pose] of Object.entries(p)) this.model.setNodePose(id, pose);
    for (const [id, colour] of Object.entries(f.highlights || {}))
      this.model.setNodeHighlight(id, colour);
    if (f.camera) this.view.headCamera(f.camera);
    this.frames++;
    return f;
  }

  // After the frame is on screen: tell the server when, for its latency measurement.
  drawn(frame) {
    if (!frame || frame.arrival_unix_ms == null || this.ws.readyState !== 1) return;
    const now = Date.now();
    this.latency.push(now - frame.arrival_unix_ms);
    if (this.latency.length > 120) this.latency.shift();
    this.ws.send(
      JSON.stringify({
        type: "ack",
        seq: frame.seq,
        arrival_unix_ms: frame.arrival_unix_ms,
        drawn_unix_ms: now,
      }),
    );
  }

  // Test interface (window.pbdvrViewer.live()).
  summary() {
    return {
      frames: this.frames,
      events: this.events.map((e) => ({ t_s: e.t_s, kind: e.kind, object: e.object })),
      latency_ms: [...this.latency],
      fixtures: this.fixtures ? { ...this.fixtureState } : null,
    };
  }

  // An attempt's outcome (the thesis shows errors as a message on the screen).
  attempt(msg) {
    this.fixtureState.attempts.push({ kind: msg.kind, time_s: msg.time_s });
    if (!this.fixtureLine) return;
    this.fixtureLine.textContent = `aid ${this.fixtures.fixture} · ${msg.label}`;
    this.fixtureLine.className = `live ${msg.kind === "trial_error" ? "error" : "success"}`;
  }

  showStatus(s) {
    const parts = [];
    if (s.text) parts.push(s.text);
    for (const [k, v] of Object.entries(s.rates_hz || {}))
      parts.push(`${k} ${Number(v).toFixed(1)} Hz`);
    if (s.gaps != null) parts.push(`gaps ${s.gaps}`);
    if (s.file_bytes != null) parts.push(`file ${(s.file_bytes / 1048576).toFixed(2)} MiB`);
    if (this.latency.length) {
      const sorted = [...this.latency].sort((a, b) => a - b);
      parts.push(`latency median ${sorted[sorted.length >> 1]} ms`);
    }
    this.lastStatus = parts.join(" · ");
    this.status.textContent = this.lastStatus;
  }

  // Colour and sound feedback of the virtual fixtures (chapter 6): a short tone by Web Audio.
  feedback(f) {
    if (f.in_zone != null) this.fixtureState.in_zone = f.in_zone;
    // A null colour ends the highlight (the peg left the zone or was released).
    if (f.node && "color" in f) {
      this.model.setNodeHighlight(f.node, f.color);
      this.fixtureState.color = f.color;
    }
    if (!f.tone_hz) return;
    this.fixtureState.tones++;
    try {
      this.audio = this.audio || new AudioContext();
      const osc = this.audio.createOscillator();
      const gain = this.audio.createGain();
      osc.frequency.value = f.tone_hz;
      gain.gain.value = 0.15;
      osc.connect(gain).connect(this.audio.destination);
      osc.start();
      osc.stop(this.audio.currentTime + (f.duration_s || 0.15));
    } catch {
      // No audio device (headless, muted tab): the colour feedback remains.
    }
  }
}

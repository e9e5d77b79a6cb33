// Timeline: play/pause, frame step, a time slider with the current time, playback speed (0.1x to
// 10x) and the session's events as ticks above the slider (click one to jump to it).
import { el } from "./dom.js";

export const SPEEDS = [0.1, 0.25, 0.5, 1, 2, 5, 10];

export const EVENT_COLOURS = {
  grasp: "#4cd964",
  release: "#ffcc00",
  gap: "#ff3b30",
  task: "#5ac8fa",
  trial_start: "#af52de",
  trial_success: "#4cd964",
  trial_error: "#ff3b30",
  collision: "#ff3b30",
  waypoint_failed: "#ff9500",
  issue: "#ff9500",
};

function medianStep(times) {
  if (!times || times.length < 2) return 1 / 60;
  const n = Math.min(times.length - 1, 256);
  const d = [];
  for (let i = 0; i < n; i++) d.push(times[i + 1] - times[i]);
  d.sort((a, b) => a - b);
  return d[n >> 1] > 0 ? d[n >> 1] : 1 / 60;
}

export class Timeline {
  constructor(root, doc, { frameStep, onTime }) {
    this.start = doc.time ? doc.time.start_s : 0;
    this.end = doc.time ? doc.time.end_s : 0;
    this.t = this.start;
    this.playing = false;
    this.speed = 1;
    this.step = frameStep || 1 / 60;
    this.onTime = onTime;
    this.root = root;
    if (!doc.time) {
      root.classList.add("static");
      root.append(el("span", { class: "static-note" }, "static scene"));
      return;
    }
    this.play = el(
      "button",
      { id: "play", title: "Play / pause (space)", onclick: () => this.toggle() },
      "▶",
    );
    const back = el(
      "button",
      { id: "step-back", title: "One frame back (←)", onclick: () => this.stepBy(-1) },
      "|◀",
    );
    const fwd = el(
      "button",
      { id: "step-forward", title: "One frame on (→)", onclick: () => this.stepBy(1) },
      "▶|",
    );
    this.slider = el("input", {
      id: "time-slider",
      type: "range",
      min: this.start,
      max: this.end,
      step: "any",
    });
    this.slider.value = String(this.start);
    this.slider.addEventListener("input", () => this.set(Number(this.slider.value)));
    this.readout = el("span", { id: "time-readout", class: "readout" });
    this.speedSelect = el(
      "select",
      { id: "speed", title: "Playback speed" },
      SPEEDS.map((s) => el("option", { value: s, selected: s === 1 }, `${s}x`)),
    );
    this.speedSelect.addEventListener(
      "change",
      () => (this.speed = Number(this.speedSelect.value)),
    );
    this.events = el("div", { class: "events" });
    for (const e of doc.events || []) this.addEvent(e);
    root.append(
      this.play,
      back,
      fwd,
      el("div", { class: "track" }, this.events, this.slider),
      this.readout,
      this.speedSelect,
    );
    this.show();
  }

  addEvent(e) {
    if (!this.events) return;
    const span = Math.max(1e-9, this.end - this.start);
    const left = ((e.t_s - this.start) / span) * 100;
    const width = e.t_end_s != null ? ((e.t_end_s - e.t_s) / span) * 100 : 0;
    // Spans (tasks, gaps) sit in the lower half under the instants (grasp, release) so that
    // an instant at a span's start stays visible.
    const span_ = e.t_end_s != null && width > 0.3;
    const tick = el("div", {
      class: `event ${e.kind}${span_ ? " span" : ""}`,
      title: `${e.label || e.kind} at ${e.t_s.toFixed(3)} s${e.t_end_s != null ? ` to ${e.t_end_s.toFixed(3)} s` : ""}`,
      style: `left:${left}%;width:${span_ ? width + "%" : "3px"};background:${EVENT_COLOURS[e.kind] || "#ccc"}`,
      onclick: () => this.set(e.t_s),
    });
    this.events.append(tick);
  }

  // clocks: Map of decoded clock arrays; the step is that of the first (display rate).
  static frameStepOf(clocks) {
    const first = clocks && clocks.values().next().value;
    return first ? medianStep(first) : 1 / 60;
  }

  toggle() {
    this.playing = !this.playing;
    if (this.playing && this.t >= this.end) this.set(this.start);
    this.show();
  }

  stepBy(frames) {
    this.playing = false;
    this.set(this.t + frames * this.step);
  }

  set(t) {
    this.t = Math.min(this.end, Math.max(this.start, t));
    this.show();
    this.onTime(this.t);
  }

  // Called every animation frame with the wall-clock time elapsed since the previous one.
  advance(dt) {
    if (!this.playing) return;
    const t = this.t + dt * this.speed;
    if (t >= this.end) this.playing = false;
    this.set(t);
  }

  show() {
    if (!this.slider) return;
    this.slider.value = String(this.t);
    this.readout.textContent = `${this.t.toFixed(3)} s / ${this.end.toFixed(3)} s`;
    this.play.textContent = this.playing ? "❚❚" : "▶";
  }
}

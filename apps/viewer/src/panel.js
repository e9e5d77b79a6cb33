// Side panel: title, units and frame, layers (show/hide), legend, the picked item's name and
// info, and the screenshot button.
import { el, formatValue } from "./dom.js";
import { EVENT_COLOURS } from "./timeline.js";

export class Panel {
  constructor(root, doc, model, { onScreenshot }) {
    this.model = model;
    const units = doc.units || { length: "m", time: "s" };
    this.layerList = el("div", { class: "layers" });
    for (const l of model.layers.values()) {
      const box = el("input", { type: "checkbox", "data-layer": l.id });
      box.checked = l.visible;
      box.addEventListener("change", () => model.setLayerVisible(l.id, box.checked));
      this.layerList.append(
        el(
          "label",
          {},
          box,
          ` ${l.label || l.id} `,
          el("span", { class: "count" }, `(${l.count})`),
        ),
      );
    }
    const legend = el("div", { class: "legend" });
    for (const item of doc.legend || []) {
      legend.append(
        el(
          "div",
          {},
          el("span", { class: "swatch", style: `background:${item.color}` }),
          ` ${item.label}`,
        ),
      );
    }
    // The timeline's colours, for the event kinds this document has.
    const kinds = [...new Set((doc.events || []).map((e) => e.kind))];
    for (const kind of kinds) {
      const colour = EVENT_COLOURS[kind] || "#ccc";
      legend.append(
        el(
          "div",
          {},
          el("span", { class: "swatch", style: `background:${colour}` }),
          ` timeline: ${kind.replace(/_/g, " ")}`,
        ),
      );
    }
    this.info = el(
      "div",
      { class: "info" },
      el("em", {}, "click an object, a demonstration or a point"),
    );
    this.gridNote = el("span", {});
    // DOM append() would write null as text: the optional parts are filtered out first.
    const parts = [
      el("h1", {}, doc.title || "pbdvr viewer"),
      el(
        "div",
        { class: "frame" },
        `frame: ${doc.frame || "world"} · lengths in ${units.length}, times in ${units.time} · `,
        this.gridNote,
        el("br"),
        el(
          "span",
          { class: "axes" },
          el("b", { style: "color:#ff5555" }, "x"),
          " ",
          el("b", { style: "color:#55dd55" }, "y"),
          " ",
          el("b", { style: "color:#5588ff" }, "z"),
          " axes at the origin",
        ),
      ),
      doc.summary ? el("div", { class: "summary" }, doc.summary) : null,
      el("h2", {}, "Layers"),
      this.layerList,
      legend.childElementCount ? el("h2", {}, "Legend") : null,
      legend,
      el("h2", {}, "Selection"),
      this.info,
      el(
        "button",
        { class: "screenshot", onclick: onScreenshot, title: "Save the view as PNG" },
        "Screenshot",
      ),
    ];
    root.append(...parts.filter((x) => x != null));
  }

  setGrid(cell) {
    this.gridNote.textContent = `grid ${cell} m`;
  }

  showPick(pick) {
    this.info.replaceChildren();
    if (!pick) {
      this.info.append(el("em", {}, "nothing here"));
      return;
    }
    const rows = Object.entries(pick.info || {}).map(([k, v]) =>
      el("tr", {}, el("th", {}, k), el("td", {}, formatValue(v))),
    );
    this.info.append(
      el("div", { class: "pick-name" }, pick.label),
      el("div", { class: "pick-kind" }, `${pick.kind} · ${pick.id}`),
      el("table", {}, rows),
    );
  }
}

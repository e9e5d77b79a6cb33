// Screenshot button: the canvas as a PNG download (the renderer keeps its drawing buffer).
export function downloadScreenshot(view, doc) {
  view.render();
  const a = document.createElement("a");
  const name = (doc.title || "scene").replace(/[^A-Za-z0-9._-]+/g, "_");
  a.download = `pbdvr-${name}.png`;
  a.href = view.renderer.domElement.toDataURL("image/png");
  document.body.append(a);
  a.click();
  a.remove();
}

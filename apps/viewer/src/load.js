// Where the scene document comes from. An exported page (`pbdvr view --export`) carries it in
// <script id="pbdvr-scene" type="application/json">; a served page fetches scene.json next to
// itself with the page's own query string, which holds the token (`?token=...`).

export async function loadDocument(win = window) {
  const inline = win.document.getElementById("pbdvr-scene");
  if (inline) return { doc: checkDocument(JSON.parse(inline.textContent)), mode: "export" };
  const url = new URL("scene.json", win.location.href);
  url.search = win.location.search;
  const res = await fetch(url, { cache: "no-store" });
  if (!res.ok) throw new Error(`scene.json: HTTP ${res.status} ${await res.text()}`);
  // Bytes then one UTF-8 decode: for an 80 MB document (30-minute session) in chromium this is
  // about a second faster than res.json() or res.text().
  const text = new TextDecoder().decode(await res.arrayBuffer());
  return { doc: checkDocument(JSON.parse(text)), mode: "served" };
}

export function checkDocument(doc) {
  if (!doc || doc.format !== "pbdvr-view-scene") {
    throw new Error('not a pbdvr scene document ("format" is not "pbdvr-view-scene")');
  }
  if (doc.version !== 1)
    throw new Error(`scene document version ${doc.version}: this page reads 1`);
  return doc;
}

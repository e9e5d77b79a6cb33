// The server's rules (issue 13) with plain HTTP requests, not the browser: only the bundle and
// the named inputs are served (`..`, absolute paths and unnamed files get 404), the write
// endpoint needs the token, and a bad curve is refused with a message, the file untouched.
import fs from "node:fs";
import http from "node:http";
import path from "node:path";

// A request with the path exactly as written (fetch would normalise `..` away).
function raw(url, method, rawPath, { body = null, headers = {} } = {}) {
  const u = new URL(url);
  return new Promise((resolve, reject) => {
    const req = http.request(
      { host: u.hostname, port: u.port, method, path: rawPath, headers },
      (res) => {
        let data = "";
        res.on("data", (d) => (data += d));
        res.on("end", () => resolve({ status: res.statusCode, body: data }));
      },
    );
    req.on("error", reject);
    if (body != null) req.write(body);
    req.end();
  });
}

export async function securityChecks(inputs, pageUrl, curveFile, R) {
  const u = new URL(pageUrl);
  const token = u.searchParams.get("token");
  const scene = await raw(pageUrl, "GET", `/scene.json${u.search}`);
  R.check(scene.status === 200, "server: scene.json with the token", `HTTP ${scene.status}`);
  const doc = JSON.parse(scene.body);
  const savePath = new URL(doc.edit.save_url, pageUrl);
  const bundle = await raw(pageUrl, "GET", "/viewer.js");
  R.check(
    bundle.status === 200 && bundle.body.length > 100000,
    "server: serves the bundle",
    `HTTP ${bundle.status}`,
  );

  const inputsFile = path.join(inputs.dir, "inputs.json");
  const refused = [
    "/../../../../etc/passwd",
    "/..%2f..%2f..%2f..%2fetc%2fpasswd",
    "/%2e%2e/%2e%2e/%2e%2e/etc/passwd",
    "//etc/passwd",
    "/etc/passwd",
    encodeURI(curveFile),
    `/${encodeURIComponent(curveFile)}`,
    "/inputs.json",
    `/${path.basename(inputsFile)}?token=${token}`,
    "/session.db",
    "/viewer.js/../../inputs.json",
  ];
  for (const p of refused) {
    const r = await raw(pageUrl, "GET", p);
    R.check(
      r.status === 404 && !r.body.includes("root:") && !r.body.includes('"pbdvr"'),
      `server: GET ${p} is 404`,
      `HTTP ${r.status}`,
    );
  }

  const before = fs.readFileSync(curveFile);
  const good = JSON.parse(before.toString());
  const post = (search, body, headers = {}) =>
    raw(pageUrl, "POST", `${savePath.pathname}${search}`, {
      body,
      headers: { "Content-Type": "application/json", ...headers },
    });
  const noToken = await post("", JSON.stringify(good));
  R.check(
    noToken.status >= 400 && noToken.status < 500,
    "server: save without the token refused",
    `HTTP ${noToken.status}`,
  );
  const wrongToken = await post("?token=0123456789abcdef", JSON.stringify(good), {
    "X-Pbdvr-Token": "0123456789abcdef",
  });
  R.check(
    wrongToken.status >= 400 && wrongToken.status < 500,
    "server: save with a wrong token refused",
    `HTTP ${wrongToken.status}`,
  );
  const bad = { ...good, knots: good.knots.slice(1) };
  const badCurve = await post(`?token=${token}`, JSON.stringify(bad), { "X-Pbdvr-Token": token });
  R.check(
    badCurve.status >= 400 && badCurve.status < 500 && /knot/i.test(badCurve.body),
    "server: a bad curve refused with a message",
    `HTTP ${badCurve.status}: ${badCurve.body.slice(0, 100)}`,
  );
  const notJson = await post(`?token=${token}`, "{not json", { "X-Pbdvr-Token": token });
  R.check(
    notJson.status >= 400 && notJson.status < 500,
    "server: a body that is not JSON refused",
    `HTTP ${notJson.status}`,
  );
  R.check(
    Buffer.compare(before, fs.readFileSync(curveFile)) === 0,
    "server: the curve file is untouched by refused writes",
  );
  const other = await raw(
    pageUrl,
    "POST",
    `/save?token=${token}&path=${encodeURIComponent(inputsFile)}`,
    { body: JSON.stringify(good), headers: { "X-Pbdvr-Token": token } },
  );
  R.check(
    fs.readFileSync(inputsFile, "utf8").includes('"pbdvr"'),
    "server: no write reaches a file other than the edited curve",
    `HTTP ${other.status}`,
  );
}

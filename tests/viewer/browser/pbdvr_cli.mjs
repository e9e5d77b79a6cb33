// pbdvr as the viewer test runs it: `pbdvr view ... --export FILE.html`, `pbdvr view ...
// --no-open --port 0` (a served page: the URL with its token is read from the output), and the
// independent reader inputs_truth.py.
import { execFileSync, spawn } from "node:child_process";

export function truth(inputs, kind, path, times = []) {
  const out = execFileSync(inputs.python, [inputs.truth, kind, path, ...times.map(String)]);
  return JSON.parse(out.toString());
}

export function exportView(inputs, paths, out, extra = []) {
  execFileSync(inputs.pbdvr, ["view", ...paths, ...extra, "--export", out], {
    stdio: ["ignore", "ignore", "inherit"],
  });
  return `file://${out}`;
}

// Starts a server and resolves with {url, stop} once it prints its URL.
export function serveView(inputs, paths, extra = []) {
  const proc = spawn(inputs.pbdvr, ["view", ...paths, ...extra, "--no-open", "--port", "0"], {
    stdio: ["ignore", "pipe", "pipe"],
  });
  let output = "";
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => {
      proc.kill();
      reject(new Error(`pbdvr view printed no URL in 30 s: ${output}`));
    }, 30000);
    const onData = (d) => {
      output += d.toString();
      const m = output.match(/http:\/\/127\.0\.0\.1:\d+\/[^\s]*/);
      if (!m) return;
      clearTimeout(timer);
      const stop = () =>
        new Promise((r) => {
          if (proc.exitCode !== null) return r();
          proc.once("exit", r);
          proc.kill("SIGTERM");
        });
      resolve({ url: m[0], stop, output: () => output });
    };
    proc.stdout.on("data", onData);
    proc.stderr.on("data", onData);
    proc.once("exit", (code) => {
      clearTimeout(timer);
      reject(new Error(`pbdvr view exited with ${code}: ${output}`));
    });
  });
}

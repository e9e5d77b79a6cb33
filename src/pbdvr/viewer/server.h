#pragma once
// The local server of `pbdvr view` (HTTP and WebSocket, Boost.Beast behind a pimpl so no Asio
// type leaks out). It serves exactly three resources, the page (index.html), its script
// (viewer.js) and the scene document (scene.json), plus the editor's save endpoint; any other
// target, a `..` path or an absolute path is 404. A random token in the page URL guards
// scene.json and the write endpoint (403 without it). The browser never names a file: the
// editor writes only the curve given on the command line.

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "pbdvr/core/json.h"
#include "pbdvr/robot/sim/simulate.h"
#include "pbdvr/traj/trajectory_export.h"

namespace pbdvr::viewer {

// 32 hex digits from /dev/urandom; throws pbdvr::Error when it cannot be read.
std::string RandomToken();

// The page bundle: $PBDVR_VIEWER_DIR, else <directory of the executable>/../share/pbdvr/viewer.
// Throws pbdvr::Error (one line saying how to build it) when index.html or viewer.js is missing.
std::string FindBundleDir();

struct Bundle {
  std::string index_html;
  std::string viewer_js;
};
Bundle ReadBundle(const std::string& dir);

// The NURBS editor's target: the curve file named on the command line and, optionally, the
// simulation check each save re-runs.
struct EditTarget {
  std::string curve_path;
  std::string scene_path;  // optional: collisions of the robot with this scene
  std::string robot;       // optional: robot that follows the curve (as `pbdvr trajectory --robot`)
  traj::TrajectoryExportOptions trajectory;
  robot::SimulateOptions simulate;
};

// A save: checks the posted curve with the nurbs reader, writes it atomically in the format
// `pbdvr nurbs edit` writes, and (with a robot) simulates it. Returns the reply's JSON and sets
// *status (200, or 400 with {"error": one line} when the curve is refused; the file is then
// untouched).
Json SaveCurve(const EditTarget& target, const std::string& body, int* status);
// The simulation check alone (robot and optional scene of `target`) for a curve JSON:
// {"passed", "summary", "failing_step", "failed_waypoints": [{"index", "t_s", "problem",
// "position_m"}]}.
Json CheckCurve(const EditTarget& target, const Json& curve_json);

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 0;       // 0: a free port
  std::string token;  // empty: RandomToken()
  bool live = false;  // serve the WebSocket /live?token= (capture --view)
};

// The live WebSocket's measurements: the page acknowledges each frame it drew with the
// frame's arrival time (when its newest sample reached the capture) and the time it was drawn.
struct LiveStats {
  int clients = 0;          // connected now
  int64_t connections = 0;  // accepted in all
  int64_t acks = 0;
  std::vector<double> latency_ms;  // drawn - arrival of each acknowledged frame (last 100000)
  double Median() const;           // NaN without acks
  double Max() const;
};

class ViewerServer {
 public:
  ViewerServer(ServerOptions options, Bundle bundle, Json document,
               std::optional<EditTarget> edit = std::nullopt);
  ~ViewerServer();
  ViewerServer(const ViewerServer&) = delete;
  ViewerServer& operator=(const ViewerServer&) = delete;

  // Called after each successful save (on the server thread) for the document that then
  // replaces scene.json, so that a reloaded page shows the saved curve. An exception keeps the
  // old document.
  void SetDocumentRebuilder(std::function<Json()> rebuild);

  // Binds and listens (throws pbdvr::Error naming host and port when it cannot), then serves
  // on a background thread.
  void Start();
  // After Start(): blocks until SIGINT or SIGTERM, then shuts down cleanly (Stop()).
  void WaitForSignal();
  void Stop();

  // Live (ServerOptions::live): sends a text message to every connected page, never waiting:
  // a frame replaces the frame a client has not been sent yet (a stalled or slow page gets
  // only the newest), other messages queue (the oldest dropped past 1000). Thread-safe.
  void Broadcast(const std::string& message, bool is_frame);
  LiveStats live_stats() const;

  int port() const;  // the bound port (after Start)
  const std::string& token() const;
  std::string url() const;  // http://host:port/?token=...

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// Tries `xdg-open URL` without waiting for it; failure (no desktop) is ignored.
void TryOpenBrowser(const std::string& url);

}  // namespace pbdvr::viewer

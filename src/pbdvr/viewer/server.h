#pragma once
// The local server of `pbdvr view` (HTTP and WebSocket, Boost.Beast behind a pimpl so no Asio
// type leaks out). It serves exactly three resources, the page (index.html), its script
// (viewer.js) and the scene document (scene.json), plus the editor's save endpoint; any other
// target, a `..` path or an absolute path is 404. A random token in the page URL guards
// scene.json and the write endpoint (403 without it). The browser never names a file: the
// editor writes only the curve given on the command line.

#include <memory>
#include <optional>
#include <string>

#include "pbdvr/core/json.h"
#include "pbdvr/robot/simulate.h"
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
};

class ViewerServer {
 public:
  ViewerServer(ServerOptions options, Bundle bundle, Json document,
               std::optional<EditTarget> edit = std::nullopt);
  ~ViewerServer();
  ViewerServer(const ViewerServer&) = delete;
  ViewerServer& operator=(const ViewerServer&) = delete;

  // Binds and listens (throws pbdvr::Error naming host and port when it cannot), then serves
  // on a background thread.
  void Start();
  // After Start(): blocks until SIGINT or SIGTERM, then shuts down cleanly (Stop()).
  void WaitForSignal();
  void Stop();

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

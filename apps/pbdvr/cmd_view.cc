// `pbdvr view`: the virtual environment in the browser (issue 13, thesis ch. 2): a local server
// for the scene document of the inputs, a self-contained HTML export, and the NURBS editor.

#include <filesystem>

#include <fmt/format.h>

#include "cli_options.h"
#include "cli_robots.h"
#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/viewer/scene_document.h"
#include "pbdvr/viewer/server.h"

namespace pbdvr::cli {
namespace {
namespace fs = std::filesystem;

struct ViewState : Flags {
  std::vector<std::string> inputs;
  int port = 0;
  std::string host = "127.0.0.1", export_path, scene, robot;
  bool no_open = false, edit = false;
  viewer::ViewOptions view;
  traj::TrajectoryExportOptions trajectory;
};

void CheckArguments(const ViewState& st) {
  if (st.edit && !st.export_path.empty())
    throw UsageError("--edit needs the server: drop --export");
  if (!st.export_path.empty() && fs::is_directory(st.export_path)) {
    Fail("{}: is a folder: expected an HTML file to write", st.export_path);
  }
  // Every input is recognised before anything is built or written.
  for (const auto& p : st.inputs) {
    const auto kind = viewer::DetectInputKind(p);
    if (st.edit && (kind != viewer::InputKind::kCurve || st.inputs.size() != 1)) {
      throw UsageError("--edit takes exactly one curve JSON (the file it saves to)");
    }
  }
  if (!st.scene.empty()) RequireRegularFile(st.scene, "a scene JSON");
}

// The editor's part of the document: the curve made editable, where to save, and the first
// simulation check when a robot is given.
void AddEditing(Json& doc, const viewer::EditTarget& target, const std::string& token) {
  if (doc["curves"].empty()) Fail("{}: no curve to edit", target.curve_path);
  Json& curve = doc["curves"][0];
  curve["editable"] = true;
  doc["edit"] = {
      {"curve", curve["id"]}, {"save_url", "api/curve?token=" + token}, {"token", token}};
  if (!target.robot.empty()) doc["edit"]["check"] = viewer::CheckCurve(target, curve["nurbs"]);
}

void Run(ViewState& st) {
  st.Resolve();
  st.view.scene_path = st.scene;
  st.view.robot = st.robot;
  if (!st.robot.empty()) CheckRobotArg(st.robot);
  CheckArguments(st);
  const viewer::Bundle bundle = viewer::ReadBundle(viewer::FindBundleDir());
  std::vector<std::string> paths = st.inputs;
  if (st.edit && !st.scene.empty()) paths.push_back(st.scene);
  Json doc = viewer::BuildSceneDocument(st.view, paths);
  if (!st.export_path.empty()) {
    WriteFileAtomic(st.export_path, viewer::InlinePage(bundle.index_html, bundle.viewer_js, doc));
    fmt::print("wrote {}: {}\n", st.export_path, doc.value("summary", ""));
    return;
  }
  viewer::ServerOptions server_options{st.host, st.port, viewer::RandomToken()};
  std::optional<viewer::EditTarget> target;
  if (st.edit) {
    target =
        viewer::EditTarget{st.inputs.front(), st.scene, st.robot, st.trajectory, st.view.simulate};
    AddEditing(doc, *target, server_options.token);
  }
  viewer::ViewerServer server(server_options, bundle, std::move(doc), target);
  if (target) {
    // After a save the served document is rebuilt from the saved file.
    server.SetDocumentRebuilder([&st, paths, target, token = server_options.token] {
      Json d = viewer::BuildSceneDocument(st.view, paths);
      AddEditing(d, *target, token);
      return d;
    });
  }
  server.Start();
  fmt::print("pbdvr view: serving on port {}\n{}\n(Ctrl-C to stop)\n", server.port(), server.url());
  std::fflush(stdout);
  if (!st.no_open) viewer::TryOpenBrowser(server.url());
  server.WaitForSignal();
  fmt::print("pbdvr view: stopped\n");
}

}  // namespace

void AddCommands_view(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand(
      "view",
      "The virtual environment in the browser (thesis ch. 2): sessions (hand, objects, grasps, "
      "tasks), learn folders, curves, trajectories, simulations and mobile plans, served on "
      "127.0.0.1 or exported as one HTML file; --edit drags NURBS control points and saves");
  SetExamples(
      cmd,
      {"pbdvr synth ch3-exp2 --seed 1 -o s.db", "pbdvr view s.db --export s.html",
       "pbdvr synth ch4-exp3 --seed 1 -o exp3 && pbdvr nurbs fit exp3/demo.csv "
       "--control-points 8 -o curve.json",
       "pbdvr view curve.json --export curve.html"},
      "Open s.html from disk: no server, no network. Served instead, until Ctrl-C: `pbdvr view "
      "s.db` prints the URL with its access token (--port 0 picks a free port, --no-open "
      "launches no browser), and `pbdvr view curve.json --edit --robot puma560 "
      "--simulate.base_x_m -0.5` is the NURBS editor with the simulation check on each save.\n"
      "PATH may be a session (.db), a `learn` folder (with its demonstrations CSV to colour them "
      "by cluster), a curve or trajectory JSON, a `simulate` folder, a mobile plan, a scene JSON "
      "or a demonstrations CSV; several are drawn in one world. The page is the bundle in "
      "<bin>/../share/pbdvr/viewer or $PBDVR_VIEWER_DIR (cmake --build build --target "
      "pbdvr_viewer_web). --edit saves to the curve named on the command line only.");
  auto st = std::make_shared<ViewState>();
  cmd->add_option("PATH", st->inputs, "inputs to view")->required();
  cmd->add_option("--port", st->port, "TCP port (0: a free one, printed)");
  cmd->add_option("--host", st->host, "address to bind (127.0.0.1: this machine only)");
  cmd->add_flag("--no-open", st->no_open, "do not launch a browser");
  cmd->add_option("--export", st->export_path, "write one self-contained HTML file and exit");
  cmd->add_flag("--edit", st->edit, "NURBS editor: saves go to the curve file given");
  cmd->add_option("--scene", st->scene,
                  "scene JSON (sessions without objects, simulations, the editor's check)");
  cmd->add_option("--robot", st->robot,
                  "robot (simulation folders: instead of the one named; --edit: the robot that "
                  "follows the curve at each save)");
  st->Add(st->view, "view");
  st->Add(st->trajectory, "trajectory");
  st->Bind(cmd);
  cmd->callback([st] { Run(*st); });
  (void)ctx;
}

}  // namespace pbdvr::cli

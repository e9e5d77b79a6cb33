// `pbdvr grasping` (virtual grasping over a logged session: contacts, grasp and release events,
// object poses) and `pbdvr tasks` (task recognition and the basic-task robot program), thesis
// chapter 3.1.

#include <filesystem>

#include <fmt/format.h>

#include "cli_options.h"
#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/core/progress.h"
#include "pbdvr/hand/registration.h"
#include "pbdvr/scene/grasping.h"
#include "pbdvr/session/session.h"
#include "pbdvr/task/demonstration.h"
#include "pbdvr/task/program.h"
#include "pbdvr/task/recognition.h"

namespace pbdvr::cli {
namespace {

std::string ListingPath(const std::string& json_path) {
  std::filesystem::path p(json_path);
  p.replace_extension(".txt");
  return p.string();
}

}  // namespace

void AddCommands_tasks(CLI::App& app, Context& ctx) {
  {
    auto* cmd = app.add_subcommand(
        "grasping",
        "Virtual grasping over a session (thesis 3.1.1): hand-object contacts (FCL), grasp and "
        "release events and object poses, written to a new session");
    SetExamples(
        cmd,
        {"pbdvr synth ch3-exp1 --seed 1 -o c1.db",
         "pbdvr grasping c1.db --scene datasets/scenes/ch3-exp1.json --recompute -o c1_grasps.db"},
        "A session that already has grasp events keeps them unless --recompute.");
    struct State : Flags {
      std::string in, out, scene, registration;
      bool recompute = false, overwrite = false;
      hand::HandModelOptions hand;
      scene::GraspOptions grasp;
    };
    auto st = std::make_shared<State>();
    cmd->add_option("SESSION", st->in, "session file")->required();
    cmd->add_option("-o,--output", st->out, "session file to write")->required();
    cmd->add_option("--scene", st->scene, "scene JSON (default: the session's objects)");
    cmd->add_option("--registration", st->registration,
                    "registration.json overriding the session's world_from_transmitter");
    cmd->add_flag("--recompute", st->recompute, "recompute even if the session has grasp events");
    cmd->add_flag("--overwrite", st->overwrite, "replace an existing output");
    st->Add(st->hand, "hand");
    st->Add(st->grasp, "grasp");
    st->Bind(cmd);
    cmd->callback([st] {
      st->Resolve();
      if (std::filesystem::exists(st->out) && !st->overwrite) {
        Fail("{}: exists (use --overwrite to replace it)", st->out);
      }
      if (std::filesystem::weakly_canonical(st->in) == std::filesystem::weakly_canonical(st->out)) {
        throw UsageError("the output must differ from the input session");
      }
      const session::SessionReader reader(st->in);
      size_t existing = 0;
      for (const auto& e : reader.Events()) existing += e.kind == "grasp" || e.kind == "release";
      AtomicPath out(st->out);
      session::CopySession(st->in, out.temp_path(), true);
      if (existing > 0 && !st->recompute) {
        out.Commit();
        fmt::print("wrote {}: kept the session's {} grasp/release events (--recompute to redo)\n",
                   st->out, existing);
        return;
      }
      const scene::Scene scene = task::SessionScene(reader, st->scene);
      (void)scene.Table();
      const auto frames = task::SessionHandFrames(reader,
                                                  st->registration.empty()
                                                      ? task::SessionWorldFromTransmitter(reader)
                                                      : hand::ReadRegistration(st->registration),
                                                  st->hand);
      const auto result =
          scene::RunVirtualGrasping(st->grasp, scene, hand::HandModel(st->hand), frames);
      {
        auto writer = session::SessionWriter::Append(out.temp_path());
        writer->ClearDerived();
        if (reader.Objects().empty()) {
          for (const auto& o : scene::ToSessionObjects(scene)) writer->AddObject(o);
        }
        for (const auto& e : result.events) writer->AddEvent(e);
        for (const auto& p : result.poses) writer->AddObjectPose(p);
        for (const auto& c : result.contacts) writer->AddContact(c);
        writer->Close();
      }
      out.Commit();
      if (result.status != scene::GraspingResult::Status::kOk) Warn(result.message);
      fmt::print("wrote {}: {}\n", st->out, result.summary);
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "tasks",
        "Task recognition and robot program (thesis 3.1.2-3.1.3): high-level tasks at each "
        "release, decomposed into the basic tasks of table 3.1");
    SetExamples(cmd,
                {"pbdvr synth ch3-exp2 --seed 1 -o c3.db", "pbdvr tasks c3.db -o program.json",
                 "pbdvr tasks c3.db --recompute --workspace datasets/scenes/ch3-exp2.json -o "
                 "program2.json"},
                "Writes program.txt beside program.json. Exit status 1 also when an operation "
                "could not be\ninterpreted (the program is written, status \"incomplete\").");
    struct State : Flags {
      std::string in, out, listing, scene, workspace, registration;
      bool recompute = false;
      hand::HandModelOptions hand;
      scene::GraspOptions grasp;
      task::RecognitionOptions recognition;
      task::ProgramOptions program;
    };
    auto st = std::make_shared<State>();
    cmd->add_option("SESSION", st->in, "session file")->required();
    cmd->add_option("-o,--output", st->out, "program JSON to write")->required();
    cmd->add_option("--listing", st->listing, "text listing to write (default: OUTPUT.txt)");
    cmd->add_option("--scene", st->scene, "scene JSON of the demonstration (default: session's)");
    cmd->add_option("--workspace", st->workspace,
                    "scene JSON of the workspace the program runs in (default: the "
                    "demonstration's initial layout)");
    cmd->add_option("--registration", st->registration,
                    "registration.json overriding the session's world_from_transmitter");
    cmd->add_flag("--recompute", st->recompute,
                  "recompute grasping even if the session has grasp events");
    st->Add(st->hand, "hand");
    st->Add(st->grasp, "grasp");
    st->Alias("grasp.snap_fixture", "snap");
    st->Add(st->recognition, "recognition");
    st->Add(st->program, "program");
    st->Bind(cmd);
    cmd->callback([st, &ctx] {
      st->Resolve();
      task::LoadOptions load;
      load.scene_path = st->scene;
      load.recompute = st->recompute;
      load.hand = st->hand;
      load.grasp = st->grasp;
      if (!st->registration.empty())
        load.world_from_transmitter = hand::ReadRegistration(st->registration);
      const auto loaded = task::LoadDemonstration(st->in, load);
      const auto recognised = task::RecogniseTasks(st->recognition, loaded.demo);
      const scene::Scene workspace =
          st->workspace.empty() ? loaded.demo.scene : scene::ReadScene(st->workspace);
      task::Program program =
          task::GenerateProgram(st->program, recognised.tasks, recognised.issues, workspace);
      program.session = st->in;
      program.demonstration_scene = st->scene.empty() ? "session objects" : st->scene;
      Json j = task::ProgramToJson(program);
      j["config"] = ResolvedConfig(st->registry, ctx);
      const std::string listing = st->listing.empty() ? ListingPath(st->out) : st->listing;
      AtomicFile json_file(st->out), text_file(listing);
      json_file.stream() << j.dump(2) << "\n";
      text_file.stream() << task::ProgramListing(program);
      json_file.Commit();
      text_file.Commit();
      for (const auto& i : program.issues) Warn(i.message);
      if (!program.complete()) ctx.exit_code = 1;
      fmt::print("wrote {} and {}: {} ({}{})\n", st->out, listing, program.summary,
                 recognised.summary,
                 loaded.recomputed ? ", grasping recomputed: " + loaded.grasping->summary : "");
    });
  }
}

}  // namespace pbdvr::cli

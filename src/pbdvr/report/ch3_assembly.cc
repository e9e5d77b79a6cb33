// Chapter 3.1 of the report: table 3.1 (high-level task decomposition) and, for the three
// assembly experiments of section 3.1.6, the recognised task list and the basic-task program
// from synthetic demonstrations (pbdvr synth ch3-exp1..3), checked against the generated truth.

#include <filesystem>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"
#include "pbdvr/report/common.h"
#include "pbdvr/report/experiments.h"
#include "pbdvr/report/thesis_report.h"
#include "pbdvr/synth/ch3_assembly.h"
#include "pbdvr/synth/registry.h"
#include "pbdvr/task/demonstration.h"
#include "pbdvr/task/program.h"
#include "pbdvr/task/recognition.h"

namespace pbdvr::report {
namespace {

namespace fs = std::filesystem;

Table Table31() {
  Table t;
  t.caption = "Table 3.1: High level tasks decomposition (pbdvr task::SymbolicDecomposition)";
  t.columns = {"", "P&POnTab", "P&POnObj", "PegInHole"};
  const auto a = task::SymbolicDecomposition(task::TaskType::kPickAndPlaceOnTable);
  const auto b = task::SymbolicDecomposition(task::TaskType::kPickAndPlaceOnObj);
  const auto c = task::SymbolicDecomposition(task::TaskType::kPegInHole);
  for (size_t i = 0; i < a.size(); ++i) {
    t.AddRow({std::to_string(i + 1), a[i].Text(), b[i].Text(), c[i].Text()});
  }
  t.note =
      "Same ten steps and arguments as the thesis. TOP, TABLE and DOWN are environment constants "
      "of the workspace; z_f comes from the contact relation (the supporting top face).";
  return t;
}

}  // namespace

void BuildCh3Assembly(ThesisReport& report) {
  const uint64_t seed = report.options().random_seed;
  ScratchDir scratch("ch3", seed);
  std::string page =
      "# Chapter 3.1: assembly tasks with fixed-base manipulation\n\n"
      "Synthetic demonstrations (`pbdvr synth ch3-expN`, seed " +
      std::to_string(seed) +
      "): glove and tracker samples only. `pbdvr tasks` recomputes the virtual grasping (FCL "
      "contacts, friction-cone grasp test), recognises one high-level task at each release and "
      "decomposes it into the basic tasks of table 3.1.\n\n";
  const std::string t31 = report.WriteTable("ch3/table_3_1", Table31());
  page += "## Table 3.1\n\n" + Table31().ToMarkdown() + "\n";
  int all_match = 0;
  for (int e = 1; e <= 3; ++e) {
    const std::string name = fmt::format("ch3-exp{}", e);
    const std::string db = scratch.Path(name + ".db");
    GenerateSynthetic(name, seed, db);
    task::LoadOptions load;
    load.recompute = true;
    load.grasp.snap_fixture = e == 3;  // the visual fixture of experiment 3
    const auto loaded = task::LoadDemonstration(db, load);
    const auto rec = task::RecogniseTasks({}, loaded.demo);
    // The shipped scene (the simulation layout for experiment 3), as a user would load it.
    const scene::Scene workspace = RepositoryScene(e == 3 ? "ch3-exp3-sim" : name);
    task::Program program = task::GenerateProgram({}, rec.tasks, rec.issues, workspace);
    program.session = name;
    const auto truth = synth::Ch3GroundTruth(e);
    Table tasks;
    tasks.caption = fmt::format("Experiment {}: recognised high-level tasks", e);
    tasks.columns = {"#", "task", "object", "target", "grasp (s)", "release (s)", "ground truth"};
    bool match = rec.tasks.size() == truth.size();
    for (size_t i = 0; i < rec.tasks.size(); ++i) {
      const auto& t = rec.tasks[i];
      const bool ok = i < truth.size() && truth[i].type == task::TaskTypeName(t.type) &&
                      truth[i].object == t.object && truth[i].target == t.target;
      match &= ok;
      tasks.AddRow({std::to_string(i + 1), std::string(task::TaskTypeName(t.type)), t.object,
                    t.target.empty() ? Empty() : t.target, Fixed(t.grasp_t_ns * 1e-9, 2),
                    Fixed(t.release_t_ns * 1e-9, 2), ok ? "match" : "MISMATCH"});
    }
    all_match += match ? 1 : 0;
    tasks.note = fmt::format("{}; {} issue(s); {}", loaded.grasping ? loaded.grasping->summary : "",
                             rec.issues.size(),
                             match ? "sequence equals the generated ground truth"
                                   : "sequence DIFFERS from the generated ground truth");
    Table prog;
    prog.caption =
        fmt::format("Experiment {}: basic-task program in workspace {}", e, program.workspace);
    prog.columns = {"task", "step", "basic task", "value"};
    for (size_t k = 0; k < program.steps.size(); ++k) {
      const auto& s = program.steps[k];
      for (size_t i = 0; i < s.basic.size(); ++i) {
        const auto& b = s.basic[i];
        std::string value = Empty();
        if (b.op == task::BasicOp::kMoveXy) value = Fixed(b.x_m, 3) + ", " + Fixed(b.y_m, 3) + " m";
        if (b.op == task::BasicOp::kMoveZ) value = Fixed(b.z_m, 3) + " m";
        if (b.op == task::BasicOp::kRotZ) value = Fixed(b.yaw_rad * 180 / M_PI, 1) + " deg";
        if (b.op == task::BasicOp::kAttachObj || b.op == task::BasicOp::kDetachObj)
          value = s.task.object;
        prog.AddRow({fmt::format("{} {}", k + 1, task::TaskTypeName(s.task.type)),
                     std::to_string(i + 1), b.Text(), value});
      }
    }
    prog.note = fmt::format(
        "TABLE {:.3f} m, TOP {:.3f} m; z values are heights of the held "
        "object's centre{}",
        program.environment.table_z_m, program.environment.top_z_m,
        e == 3 ? "; resolved in the simulation layout (datasets/scenes/ch3-exp3-sim.json), "
                 "which differs from the demonstration's"
               : "");
    report.WriteTable(fmt::format("ch3/exp{}_tasks", e), tasks);
    report.WriteTable(fmt::format("ch3/exp{}_program", e), prog);
    page += fmt::format("## Experiment {}\n\n", e) + tasks.ToMarkdown() + "\n" + prog.ToMarkdown() +
            "\n";
    if (e == 2 && !rec.tasks.empty()) {
      // Thesis figures 2.2-2.6: the virtual hand holding the first object it grasps, half way
      // between grasp and release, as the demonstrator saw it.
      ViewerFigure f;
      f.stem = "ch3/viewer_exp2_session";
      f.thesis = "figures 2.2-2.6";
      f.title = fmt::format("Experiment 2 session: the virtual hand holding {} (synthetic)",
                            rec.tasks.front().object);
      f.inputs = {db};
      f.time_s = 0.5e-9 *
                 static_cast<double>(rec.tasks.front().grasp_t_ns + rec.tasks.front().release_t_ns);
      page += report.DrawViewerFigure(std::move(f));
    }
    report.Record(
        {fmt::format("ch3 exp {}", e),
         fmt::format("Experiment {} (section 3.1.6): recognised tasks and program", e), true,
         "ch3/ch3.md", SyntheticSource(name, seed),
         match ? "recognised sequence equals the ground truth" : "MISMATCH with ground truth"});
  }
  report.WritePage("ch3/ch3.md", page);
  report.Record({"table 3.1", "High level tasks decomposition", true, t31, "pbdvr task module",
                 fmt::format("{} of 3 experiments recognised as generated", all_match)});
}

}  // namespace pbdvr::report

namespace pbdvr::report {
Chapter Ch3AssemblyChapter() {
  return {"Chapter 3.1: assembly tasks (virtual grasping, task recognition, programs)",
          BuildCh3Assembly};
}
}  // namespace pbdvr::report

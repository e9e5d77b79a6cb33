// Trajectory learning (thesis chapter 4): `pbdvr demos`, `pbdvr cluster`, `pbdvr learn`.

#include <filesystem>
#include <memory>

#include <fmt/format.h>

#include "cli_inputs.h"
#include "cli_options.h"
#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/traj/learn.h"

namespace pbdvr::cli {
namespace {

// --threshold and --num-clusters are alternatives on the command line (in a config file,
// num_clusters > 0 wins over the threshold).
void ExcludeThresholdAndCount(CLI::App* cmd) {
  CLI::Option* threshold = cmd->get_option_no_throw("--threshold");
  CLI::Option* count = cmd->get_option_no_throw("--num-clusters");
  if (threshold && count) threshold->excludes(count);
}

// inputs.txt of a learn folder: the demonstrations it was learned from, one path a line,
// relative to the folder (so that the two can move together), after a comment line. `pbdvr
// view FOLDER` reads them from here when no demonstrations CSV is given.
std::string InputsList(const session::InputList& inputs, const std::string& out_dir) {
  namespace fs = std::filesystem;
  const fs::path base = fs::weakly_canonical(fs::absolute(out_dir));
  std::string text = "# the inputs of `pbdvr learn`, relative to this folder\n";
  for (const auto& in : inputs.inputs) {
    text += fs::weakly_canonical(fs::absolute(in.path)).lexically_relative(base).string() + "\n";
  }
  return text;
}

}  // namespace

void AddCommands_learn(CLI::App& app, Context& ctx) {
  {
    auto* cmd = app.add_subcommand(
        "demos",
        "Demonstrations (the grasped object's path between each grasp and release, eq. 2.3) "
        "from sessions or demonstrations CSVs, as one demo,t,x,y,z CSV");
    SetExamples(cmd,
                {"pbdvr synth ch4-exp1 --seed 1 -o a.db", "pbdvr synth ch4-exp1 --seed 2 -o b.db",
                 "pbdvr demos a.db b.db -o demos.csv",
                 "pbdvr demos datasets/manifests/kinesthetic-3d.csv --rate-hz 97 -o k3d.csv",
                 "pbdvr demos datasets/examples/pick-box-mm.csv --units mm --columns "
                 "demo=trial,t=time,x=px,y=py,z=pz -o box.csv"},
                "Output columns: demo,t,x,y,z (m, s), source when demo ids repeat across inputs, "
                "then the\nmanifest's label columns.");
    struct State : Flags {
      InputArgs inputs;
      std::string out;
      PositionArgs positions;
    };
    auto st = std::make_shared<State>();
    st->inputs.Add(cmd, "INPUT", "session file(s) or demonstrations CSV(s)");
    cmd->add_option("-o,--output", st->out, "demonstrations CSV to write")->required();
    st->positions.AddFlags(cmd);
    st->positions.AddTo(*st);
    st->Bind(cmd);
    cmd->callback([st] {
      st->Resolve();
      const auto inputs = st->inputs.Expand();
      const auto demos = session::LoadDemonstrations(inputs, st->positions.csv);
      if (demos.empty()) Fail("no demonstrations in {}", fmt::join(st->inputs.args, ", "));
      session::WriteDemonstrationsCsv(st->out, demos, inputs.label_names);
      size_t samples = 0;
      for (const auto& d : demos) samples += d.position_m.size();
      fmt::print("wrote {}: {} demonstrations ({} samples) from {} input(s)\n", st->out,
                 demos.size(), samples, inputs.inputs.size());
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "cluster",
        "Average-link hierarchical clustering of demonstrations (thesis 4.3.1, eq. 4.1-4.2): "
        "distance filter, equalization, distance matrix, merge until --threshold or "
        "--num-clusters");
    SetExamples(cmd,
                {"pbdvr synth ch4-exp4 --seed 1 -o demos.csv",
                 "pbdvr cluster demos.csv --threshold 0.05 -o clusters.csv --linkage Z.csv"},
                "clusters.csv: demo,cluster (clusters numbered 1.. by their first demo). Z.csv: "
                "SciPy\nlinkage matrix left,right,distance,size (0-based ids, merged clusters m, "
                "m+1, ...).");
    struct State : StageFlags<traj::ClusterStageOptions> {
      InputArgs inputs;
      std::string out, linkage;
      PositionArgs positions;
    };
    auto st = std::make_shared<State>();
    st->inputs.Add(cmd, "INPUT", "demonstrations CSV(s) or session file(s)");
    cmd->add_option("-o,--output", st->out, "clusters CSV to write (demo,cluster)")->required();
    cmd->add_option("--linkage", st->linkage, "also write the SciPy-style linkage matrix here");
    st->positions.AddFlags(cmd);
    st->Add(st->options);
    st->positions.AddTo(*st);
    st->Bind(cmd);
    st->AfterBind([cmd] { ExcludeThresholdAndCount(cmd); });
    cmd->callback([st] {
      st->Resolve();
      st->options.ApplySeed();  // after Check(): a seed is never invalid
      const auto demos = session::LoadDemonstrations(st->inputs.Expand(), st->positions.csv);
      const traj::ClusterStageResult r = traj::RunClusterStage(st->options, demos);
      AtomicFile clusters(st->out);
      traj::WriteClustersCsv(clusters.stream(), r);
      std::unique_ptr<AtomicFile> linkage;
      if (!st->linkage.empty()) {
        linkage = std::make_unique<AtomicFile>(st->linkage);
        traj::WriteLinkageCsv(linkage->stream(), r.clustering);
        linkage->Commit();
      }
      clusters.Commit();
      fmt::print("wrote {}: {}\n", st->out, r.summary);
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "learn",
        "Trajectory learning (thesis algorithm 4): cluster the demonstrations, select the n most "
        "consistent of each cluster by HMM likelihood, fit one NURBS per cluster and write one "
        "robot-ready trajectory per cluster");
    SetExamples(
        cmd,
        {"pbdvr synth ch4-exp4 --seed 1 -o demos.csv",
         "pbdvr learn demos.csv --config experiments/ch4-exp4.toml -o learned",
         "pbdvr learn datasets/kinesthetic-3d/3D-pick-box.csv --rate-hz 97 -o box"},
        "Writes clusters.csv, linkage.csv, selection.csv (table 4.1), convergence.csv (figure "
        "4.12),\ntrajectory_<cluster>.json/.csv, config.toml, summary.json and inputs.txt (the "
        "inputs,\nrelative to the folder, that `pbdvr view FOLDER` draws). A manifest's label "
        "columns\n(subject, condition, ...) end every row of clusters.csv and selection.csv.");
    struct State : StageFlags<traj::LearnOptions> {
      InputArgs inputs;
      std::string out;
      PositionArgs positions;
    };
    auto st = std::make_shared<State>();
    st->inputs.Add(cmd, "INPUT", "demonstrations CSV(s) or session file(s)");
    cmd->add_option("-o,--output", st->out, "output folder (replaced atomically)")->required();
    st->positions.AddFlags(cmd);
    st->Add(st->options);
    st->positions.AddTo(*st);
    st->Bind(cmd);
    st->AfterBind([cmd] { ExcludeThresholdAndCount(cmd); });
    cmd->callback([st, &ctx] {
      st->Resolve();
      st->options.ApplySeed();  // after Check(): a seed is never invalid
      const auto inputs = st->inputs.Expand();
      const auto demos = session::LoadDemonstrations(inputs, st->positions.csv);
      AtomicDir dir(st->out);  // before the run: a file in the way fails now, not minutes later
      const traj::LearnResult r = traj::RunLearn(st->options, demos);
      traj::WriteLearnOutputs(dir, r);
      WriteFileAtomic(dir.Path("inputs.txt"), InputsList(inputs, st->out));
      WriteFileAtomic(dir.Path("config.toml"),
                      ResolvedConfig(st->registry, ctx, st->options.clustering.random_seed));
      dir.Commit();
      fmt::print("wrote {}: {}\n", st->out, r.summary);
    });
  }
}

}  // namespace pbdvr::cli

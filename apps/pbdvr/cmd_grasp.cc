// Grasp analysis (thesis chapter 5): postures from sessions, training, classification with the
// contact heuristics of table 5.1, evaluation tables, Barrett grasp database, pregrasp plans.

#include <filesystem>
#include <memory>

#include <fmt/format.h>

#include "cli_inputs.h"
#include "cli_options.h"
#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/grasp/barrett.h"
#include "pbdvr/grasp/classifier.h"
#include "pbdvr/grasp/evaluation.h"
#include "pbdvr/grasp/pregrasp.h"
#include "pbdvr/grasp/session_postures.h"
#include "pbdvr/grasp/taxonomy_file.h"
#include "pbdvr/report/table.h"

namespace pbdvr::cli {
namespace {

using namespace pbdvr::grasp;

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// How postures CSV are read: --angle-units and --no-plausibility-check (glove_plausibility.h).
struct AngleFlags {
  std::string units = "rad";
  bool no_check = false;
  void Add(CLI::App* cmd) {
    cmd->add_option("--angle-units", units, "joint angles of the postures CSV: rad or deg")
        ->check(CLI::IsMember({"rad", "deg"}));
    cmd->add_flag("--no-plausibility-check", no_check,
                  "accept glove angles that cannot be radians of a hand (|a| > 3.5 rad, a "
                  "spread over a full turn)");
  }
  PostureReadOptions Read(const Taxonomy* taxonomy) const {
    PostureReadOptions o;
    o.taxonomy = taxonomy;
    o.angle_units = units;
    o.plausibility_check = !no_check;
    return o;
  }
};

// A model file (JSON) or training postures (CSV), by content. A JSON model brings its own
// taxonomy; a --grasp.taxonomy given beside it must be the same.
GraspModel LoadModelOrTrain(const std::string& path, const GraspTrainOptions& train,
                            const TaxonomyFile& taxonomy, const AngleFlags& angles) {
  const std::string text = ReadFile(path);
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '{') {
    Json j;
    try {
      j = Json::parse(text);
    } catch (const std::exception& e) {
      Fail("{}: not valid JSON ({})", path, e.what());
    }
    GraspModel m = GraspModelFromJson(j, path);
    if (!train.taxonomy_file.empty() && !m.taxonomy.SameClasses(taxonomy.taxonomy)) {
      Fail("{}: the model's taxonomy '{}' is not {} ('{}')", path, m.taxonomy.name,
           train.taxonomy_file, taxonomy.taxonomy.name);
    }
    return m;
  }
  return TrainGraspModel(train, ReadPosturesCsv(path, angles.Read(&taxonomy.taxonomy))).model;
}

// The classes present (true or predicted), in label order.
report::Table ConfusionTable(const ClassConfusion& m) {
  report::Table t;
  t.caption = "Confusion matrix (rows: true grasp, columns: predicted grasp)";
  t.columns = {"true\\predicted"};
  for (int c : m.labels) t.columns.push_back(std::to_string(c));
  for (size_t r = 0; r < m.labels.size(); ++r) {
    std::vector<std::string> row = {std::to_string(m.labels[r])};
    for (int n : m.counts[r]) row.push_back(std::to_string(n));
    t.AddRow(row);
  }
  return t;
}

report::Table RatesTable(const std::vector<RateRow>& rows) {
  report::Table t;
  t.caption = "Recognition rates (correct / trials)";
  t.columns = {"label", "trials", "correct", "rate"};
  for (const auto& r : rows) {
    t.AddRow({r.name, std::to_string(r.trials), std::to_string(r.correct),
              r.trials ? FormatNumber(r.rate) : report::Empty()});
  }
  return t;
}

}  // namespace

void AddCommands_grasp(CLI::App& app, Context& ctx) {
  auto* group = GetOrAddGroup(app, "grasp",
                              "Grasp analysis (thesis ch. 5): classify, evaluate, map to a "
                              "Barrett hand, plan pregrasps");
  SetExamples(group,
              {"pbdvr synth ch5-grasp --seed 1 -o g5",
               "pbdvr grasp train g5/training.csv --grasp.train_subject e1 -o e1.json",
               "pbdvr grasp classify --train e1.json --test g5/postures.csv -o predictions.csv",
               "pbdvr grasp evaluate predictions.csv -o eval"});
  {
    auto* cmd = group->add_subcommand(
        "postures",
        "Grasp postures CSV from sessions: glove angles, contacts and contact "
        "normals (hand frame) at each grasp event");
    SetExamples(cmd,
                {"pbdvr synth ch5-grasp --seed 1 -o g5",
                 "pbdvr grasp postures g5/demo.db -o postures_again.csv"},
                "",
                "Sessions: files, folders (--recursive), quoted glob patterns or a manifest CSV.");
    struct State : StageFlags<SessionPostureOptions> {
      InputArgs inputs;
      std::vector<std::string> sessions;
      std::string out;
    };
    auto st = std::make_shared<State>();
    st->inputs.Add(cmd, "SESSION", "session file(s)");
    cmd->add_option("-o,--output", st->out, "postures CSV to write")->required();
    st->Bind(cmd, "postures");
    cmd->callback([st] {
      st->Resolve();
      for (const auto& input : st->inputs.Expand({".db"}).inputs) {
        st->sessions.push_back(input.path);
      }
      std::vector<Posture> all;
      for (const auto& s : st->sessions) {
        auto p = PosturesFromSession(st->options, s);
        all.insert(all.end(), p.begin(), p.end());
      }
      WriteFileAtomic(st->out, PosturesToCsv(all));
      int labelled = 0;
      for (const auto& p : all) labelled += p.label > 0;
      fmt::print("wrote {}: {} postures from {} session(s), {} labelled\n", st->out, all.size(),
                 st->sessions.size(), labelled);
    });
  }
  {
    auto* cmd = group->add_subcommand(
        "train",
        "Grasp model from labelled postures: joint selection by variance analysis "
        "(figure 5.3) and one pattern per grasp");
    SetExamples(cmd, {"pbdvr synth ch5-grasp --seed 1 -o g5",
                      "pbdvr grasp train g5/training.csv --grasp.train_subject e1 -o e1.json",
                      "pbdvr grasp train datasets/taxonomies/example_postures.csv --grasp.taxonomy "
                      "datasets/taxonomies/cutkosky16.json --grasp.features all -o c16.json"});
    struct State : StageFlags<GraspTrainOptions> {
      std::string in, out;
      AngleFlags angles;
    };
    auto st = std::make_shared<State>();
    cmd->add_option("POSTURES", st->in, "labelled postures CSV")->required();
    cmd->add_option("-o,--output", st->out, "model JSON to write")->required();
    st->angles.Add(cmd);
    st->Add(st->options, "grasp");
    st->Alias("grasp.features", "features");
    st->Bind(cmd);
    cmd->callback([st] {
      st->Resolve();
      const TaxonomyFile taxonomy = LoadTaxonomy(st->options.taxonomy_file);
      const auto result = TrainGraspModel(
          st->options, ReadPosturesCsv(st->in, st->angles.Read(&taxonomy.taxonomy)));
      WriteJsonFile(st->out, GraspModelToJson(result.model));
      fmt::print("wrote {}: {}\n", st->out, result.summary);
    });
  }
  {
    auto* cmd = group->add_subcommand(
        "classify",
        "Classify grasp postures: nearest-neighbour ranking of the grasp patterns, "
        "then the contact heuristics of table 5.1");
    SetExamples(
        cmd,
        {"pbdvr synth ch5-grasp --seed 1 -o g5",
         "pbdvr grasp train g5/training.csv --grasp.train_subject e1 -o e1.json",
         "pbdvr grasp classify --train e1.json --test g5/postures.csv -o predictions.csv",
         "pbdvr grasp classify --train g5/training.csv --test g5/postures.csv --no-heuristics "
         "--features all -o p.csv",
         "pbdvr grasp classify --train datasets/taxonomies/example_postures.csv --test "
         "datasets/taxonomies/example_postures.csv --grasp.taxonomy "
         "datasets/taxonomies/cutkosky16.json --features all --grasp.patterns all -o c16.csv"});
    struct State : StageFlags<GraspClassifyOptions> {
      std::string train, test, out;
      bool no_heuristics = false;
      GraspTrainOptions train_options;
      AngleFlags angles;
    };
    auto st = std::make_shared<State>();
    cmd->add_option("--train", st->train, "model JSON (grasp train) or labelled postures CSV")
        ->required();
    cmd->add_option("--test", st->test, "postures CSV to classify (labelled)")->required();
    cmd->add_option("-o,--output", st->out, "predictions CSV: subject,trial,label,predicted")
        ->required();
    cmd->add_flag("--no-heuristics", st->no_heuristics,
                  "nearest-neighbour ranking only (the thesis's ablation)");
    st->angles.Add(cmd);
    st->Add(st->train_options, "grasp");
    st->Add(st->options, "classify");
    st->Alias("grasp.features", "features");
    st->Bind(cmd);
    cmd->callback([st] {
      st->Resolve();
      if (st->no_heuristics) st->options.use_heuristics = false;
      const TaxonomyFile taxonomy = LoadTaxonomy(st->train_options.taxonomy_file);
      const GraspModel model = LoadModelOrTrain(st->train, st->train_options, taxonomy, st->angles);
      const PostureSet test = ReadPosturesCsv(st->test, st->angles.Read(&model.taxonomy));
      const bool own_rules =
          taxonomy.has_heuristics && taxonomy.taxonomy.SameClasses(model.taxonomy);
      const auto result =
          ClassifyPostures(st->options, model, test, own_rules ? &taxonomy.heuristics : nullptr);
      WriteFileAtomic(st->out, PredictionsToCsv(result.predictions));
      fmt::print("wrote {}: {}\n", st->out, result.summary);
    });
  }
  {
    auto* cmd = group->add_subcommand(
        "evaluate",
        "Confusion matrix and recognition rates (tables 5.2/5.3) of a predictions "
        "CSV, as CSV, Markdown and LaTeX");
    SetExamples(
        cmd,
        {"pbdvr synth ch5-grasp --seed 1 -o g5",
         "pbdvr grasp classify --train g5/training.csv --test g5/postures.csv -o predictions.csv",
         "pbdvr grasp evaluate predictions.csv -o eval",
         "pbdvr grasp classify --train datasets/taxonomies/example_postures.csv --test "
         "datasets/taxonomies/example_postures.csv --grasp.taxonomy "
         "datasets/taxonomies/cutkosky16.json --features all --grasp.patterns all -o c16.csv",
         "pbdvr grasp evaluate c16.csv --grasp.taxonomy datasets/taxonomies/cutkosky16.json -o "
         "eval16"});
    auto in = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    auto taxonomy_file = std::make_shared<std::string>();
    cmd->add_option("PREDICTIONS", *in, "predictions CSV (subject,trial,label,predicted)")
        ->required();
    cmd->add_option("-o,--output", *out, "output folder (replaced atomically)")->required();
    cmd->add_option("--grasp.taxonomy", *taxonomy_file,
                    "grasp taxonomy JSON of the labels (empty: the thesis's eleven grasps)");
    cmd->callback([in, out, taxonomy_file] {
      const TaxonomyFile taxonomy = LoadTaxonomy(*taxonomy_file);
      const auto predictions = ReadPredictionsCsv(*in, taxonomy.taxonomy);
      const auto confusion = ConfusionOfPresent(predictions);
      const auto rates = Rates(confusion, taxonomy.taxonomy);
      AtomicDir dir(*out);
      const report::Table c = ConfusionTable(confusion), r = RatesTable(rates);
      WriteFileAtomic(dir.Path("confusion.csv"), c.ToCsv());
      WriteFileAtomic(dir.Path("confusion.md"), c.ToMarkdown());
      WriteFileAtomic(dir.Path("confusion.tex"), c.ToLatex());
      WriteFileAtomic(dir.Path("rates.csv"), r.ToCsv());
      WriteFileAtomic(dir.Path("rates.md"), r.ToMarkdown());
      WriteFileAtomic(dir.Path("rates.tex"), r.ToLatex());
      dir.Commit();
      const RateRow& overall = rates.back();
      fmt::print("wrote {}: {} predictions, overall {} of {} correct ({:.1f}%)\n", *out,
                 predictions.size(), overall.correct, overall.trials, 100.0 * overall.rate);
    });
  }
  {
    auto* cmd = group->add_subcommand(
        "map",
        "Per-user Barrett grasp database: each (grouped) grasp label with its 4 Barrett "
        "joint values from the proportional joint map");
    SetExamples(
        cmd,
        {"pbdvr synth ch5-grasp --seed 1 -o g5",
         "pbdvr grasp map g5/training.csv -o grasp_db.json --barrett datasets/grasp/barrett.json"});
    auto in = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    auto barrett = std::make_shared<std::string>();
    auto angles = std::make_shared<AngleFlags>();
    cmd->add_option("POSTURES", *in, "labelled postures CSV")->required();
    angles->Add(cmd);
    cmd->add_option("-o,--output", *out, "grasp database JSON")->required();
    cmd->add_option("--barrett", *barrett,
                    "Barrett mapping JSON (default: built-in = "
                    "datasets/grasp/barrett.json)");
    cmd->callback([in, out, barrett, angles] {
      const BarrettConfig config =
          barrett->empty() ? DefaultBarrettConfig() : ReadBarrettConfig(*barrett);
      const auto postures = ReadPosturesCsv(*in, angles->Read(nullptr));
      const GraspDatabase db = BuildGraspDatabase(config, postures.postures);
      Json j = GraspDatabaseToJson(db);
      j["barrett"] = BarrettConfigToJson(config);
      WriteJsonFile(*out, j);
      size_t entries = 0;
      for (const auto& [u, e] : db.users) entries += e.size();
      fmt::print("wrote {}: {} user(s), {} grasp entries from {} postures\n", *out, db.users.size(),
                 entries, postures.postures.size());
    });
  }
  {
    auto* cmd = group->add_subcommand(
        "pregrasp",
        "Pregrasp plan from a session: the approach path to a grasp fitted with the "
        "error-bounded NURBS, hand orientation from the tracker, Barrett preshape at "
        "90% of the demonstrated flexion (Cartesian; no arm IK)");
    SetExamples(cmd, {"pbdvr synth ch5-grasp --seed 1 -o g5",
                      "pbdvr grasp pregrasp g5/demo.db -o plan.json --fit.tolerance 0.005"});
    struct State : StageFlags<PregraspOptions> {
      std::string session, out;
    };
    auto st = std::make_shared<State>();
    cmd->add_option("SESSION", st->session, "session file")->required();
    cmd->add_option("-o,--output", st->out,
                    "plan JSON (a CSV twin of the waypoints is written beside it)")
        ->required();
    st->Bind(cmd, "pregrasp");
    cmd->callback([st, &ctx] {
      st->Resolve();
      const PregraspPlan plan = PlanPregrasp(st->options, st->session);
      std::string csv = st->out;
      csv = EndsWith(csv, ".json") ? csv.substr(0, csv.size() - 5) + ".csv" : csv + ".csv";
      AtomicFile json_file(st->out), csv_file(csv);
      json_file.stream() << PregraspPlanToJson(plan).dump(2) << "\n";
      csv_file.stream() << PregraspPlanCsv(plan);
      json_file.Commit();
      csv_file.Commit();
      fmt::print("wrote {} and {}: {}\n", st->out, csv, plan.summary);
      if (plan.status != PregraspPlan::Status::kOk) {
        fmt::print(stderr, "pbdvr: warning: {}\n", plan.message);
        ctx.exit_code = 1;
      }
    });
  }
}

}  // namespace pbdvr::cli

// `pbdvr workflow init` and `pbdvr workflow inspect`: the two commands the batch workflow
// (workflow/Snakefile, workflow/README.md) needs besides the stage commands. `init` sets up a
// study folder from a folder of sessions or a manifest; `inspect` is the per-session check
// (validate + info as one JSON, written atomically, so that Snakemake can depend on it).

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "cli_options.h"
#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/session/inspect.h"
#include "pbdvr/session/session.h"

namespace pbdvr::cli {
namespace {

namespace fs = std::filesystem;

struct ManifestRow {
  std::string path, subject, condition, session, kind;
};

// A session's kind from its content when its meta does not say: labelled grasps (chapter 5),
// trial blocks with a peg (chapter 6), other grasp/release pairs (chapter 4 demonstrations).
std::string DetectKind(const session::SessionReader& r) {
  const auto meta = r.Meta();
  if (meta.count("kind")) return meta.at("kind");
  bool labelled = false, demos = false, peg = false;
  for (const auto& e : r.Events()) {
    if (e.kind != "grasp") continue;
    if (e.data_json.find("\"label\"") != std::string::npos ||
        e.data_json.find("\"grasp\"") != std::string::npos) {
      labelled = true;
    } else if (e.object == "peg") {
      peg = true;
    } else {
      demos = true;
    }
  }
  if (labelled) return "grasps";
  if (peg) return "fixtures";
  return demos ? "routes" : "other";
}

ManifestRow RowFromSession(const fs::path& path) {
  const session::SessionReader r(path.string());
  const auto meta = r.Meta();
  ManifestRow row;
  row.path = fs::absolute(path).lexically_normal().string();
  row.subject = meta.count("subject") ? meta.at("subject") : path.stem().string();
  row.condition = meta.count("condition") ? meta.at("condition") : "all";
  row.session = meta.count("session") ? meta.at("session") : path.stem().string();
  row.kind = DetectKind(r);
  return row;
}

// Rows of a manifest CSV (path,subject[,condition,session,kind,...]); paths are relative to the
// manifest's folder. Missing kinds are read from the sessions.
std::vector<ManifestRow> ReadManifest(const fs::path& manifest) {
  const CsvTable t = ReadCsv(manifest.string());
  const int path = t.RequireColumn("path"), subject = t.RequireColumn("subject");
  const int condition = t.Column("condition"), session = t.Column("session");
  const int kind = t.Column("kind");
  std::vector<ManifestRow> rows;
  for (size_t i = 0; i < t.num_rows(); ++i) {
    fs::path p = t.Text(i, path);
    if (p.is_relative()) p = manifest.parent_path() / p;
    if (!fs::is_regular_file(p))
      t.FailAt(i, path, fmt::format("no such session file {}", p.string()));
    ManifestRow row;
    row.path = fs::absolute(p).lexically_normal().string();
    row.subject = t.Text(i, subject);
    if (row.subject.empty()) t.FailAt(i, subject, "empty subject");
    row.condition = condition >= 0 && !t.Text(i, condition).empty() ? t.Text(i, condition) : "all";
    row.session = session >= 0 ? t.Text(i, session) : p.stem().string();
    row.kind = kind >= 0 ? t.Text(i, kind) : "";
    if (row.kind.empty()) row.kind = DetectKind(session::SessionReader(row.path));
    rows.push_back(row);
  }
  return rows;
}

std::vector<ManifestRow> CollectSessions(const fs::path& input) {
  if (fs::is_regular_file(input)) return ReadManifest(input);
  if (!fs::is_directory(input)) Fail("{}: neither a manifest CSV nor a folder", input.string());
  if (fs::is_regular_file(input / "manifest.csv")) return ReadManifest(input / "manifest.csv");
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(input)) {
    if (e.is_regular_file() && session::IsSessionFile(e.path().string())) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<ManifestRow> rows;
  for (const auto& f : files) rows.push_back(RowFromSession(f));
  if (rows.empty()) Fail("{}: no session files found", input.string());
  return rows;
}

// The Snakefile names sessions by file stem (outputs go to results/sessions/<stem>/).
void CheckUniqueStems(const std::vector<ManifestRow>& rows) {
  std::map<std::string, std::string> seen;
  for (const auto& r : rows) {
    const std::string stem = fs::path(r.path).stem().string();
    if (auto [it, fresh] = seen.emplace(stem, r.path); !fresh) {
      Fail("sessions {} and {} have the same name '{}': rename one (outputs are named by it)",
           it->second, r.path, stem);
    }
  }
}

std::string ManifestCsv(const std::vector<ManifestRow>& rows) {
  std::ostringstream out;
  CsvWriter csv(out);
  csv.Row({"path", "subject", "condition", "session", "kind"});
  for (const auto& r : rows) csv.Row({r.path, r.subject, r.condition, r.session, r.kind});
  return out.str();
}

std::string YamlQuote(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return q + "\"";
}

std::string StudyConfig(const std::string& pbdvr_binary, const std::vector<ManifestRow>& rows) {
  std::set<std::string> subjects, conditions, kinds;
  for (const auto& r : rows) {
    subjects.insert(r.subject);
    conditions.insert(r.condition);
    kinds.insert(r.kind);
  }
  return fmt::format(
      "# Study configuration of the pbdvr workflow (workflow/README.md lists every key).\n"
      "# Written by `pbdvr workflow init`: {} sessions, {} subjects, conditions {}, kinds {}.\n"
      "pbdvr: {}\n"
      "manifest: manifest.csv\n"
      "results: results\n"
      "# Groups for learn / grasp / fixtures: any manifest columns, plus `study` (everything).\n"
      "group_by: [subject, condition]\n"
      "# Extra options per stage (a --config TOML of the stage, or flags), \"\" for none.\n"
      "learn_flags: \"--cluster.threshold 0.05 --hmm.states 5\"\n"
      "grasp_flags: \"\"\n"
      "fixtures_flags: \"\"\n"
      "# Parameter sweep of `learn` on the study group: one folder per combination and a\n"
      "# comparison table. Keys are learn options; {{}} switches the sweep off.\n"
      "sweep:\n"
      "  hmm.states: [5, 10]\n"
      "  cluster.threshold: [0.03, 0.05]\n"
      "figures: true\n"
      "# Per-rule threads, memory (MB) and time (min) for cluster runs (profiles/slurm).\n"
      "resources:\n"
      "  default: {{threads: 1, mem_mb: 400, runtime: 10}}\n"
      "  learn: {{threads: 2, mem_mb: 800, runtime: 30}}\n",
      rows.size(), subjects.size(), fmt::join(conditions, ", "), fmt::join(kinds, ", "),
      YamlQuote(pbdvr_binary));
}

std::string SelfPath() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("pbdvr") : self.string();
}

void AddInit(CLI::App* group) {
  auto* cmd = group->add_subcommand(
      "init",
      "Set up a study folder for the batch workflow (workflow/Snakefile): manifest.csv, "
      "config.yaml and a Snakefile including the workflow, from a folder of sessions (or its "
      "manifest.csv) or a manifest CSV");
  SetExamples(cmd,
              {"pbdvr synth cohort --subjects 3 --sessions-per-subject 3 --seed 1 -o study",
               "pbdvr workflow init study-run --sessions study"},
              "Then: cd study-run && snakemake -j 2 (workflow/README.md).\nManifest: "
              "path,subject,condition,session,kind (paths relative to the manifest; kind "
              "is\nroutes|grasps|fixtures, read from the sessions when absent).");
  struct State {
    std::string dir, sessions, workflow_dir = PBDVR_SOURCE_DIR "/workflow";
    bool overwrite = false;
  };
  auto st = std::make_shared<State>();
  cmd->add_option("DIR", st->dir, "study folder to create")->required();
  cmd->add_option("--sessions", st->sessions, "folder of session files, or a manifest CSV")
      ->required();
  cmd->add_option("--workflow-dir", st->workflow_dir,
                  "the workflow/ folder holding the Snakefile (default: this source tree's)");
  cmd->add_flag("--overwrite", st->overwrite, "replace config.yaml, manifest.csv and Snakefile");
  cmd->callback([st] {
    const fs::path snakefile = fs::absolute(fs::path(st->workflow_dir) / "Snakefile");
    if (!fs::is_regular_file(snakefile))
      Fail("{}: no such file (see --workflow-dir)", snakefile.string());
    const auto rows = CollectSessions(st->sessions);
    CheckUniqueStems(rows);
    const fs::path dir(st->dir);
    for (const char* name : {"config.yaml", "manifest.csv", "Snakefile"}) {
      if (!st->overwrite && fs::exists(dir / name)) {
        Fail("{}: already exists (use --overwrite to replace it)", (dir / name).string());
      }
    }
    fs::create_directories(dir);
    WriteFileAtomic((dir / "manifest.csv").string(), ManifestCsv(rows));
    WriteFileAtomic((dir / "config.yaml").string(), StudyConfig(SelfPath(), rows));
    WriteFileAtomic((dir / "Snakefile").string(),
                    fmt::format("# The pbdvr study workflow; settings in config.yaml.\n"
                                "configfile: \"config.yaml\"\n"
                                "include: \"{}\"\n"
                                "# An included file cannot set the default target: this does.\n"
                                "rule study:\n"
                                "    input:\n"
                                "        rules.all.input,\n",
                                snakefile.string()));
    fmt::print(
        "wrote {}: manifest.csv ({} sessions), config.yaml, Snakefile; run: cd {} && "
        "snakemake -j 2\n",
        dir.string(), rows.size(), dir.string());
  });
}

Json InspectJson(const std::string& path) {
  const session::SessionReader r(path);
  Json j;
  j["session"] = path;
  j["schema_version"] = r.schema_version();
  j["meta"] = r.Meta();
  j["kind"] = DetectKind(r);
  const auto [begin, end] = r.TimeSpan();
  j["duration_s"] = end > begin ? (end - begin) * 1e-9 : 0.0;
  Json devices = Json::array();
  for (const auto& d : r.Devices()) {
    const int64_t n = d.kind == "glove" ? r.CountGloveSamples(d.id) : r.CountTrackerSamples(d.id);
    devices.push_back({{"id", d.id},
                       {"kind", d.kind},
                       {"model", d.model},
                       {"rate_hz", d.rate_hz},
                       {"samples", n}});
  }
  j["devices"] = devices;
  std::map<std::string, int> events;
  for (const auto& e : r.Events()) ++events[e.kind];
  j["events"] = events;
  Json objects = Json::array();
  for (const auto& o : r.Objects()) objects.push_back({{"name", o.name}, {"role", o.role}});
  j["objects"] = objects;
  j["gaps"] = r.Gaps().size();
  return j;
}

void AddInspect(CLI::App* group) {
  auto* cmd = group->add_subcommand(
      "inspect",
      "Validate a session (as `pbdvr validate`) and write its summary (as `pbdvr info`) as "
      "JSON; a session with problems is an error (exit 1, nothing written)");
  SetExamples(cmd,
              {"pbdvr synth ch4-exp1 --seed 1 -o a.db", "pbdvr workflow inspect a.db -o a.json"},
              "JSON: session, schema_version, meta, kind, duration_s, devices (kind, model, "
              "rate_hz,\nsamples), events (count per kind), objects, gaps, valid (true).");
  struct State : StageFlags<session::ValidateOptions> {
    std::string path, out;
  };
  auto st = std::make_shared<State>();
  cmd->add_option("SESSION", st->path, "session file")->required();
  cmd->add_option("-o,--output", st->out, "JSON file to write")->required();
  st->Bind(cmd, "validate");
  cmd->callback([st] {
    st->Resolve();
    const auto problems = session::ValidateSession(st->path, st->options);
    if (!problems.empty()) {
      Fail("{} problem(s) in {}; first: {} (run `pbdvr validate` for all)", problems.size(),
           st->path, problems.front());
    }
    Json j = InspectJson(st->path);
    j["valid"] = true;
    WriteFileAtomic(st->out, j.dump(2) + "\n");
    fmt::print("wrote {}: {} ok, {:.3f} s, kind {}\n", st->out, st->path,
               j["duration_s"].get<double>(), j["kind"].get<std::string>());
  });
}

}  // namespace

void AddCommands_workflow(CLI::App& app, Context& ctx) {
  CLI::App* group =
      GetOrAddGroup(app, "workflow",
                    "Batch reprocessing of a study with Snakemake (workflow/README.md): set up a "
                    "study folder, inspect sessions, study tables, sweep comparisons");
  SetExamples(group,
              {"pbdvr synth cohort --subjects 3 --sessions-per-subject 3 --seed 1 -o study",
               "pbdvr workflow init study-run --sessions study",
               "pbdvr workflow inspect study/sessions/s01_1_routes.db -o s01_1.json"},
              "Then: cd study-run && snakemake -j 2 (workflow/README.md).");
  AddInit(group);
  AddInspect(group);
  (void)ctx;
}

}  // namespace pbdvr::cli

// A `pbdvr learn` output folder in the viewer (thesis figure 4.13): each cluster's NURBS with its
// control points, the linkage, and the demonstrations coloured by cluster with the selected ones
// solid and the rejected dashed: those of the demonstrations CSV given beside the folder, else
// those of the inputs the folder names (inputs.txt, written by `pbdvr learn`).

#include <filesystem>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"
#include "pbdvr/viewer/document_builder.h"

namespace pbdvr::viewer {
namespace {
namespace fs = std::filesystem;

struct DemoLabel {
  int cluster = -1;
  bool selected = false;
  std::string loglik;
};

// demo name -> cluster and selection, from clusters.csv and selection.csv.
std::map<std::string, DemoLabel> ReadLabels(const fs::path& dir) {
  std::map<std::string, DemoLabel> labels;
  const CsvTable clusters = ReadCsv((dir / "clusters.csv").string());
  const int demo = clusters.RequireColumn("demo"), cluster = clusters.RequireColumn("cluster");
  for (size_t r = 0; r < clusters.num_rows(); ++r) {
    labels[clusters.Text(r, demo)].cluster = static_cast<int>(clusters.Integer(r, cluster));
  }
  const fs::path sel_path = dir / "selection.csv";
  if (!fs::exists(sel_path)) return labels;
  const CsvTable sel = ReadCsv(sel_path.string());
  const int sd = sel.RequireColumn("demo"), ss = sel.RequireColumn("selected");
  const int sl = sel.Column("loglik");
  for (size_t r = 0; r < sel.num_rows(); ++r) {
    auto& l = labels[sel.Text(r, sd)];
    l.selected = sel.Integer(r, ss) != 0;
    if (sl >= 0) l.loglik = sel.Text(r, sl);
  }
  return labels;
}

Json ReadLinkage(const fs::path& dir) {
  Json rows = Json::array();
  const fs::path p = dir / "linkage.csv";
  if (!fs::exists(p)) return rows;
  const CsvTable t = ReadCsv(p.string());
  const int l = t.RequireColumn("left"), r = t.RequireColumn("right");
  const int d = t.RequireColumn("distance"), s = t.RequireColumn("size");
  for (size_t i = 0; i < t.num_rows(); ++i) {
    rows.push_back({t.Integer(i, l), t.Integer(i, r), t.Number(i, d), t.Integer(i, s)});
  }
  return rows;
}

void AddClusterCurves(DocumentBuilder& b, const fs::path& dir, const Json& summary,
                      const std::string& prefix) {
  const std::string source = (dir / "summary.json").string();
  for (const auto& c : JsonRequire(summary, "clusters", source)) {
    if (!c.contains("trajectory")) continue;
    const int k = c.at("cluster").get<int>();
    const fs::path tp = dir / c.at("trajectory").get<std::string>();
    const Json t = ReadJsonFile(tp.string());
    Json& curve =
        AddCurveEntry(b, fmt::format("{}/cluster{}", prefix, k), fmt::format("cluster {} NURBS", k),
                      JsonRequire(t, "curve", tp.string()), tp.string(), PaletteColor(k));
    curve["info"]["cluster"] = k;
    for (const char* key : {"members", "selected", "fit_max_error_m", "duration_s", "message"}) {
      if (c.contains(key)) curve["info"][key] = c[key];
    }
    b.AddLegend(fmt::format("cluster {}", k), PaletteColor(k));
  }
}

// The demonstration's name as learn wrote it: its id, or "file-stem:id" when ids repeat.
const DemoLabel* FindLabel(const std::map<std::string, DemoLabel>& labels,
                           const session::Demonstration& d) {
  for (const std::string& name :
       {std::to_string(d.index),
        fmt::format("{}:{}", fs::path(d.source).stem().string(), d.index)}) {
    if (const auto it = labels.find(name); it != labels.end()) return &it->second;
  }
  return nullptr;
}

// The demonstrations of each input: read from a CSV, or loaded as `pbdvr learn` loads its
// inputs (sessions or CSVs).
using DemoInputs = std::vector<std::pair<std::string, std::vector<session::Demonstration>>>;

void AddLabelledDemos(DocumentBuilder& b, const std::map<std::string, DemoLabel>& labels,
                      const DemoInputs& inputs) {
  b.AddLayer("demos", "Demonstrations");
  int matched = 0, total = 0;
  for (const auto& [path, demos] : inputs) {
    for (const auto& d : demos) {
      ++total;
      const DemoLabel* l = FindLabel(labels, d);
      matched += l != nullptr;
      Json info = {{"demo", d.index}, {"source", path}, {"samples", d.position_m.size()}};
      if (l) {
        info["cluster"] = l->cluster;
        info["selected"] = l->selected;
        if (!l->loglik.empty()) info["loglik"] = l->loglik;
      }
      b.AddPolyline(
          {{"id", fmt::format("demo/{}", d.index)},
           {"layer", "demos"},
           {"label", fmt::format("demo {}{}", d.index, l && !l->selected ? " (rejected)" : "")},
           {"points_m", b.Numbers(DemoPoints(d))},
           {"color", l ? PaletteColor(static_cast<size_t>(l->cluster)) : "#7f7f7f"},
           {"width_px", l && l->selected ? 3 : 1},
           {"dashed", !(l && l->selected)},
           {"info", std::move(info)}});
    }
  }
  b.AddLegend("selected demonstration (solid)", "#444444");
  b.AddLegend("rejected demonstration (dashed)", "#aaaaaa");
  b.AddSummary(fmt::format("{} of {} demonstrations found in the learn output", matched, total));
}

// The inputs a learn folder names in inputs.txt (relative to the folder; `pbdvr learn` writes
// it), read with the [input] options (units, columns) of its config.toml; a listed input that
// is gone or unreadable is left out and said in the summary.
DemoInputs ListedInputs(DocumentBuilder& b, const fs::path& dir) {
  DemoInputs out;
  const fs::path list = dir / "inputs.txt";
  if (!fs::is_regular_file(list)) return out;
  session::DemoCsvOptions csv;
  {
    OptionRegistry registry;
    csv.input.Describe(registry, "input");
    if (fs::is_regular_file(dir / "config.toml"))
      registry.ApplyTomlFile((dir / "config.toml").string());
  }
  std::istringstream lines(ReadFile(list.string()));
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#') continue;
    const fs::path p = fs::path(line).is_absolute() ? fs::path(line) : dir / line;
    if (!fs::is_regular_file(p)) {
      b.AddSummary(fmt::format("{} names {}, which is missing: its demonstrations are not drawn",
                               list.string(), p.lexically_normal().string()));
      continue;
    }
    const std::string path = p.lexically_normal().string();
    try {
      out.emplace_back(path, session::LoadDemonstrations({path}, csv));
    } catch (const Error& e) {
      b.AddSummary(fmt::format("{}: not drawn: {}", path, e.what()));
    }
  }
  return out;
}

}  // namespace

void AddLearnFolder(DocumentBuilder& b, const std::string& dir_text,
                    const std::vector<std::string>& demo_csvs) {
  const fs::path dir(dir_text);
  const Json summary = ReadJsonFile((dir / "summary.json").string());
  const std::string prefix = "learn/" + dir.filename().string();
  AddClusterCurves(b, dir, summary, prefix);
  const auto labels = ReadLabels(dir);
  // The demonstrations: the CSVs given beside the folder, else the inputs the folder names.
  DemoInputs demos;
  for (const auto& csv : demo_csvs) demos.emplace_back(csv, session::ReadDemonstrationsCsv(csv));
  if (demos.empty()) demos = ListedInputs(b, dir);
  if (!demos.empty()) AddLabelledDemos(b, labels, demos);
  Json clusters = Json::array();
  for (const auto& c : summary["clusters"]) {
    clusters.push_back({{"cluster", c.value("cluster", -1)},
                        {"members", c.value("members", Json::array())},
                        {"selected", c.value("selected", Json::array())}});
  }
  b.AddLearn({{"source", dir_text}, {"clusters", clusters}, {"linkage", ReadLinkage(dir)}});
  b.AddSummary(fmt::format("{}: {}", dir_text, summary.value("summary", std::string())));
}

}  // namespace pbdvr::viewer

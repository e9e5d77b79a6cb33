#include "pbdvr/report/thesis_report.h"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/parallel.h"
#include "pbdvr/core/progress.h"
#include "pbdvr/version.h"
#include "pbdvr/viewer/scene_document.h"
#include "pbdvr/viewer/server.h"

namespace pbdvr::report {
namespace fs = std::filesystem;

const std::vector<Item>& ExpectedItems() {
  // Built field by field: an aggregate with only id and title set warns
  // (-Wmissing-field-initializers).
  const auto expected = [](std::string id, std::string title) {
    Item item;
    item.id = std::move(id);
    item.title = std::move(title);
    return item;
  };
  static const std::vector<Item> items = {
      expected("table 3.1", "High level tasks decomposition"),
      expected("figure 3.6", "Trajectory specification for a mobile manipulation task"),
      expected("figure 3.8", "Simulation environment for a mobile manipulation task"),
      expected("figure 4.4", "Least-squares NURBS with sampled points, experiment 1"),
      expected("figure 4.5", "Task simulation for experiment 1"),
      expected("figure 4.7", "NURBS and sampled points, experiment 2, sparse data (least squares)"),
      expected("figure 4.8",
               "NURBS and sampled points, experiment 2, dense data (LSQ and global approx.)"),
      expected("figure 4.9", "Simulation environment for experiment 2 (global approximation)"),
      expected("figure 4.11", "NURBS modification with the graphical editor (experiment 3)"),
      expected("table 4.1", "Results of trajectory clustering for experiment 4"),
      expected("figure 4.12", "Iteration convergence graph for experiment 4"),
      expected("figure 4.13", "NURBS curves and sampled points for experiment 4"),
      expected("figure 4.14", "Simulation environment for experiment 4"),
      expected("figure 4.15", "NURBS and sampled points for experiment 5"),
      expected("figure 5.3", "Mean variance of the joint angles for two experienced users"),
      expected("table 5.2", "Results of grasp classification"),
      expected("table 5.3", "Confusion matrix for grasp classification"),
      expected("figure 5.10", "Pregrasp simulation for experiment 1"),
      expected("figure 5.12", "Pregrasp simulation for experiment 2"),
      expected("table 6.1", "Summary of subject characteristics for the experiments"),
      expected("table 6.2", "Experiment 1: completion times"),
      expected("table 6.3", "Experiment 2: completion times"),
      expected("table 6.4", "Experiment 1: error rates"),
      expected("table 6.5", "Experiment 2: error rates"),
      expected("figure 6.4", "Completion time for experiment 1, tasks with I_D <= 6.81"),
      expected("figure 6.5", "Relative improvement in mean time, experiment 1, I_D = 5.81"),
      expected("figure 6.6", "Feedback type with the best mean completion time per subject"),
      expected("figure 6.7", "Mean completion times of experiments 1 and 2"),
      expected("table 6.6", "Experiment 3: mean completion times"),
      expected("table 6.7", "Experiment 3: error rates"),
      expected("figure 6.8", "Mean completion time for experiment 3"),
      expected("figure 6.9", "Users' marks for experiments 1 and 2"),
      expected("table 6.8", "Linear regression analysis for the mean completion time"),
      expected("table 6.9", "Linear regression analysis for the total completion time"),
  };
  return items;
}

ThesisReport::ThesisReport(const AtomicDir& dir, ReportOptions options)
    : dir_(dir), options_(std::move(options)) {
  if (options_.scripts_dir.empty())
    options_.scripts_dir = std::string(PBDVR_SOURCE_DIR) + "/scripts";
}

std::string ThesisReport::Path(const std::string& relative) const { return dir_.Path(relative); }

std::string ThesisReport::WriteTable(const std::string& stem, const Table& table) {
  WriteFileAtomic(Path(stem + ".csv"), table.ToCsv());
  WriteFileAtomic(Path(stem + ".md"), table.ToMarkdown());
  WriteFileAtomic(Path(stem + ".tex"), table.ToLatex());
  return stem + ".md";
}

bool ThesisReport::DrawFigure(const std::string& script, const std::vector<std::string>& args) {
  std::string cmd = options_.python + " '" + options_.scripts_dir + "/" + script + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += " 2>&1";
  std::string output;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[512];
    while (fgets(buf, sizeof buf, p)) output += buf;
    const int rc = ::pclose(p);
    if (rc == 0) return true;
  }
  const std::string why = fmt::format("{} failed: {}", script, output.substr(0, 300));
  figure_failures_.push_back(why);
  Warn("figure not drawn: " + why);
  return false;
}

namespace {

// `name` if it is a path to an executable, else its first executable match on PATH; "" if none.
std::string FindExecutable(const std::string& name) {
  auto runnable = [](const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
  };
  if (name.find('/') != std::string::npos) return runnable(name) ? name : "";
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (!dir.empty() && runnable(fs::path(dir) / name)) return (fs::path(dir) / name).string();
  }
  return "";
}

// Runs `cmd` (stderr joined to stdout); returns the exit status and sets *output.
int Run(const std::string& cmd, std::string* output) {
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[512];
  while (fgets(buf, sizeof buf, p)) *output += buf;
  return ::pclose(p);
}

std::string OneLine(std::string text, size_t max_chars) {
  for (char& c : text) c = c == '\n' || c == '|' ? ' ' : c;
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text.size() > max_chars ? "..." + text.substr(text.size() - max_chars) : text;
}

size_t Count(const Json& doc, const char* key) {
  return doc.contains(key) && doc[key].is_array() ? doc[key].size() : 0;
}

}  // namespace

std::string ThesisReport::DrawViewerFigure(ViewerFigure f) {
  const std::string png = f.stem + ".png";
  auto done = [&](bool drawn, std::string note) {
    f.drawn = drawn;
    f.note = std::move(note);
    if (!drawn && !options_.quick && options_.viewer_figures != "off")
      Warn(fmt::format("viewer figure {} not drawn: {}", png, f.note));
    std::string md = drawn
                         ? fmt::format("![{} (viewer)]({})\n\n*{} (`pbdvr view`; {}).*\n\n",
                                       f.thesis, fs::path(png).filename().string(), f.title, f.note)
                         : fmt::format("*Viewer figure ({}) not drawn: {}.*\n\n", f.thesis, f.note);
    f.adjust = nullptr;  // holds references into the chapter's scope
    viewer_figures_.push_back(std::move(f));
    return md;
  };
  if (options_.viewer_figures == "off") return done(false, "--viewer-figures off");
  viewer::Bundle bundle;
  try {
    bundle = viewer::ReadBundle(options_.viewer_bundle_dir.empty() ? viewer::FindBundleDir()
                                                                   : options_.viewer_bundle_dir);
  } catch (const std::exception& e) {
    return done(false, OneLine(e.what(), 300));
  }
  Json doc;
  try {
    viewer::ViewOptions view;
    view.scene_path = f.scene_path;
    doc = viewer::BuildSceneDocument(view, f.inputs);
    // The inputs sit in scratch folders: the page's summary names them by file name only.
    std::string summary = doc.value("summary", "");
    for (const auto& in : f.inputs) {
      const std::string folder = fs::path(in).parent_path().string() + "/";
      for (size_t at; (at = summary.find(folder)) != std::string::npos;)
        summary.erase(at, folder.size());
    }
    doc["summary"] = summary;
    if (f.adjust) f.adjust(doc);
  } catch (const std::exception& e) {
    return done(false, "the scene document failed: " + OneLine(e.what(), 300));
  }
  const std::string contents = fmt::format("{} nodes, {} curves, {} polylines", Count(doc, "nodes"),
                                           Count(doc, "curves"), Count(doc, "polylines"));
  if (options_.quick && options_.viewer_figures != "on") {
    return done(false, "quick mode: the page was built (" + contents + "), no screenshot taken");
  }
  const std::string node = FindExecutable(options_.node);
  if (node.empty()) {
    return done(false, fmt::format("{} (Node.js) not found: scripts/install-deps.sh installs it",
                                   options_.node));
  }
  const fs::path script = fs::path(options_.scripts_dir) / "viewer-screenshots.mjs";
  if (!fs::is_regular_file(script)) return done(false, script.string() + " not found");
  const fs::path playwright = fs::path(options_.scripts_dir).parent_path() / "apps" / "viewer" /
                              "node_modules" / "playwright-core" / "package.json";
  if (!fs::is_regular_file(playwright)) {
    return done(false,
                "playwright-core is not installed in apps/viewer/node_modules (`npm ci --prefix "
                "apps/viewer`, or build the pbdvr_viewer_web target)");
  }
  const char* chromium_env = std::getenv("PBDVR_CHROMIUM");
  const std::string chromium =
      chromium_env && *chromium_env ? chromium_env : std::string("/usr/bin/chromium");
  if (FindExecutable(chromium).empty()) {
    return done(false, chromium + " not found: scripts/install-deps.sh installs Debian's chromium");
  }
  // The page goes to a temporary file: the report keeps the picture, not the 1 MB page.
  static std::atomic<int> counter{0};
  const fs::path html = fs::temp_directory_path() /
                        fmt::format("pbdvr-report-view-{}-{}.html", ::getpid(), counter++);
  std::string output;
  int rc = -1;
  try {
    WriteFileAtomic(html.string(), viewer::InlinePage(bundle.index_html, bundle.viewer_js, doc));
    std::string cmd = fmt::format("'{}' '{}' --size {}", node, script.string(),
                                  options_.quick ? std::string("640x400") : options_.viewer_size);
    if (f.time_s >= 0) cmd += fmt::format(" --time {:.3f}", f.time_s);
    if (!f.hide.empty()) cmd += " --hide '" + fmt::format("{}", fmt::join(f.hide, ",")) + "'";
    cmd += fmt::format(" '{}' '{}'", html.string(), Path(png));
    rc = Run(cmd, &output);
  } catch (const std::exception& e) {
    output = e.what();
  }
  std::error_code ec;
  fs::remove(html, ec);
  if (rc != 0 || !fs::is_regular_file(Path(png))) {
    return done(false, "viewer-screenshots.mjs failed: " + OneLine(output, 300));
  }
  return done(true, contents + (f.time_s >= 0 ? fmt::format(", at t = {:.2f} s", f.time_s) : ""));
}

void ThesisReport::WritePage(const std::string& relative, const std::string& markdown) {
  WriteFileAtomic(Path(relative), markdown);
}

void ThesisReport::Record(Item item) {
  for (auto& i : items_) {
    if (i.id == item.id) {
      i = std::move(item);
      return;
    }
  }
  items_.push_back(std::move(item));
}

void ThesisReport::Absorb(const ThesisReport& part) {
  for (const auto& item : part.items_) Record(item);
  figure_failures_.insert(figure_failures_.end(), part.figure_failures_.begin(),
                          part.figure_failures_.end());
  viewer_figures_.insert(viewer_figures_.end(), part.viewer_figures_.begin(),
                         part.viewer_figures_.end());
}

std::string ThesisReport::IndexMarkdown() const {
  std::string out = fmt::format(
      "# Robot Programming by Demonstration in Virtual Reality: regenerated results\n\n"
      "Regenerated by `pbdvr report thesis` (pbdvr {}, seed {}{}) from J. Aleotti's 2006 PhD "
      "thesis. The thesis's raw recordings are not available: every number marked "
      "*synthetic* comes from pbdvr's documented generative models (`pbdvr synth`, "
      "datasets/README.md) with a fixed seed, and sits beside the thesis's own published "
      "number. Numbers marked *thesis data* are computed from values published in the "
      "thesis.\n\n",
      kVersion, options_.random_seed, options_.quick ? ", quick mode: reduced repetitions" : "");
  out += "| item | thesis caption | status | data | note |\n| --- | --- | --- | --- | --- |\n";
  int done = 0;
  for (const auto& expected : ExpectedItems()) {
    const Item* have = nullptr;
    for (const auto& i : items_) {
      if (i.id == expected.id) have = &i;
    }
    if (have && have->regenerated) {
      ++done;
      out += fmt::format("| [{}]({}) | {} | regenerated | {} | {} |\n", expected.id, have->link,
                         expected.title, have->source, have->note);
    } else {
      out += fmt::format("| {} | {} | not yet | | {} |\n", expected.id, expected.title,
                         have ? have->note : "");
    }
  }
  std::string extra;
  for (const auto& i : items_) {
    bool expected = false;
    for (const auto& e : ExpectedItems()) expected |= e.id == i.id;
    if (!expected) {
      extra +=
          fmt::format("| [{}]({}) | {} | {} | {} |\n", i.id, i.link, i.title, i.source, i.note);
    }
  }
  out += fmt::format("\n{} of {} thesis items regenerated.\n", done, ExpectedItems().size());
  if (!extra.empty()) {
    out +=
        "\n## Further results (not in the thesis)\n\n| item | title | data | note |\n"
        "| --- | --- | --- | --- |\n" +
        extra;
  }
  if (!viewer_figures_.empty()) {
    int drawn = 0;
    for (const auto& f : viewer_figures_) drawn += f.drawn ? 1 : 0;
    out += fmt::format(
        "\n## Viewer figures\n\n"
        "The same experiments in pbdvr's 3D viewer (`pbdvr view`, issue 13): the scene "
        "document built from the pipeline's modules, exported as a page and photographed in "
        "headless chromium (scripts/viewer-screenshots.mjs), beside the matplotlib figure of "
        "the same data. {} of {} drawn.\n\n"
        "| thesis | viewer figure | matplotlib figure | note |\n| --- | --- | --- | --- |\n",
        drawn, viewer_figures_.size());
    for (const auto& f : viewer_figures_) {
      const std::string png = f.stem + ".png";
      out += fmt::format("| {} | {} | {} | {} |\n", f.thesis,
                         f.drawn ? fmt::format("[{}]({})", f.title, png) : f.title + " (not drawn)",
                         f.beside.empty() ? Empty() : fmt::format("[{}]({})", f.beside, f.beside),
                         f.note);
    }
  }
  if (!figure_failures_.empty()) {
    out += "\n## Figures not drawn\n\n";
    for (const auto& f : figure_failures_) out += "- " + f + "\n";
  }
  return out;
}

std::string BuildThesisReport(const std::string& out_dir, const ReportOptions& options) {
  AtomicDir dir(out_dir);
  ThesisReport report(dir, options);
  const auto& chapters = Chapters();
  {
    // On a terminal: chapters done of all, elapsed time, and the chapters being built.
    Progress progress("report", chapters.size());
    std::mutex progress_mutex;
    std::set<size_t> running;
    size_t done = 0;
    auto update = [&] {
      std::string names;
      for (size_t c : running) {
        const std::string& n = chapters[c].name;
        names += (names.empty() ? "building " : ", ") + n.substr(0, n.find(':'));
      }
      progress.Set(done, names);
    };
    std::vector<ThesisReport> parts(chapters.size(), ThesisReport(dir, options));
    ParallelFor(chapters.size(), [&](size_t c) {
      {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        running.insert(c);
        update();
      }
      chapters[c].build(parts[c]);
      const std::lock_guard<std::mutex> lock(progress_mutex);
      running.erase(c);
      ++done;
      update();
    });
    for (const auto& part : parts) report.Absorb(part);
  }
  WriteFileAtomic(dir.Path("README.md"), report.IndexMarkdown());
  dir.Commit();
  int done = 0;
  for (const auto& i : report.items()) done += i.regenerated ? 1 : 0;
  return fmt::format("wrote {}: {} chapters, {} items regenerated", out_dir, chapters.size(), done);
}

}  // namespace pbdvr::report

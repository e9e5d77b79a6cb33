#pragma once
// The regenerated thesis report (`pbdvr report thesis -o reports/thesis`). Every table and
// figure of the thesis that has data is listed in the index with its status; each chapter
// contributes what it can regenerate through a ChapterFn registered in chapters.cc.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pbdvr/core/json.h"
#include "pbdvr/report/table.h"

namespace pbdvr {
class AtomicDir;
}

namespace pbdvr::report {

struct ReportOptions {
  uint64_t random_seed = 1;  // seed of every synthetic experiment in the report
  bool quick = false;        // smaller repetition counts (for tests); the report says so
  // Interpreter for the figure scripts: Debian's (which has python3-matplotlib), not whatever
  // python3 comes first on PATH (a pyenv build without matplotlib, say).
  std::string python = "/usr/bin/python3";
  std::string scripts_dir;  // folder of the figure scripts (default: the source tree's)
  // The viewer's screenshots (scripts/viewer-screenshots.mjs: node, Debian's chromium and
  // playwright-core from apps/viewer/node_modules). "auto": taken in the full report; quick
  // mode builds the viewer pages but takes no screenshot (chromium is slow). "on": taken in
  // quick mode too, smaller. "off": none.
  std::string viewer_figures = "auto";
  std::string node = "node";             // Node.js, looked up on PATH unless a path
  std::string viewer_bundle_dir;         // the viewer page (default: viewer::FindBundleDir())
  std::string viewer_size = "1200x760";  // full report; quick mode: 640x400
};

// A screenshot of the viewer (`pbdvr view`, issue 13) beside a matplotlib figure: the scene
// document of `inputs` exported as a page (viewer::BuildSceneDocument, viewer::InlinePage) and
// photographed in headless chromium at `time_s`.
struct ViewerFigure {
  std::string stem;    // relative path without ".png": "ch3/viewer_exp2_session"
  std::string thesis;  // thesis figures it stands for: "figures 2.2-2.6"
  std::string title;
  std::string beside;  // relative path of the matplotlib figure it goes with ("" if none)
  std::vector<std::string> inputs;  // paths as `pbdvr view` takes them
  std::string scene_path;           // --scene (simulation folders)
  double time_s = -1;               // the time slider (< 0: the page's start)
  std::vector<std::string> hide;    // layers unticked
  // Edits the document before export (colours, labels); may be empty.
  std::function<void(Json&)> adjust;
  // Filled in by DrawViewerFigure:
  bool drawn = false;
  std::string note;  // what the figure shows, or why it was skipped
};

// An item of the thesis (a table or a figure) and what the report has for it.
struct Item {
  std::string id;     // "table 4.1", "figure 4.12"
  std::string title;  // thesis caption, short
  bool regenerated = false;
  std::string link;    // relative path of the page or file in the report
  std::string source;  // "synthetic (pbdvr synth ch4-exp4, seed 1)" or "thesis published means"
  std::string note;
};

class ThesisReport {
 public:
  ThesisReport(const AtomicDir& dir, ReportOptions options);

  const ReportOptions& options() const { return options_; }
  // Absolute path of `relative` inside the report being built (parents created).
  std::string Path(const std::string& relative) const;

  // Writes TABLE as <stem>.csv, <stem>.md and <stem>.tex; returns the .md relative path.
  std::string WriteTable(const std::string& stem, const Table& table);
  // Runs scripts/<script> with `args` (paths relative to the report are resolved by the
  // caller through Path()). Returns false (and records why) when python3/matplotlib are missing.
  bool DrawFigure(const std::string& script, const std::vector<std::string>& args);
  // Exports the viewer page of `figure` and screenshots it to <stem>.png. Never throws for a
  // missing tool or a page that fails: returns false and keeps the reason, which the index
  // lists under "Viewer figures" (one note per figure). Returns the markdown to put in a
  // chapter page (the image, or the reason in one line).
  std::string DrawViewerFigure(ViewerFigure figure);
  const std::vector<ViewerFigure>& viewer_figures() const { return viewer_figures_; }
  // Writes a chapter page (Markdown) at <relative>.
  void WritePage(const std::string& relative, const std::string& markdown);

  // Marks an item of the thesis as regenerated (or attempted) with a link to its page/file.
  void Record(Item item);
  const std::vector<Item>& items() const { return items_; }
  // Takes over the items and figure failures of `part` (a chapter built on its own), as if
  // they had been recorded here, in their order.
  void Absorb(const ThesisReport& part);
  // The index: every expected item, regenerated ones linked, the others "not yet".
  std::string IndexMarkdown() const;

 private:
  const AtomicDir& dir_;
  ReportOptions options_;
  std::vector<Item> items_;
  std::vector<std::string> figure_failures_;
  std::vector<ViewerFigure> viewer_figures_;
};

// The thesis items that have data (the report's checklist), in thesis order.
const std::vector<Item>& ExpectedItems();

struct Chapter {
  std::string name;  // "Chapter 4: trajectory learning"
  std::function<void(ThesisReport&)> build;
};
// The chapters that contribute (chapters.cc).
const std::vector<Chapter>& Chapters();

// Builds the whole report into `out_dir` (atomically replaced). Returns a one-line summary.
// The chapters are built side by side on the cores `--threads` allows, each into its own
// ThesisReport (chapters write distinct files), then absorbed in chapter order: the report
// does not depend on the thread count.
std::string BuildThesisReport(const std::string& out_dir, const ReportOptions& options);

}  // namespace pbdvr::report

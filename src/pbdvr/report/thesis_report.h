#pragma once
// The regenerated thesis report (`pbdvr report thesis -o reports/thesis`). Every table and
// figure of the thesis that has data is listed in the index with its status; each chapter
// contributes what it can regenerate through a ChapterFn registered in chapters.cc.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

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

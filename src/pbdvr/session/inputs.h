#pragma once
// What a command that reads sessions or demonstrations files is given on its command line,
// expanded into the ordered list of files it reads:
// - a file: itself (a session .db or a CSV; a manifest CSV is expanded, see below);
// - a folder: its *.db and *.csv files sorted by name (byte order), also in sub-folders with
//   `recursive` (sorted by relative path); hidden files (".name") are skipped;
// - a glob pattern that names no file ('sessions/*.db', quoted so the shell left it): the
//   matching files, sorted;
// - a manifest: a CSV whose first column is `path`, one input per row (paths relative to the
//   manifest's folder; a row may name a folder), every other column (subject, condition, ...)
//   a label carried into the outputs of that input, so that results can be grouped.
// Order is kept as given; the same file given twice is an error (its demonstrations would be
// counted twice).

#include <string>
#include <utility>
#include <vector>

namespace pbdvr::session {

// Manifest columns of one input, in manifest order: ("subject", "s01"), ("condition", "vr").
using Labels = std::vector<std::pair<std::string, std::string>>;

struct Input {
  std::string path;  // as given or joined with the manifest's folder
  Labels labels;     // empty unless the input came from a manifest
};

struct InputList {
  std::vector<Input> inputs;
  std::vector<std::string> label_names;  // union of the manifests' label columns, first seen first

  // The input's value of `name` ("" when its manifest lacked the column).
  static std::string Label(const Labels& labels, const std::string& name);
  // Every label of `labels` over label_names, in that order (for table columns).
  std::vector<std::string> Row(const Labels& labels) const;
};

struct ExpandOptions {
  bool recursive = false;  // also the files in sub-folders of a folder
  // File name endings a folder contributes.
  std::vector<std::string> extensions = {".db", ".csv"};
};

// Expands paths, folders, glob patterns and manifests (see the top of this file). Throws
// pbdvr::Error for a missing path, a pattern or folder that yields no file, a malformed
// manifest (naming its line), a manifest inside a folder or manifest, or a file given twice.
InputList ExpandInputs(const std::vector<std::string>& args, const ExpandOptions& options = {});

// A CSV whose header's first column is `path`.
bool IsManifestCsv(const std::string& path);

}  // namespace pbdvr::session

#include "pbdvr/session/inputs.h"

#include <glob.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"

namespace pbdvr::session {
namespace fs = std::filesystem;
namespace {

bool HasExtension(const fs::path& p, const std::vector<std::string>& extensions) {
  const std::string ext = p.extension().string();
  return std::find(extensions.begin(), extensions.end(), ext) != extensions.end();
}

bool Hidden(const fs::path& relative) {
  for (const auto& part : relative) {
    const std::string s = part.string();
    if (!s.empty() && s[0] == '.' && s != "." && s != "..") return true;
  }
  return false;
}

// The folder's data files, sorted by relative path (byte order: the same on every machine).
std::vector<std::string> ListFolder(const std::string& dir, const ExpandOptions& o) {
  std::vector<std::string> relative;
  std::error_code ec;
  auto take = [&](const fs::directory_entry& e) {
    const fs::path rel = fs::relative(e.path(), dir, ec);
    if (Hidden(rel) || !HasExtension(e.path(), o.extensions)) return;
    // Folders named x.csv are not files; FIFOs and devices are refused when opened.
    if (e.is_directory(ec)) return;
    relative.push_back(rel.generic_string());
  };
  if (o.recursive) {
    for (auto it = fs::recursive_directory_iterator(dir, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (it->is_directory(ec) && Hidden(fs::relative(it->path(), dir, ec))) {
        it.disable_recursion_pending();
        continue;
      }
      take(*it);
    }
  } else {
    for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator();
         it.increment(ec)) {
      take(*it);
    }
  }
  if (ec) Fail("{}: cannot list the folder: {}", dir, ec.message());
  std::sort(relative.begin(), relative.end());
  std::vector<std::string> out;
  for (const auto& r : relative) out.push_back((fs::path(dir) / r).string());
  return out;
}

bool IsPattern(const std::string& s) { return s.find_first_of("*?[") != std::string::npos; }

std::vector<std::string> Glob(const std::string& pattern) {
  glob_t g{};
  const int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
  std::vector<std::string> out;
  if (rc == 0) {
    for (size_t i = 0; i < g.gl_pathc; ++i) out.emplace_back(g.gl_pathv[i]);
  }
  ::globfree(&g);
  std::sort(out.begin(), out.end());
  return out;
}

// The first line of a CSV that is not blank or a comment (the header), without reading on.
std::string FirstLine(const std::string& path) {
  RequireRegularFile(path, "a CSV file");
  std::ifstream in(path, std::ios::binary);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    const size_t b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos || line[b] == '#') continue;
    return line.substr(b);
  }
  return {};
}

class Expander {
 public:
  explicit Expander(const ExpandOptions& o) : options_(o) {}

  void Arg(const std::string& arg) {
    std::error_code ec;
    if (!fs::exists(arg, ec) && IsPattern(arg)) {
      const auto matches = Glob(arg);
      if (matches.empty()) Fail("{}: no file matches the pattern", arg);
      for (const auto& m : matches) Path(m, {}, "");
      return;
    }
    Path(arg, {}, "");
  }

  InputList Take() { return std::move(list_); }

 private:
  // `labels` and `via` are set for a manifest's rows: via names the manifest for messages.
  void Path(const std::string& path, const Labels& labels, const std::string& via) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
      const auto files = ListFolder(path, options_);
      if (files.empty()) {
        Fail("{} is a folder without {} files{}", path, fmt::join(options_.extensions, " or "),
             options_.recursive ? "" : " (sub-folders are read with --recursive)");
      }
      for (const auto& f : files) {
        if (IsCsv(f) && IsManifestCsv(f)) {
          Fail("{}: a manifest inside the folder {}: give the manifest itself, not its folder", f,
               path);
        }
        Add(f, labels);
      }
      return;
    }
    if (!fs::exists(path, ec)) {
      if (!via.empty()) Fail("{}: names '{}', which does not exist", via, path);
      Fail("{}: no such file or folder", path);
    }
    if (IsCsv(path) && fs::is_regular_file(path, ec) && IsManifestCsv(path)) {
      if (!via.empty()) Fail("{}: names the manifest '{}': manifests do not nest", via, path);
      Manifest(path);
      return;
    }
    Add(path, labels);
  }

  static bool IsCsv(const std::string& path) { return fs::path(path).extension() == ".csv"; }

  void Manifest(const std::string& path) {
    const CsvTable t = ReadCsv(path);
    if (t.num_rows() == 0) Fail("{}: manifest without rows (header only)", path);
    const fs::path base = fs::path(path).parent_path();
    for (size_t c = 1; c < t.header.size(); ++c) {
      if (std::find(list_.label_names.begin(), list_.label_names.end(), t.header[c]) ==
          list_.label_names.end()) {
        list_.label_names.push_back(t.header[c]);
      }
    }
    for (size_t r = 0; r < t.num_rows(); ++r) {
      const std::string& rel = t.Text(r, 0);
      if (rel.empty()) t.FailAt(r, 0, "empty path");
      Labels labels;
      for (size_t c = 1; c < t.header.size(); ++c) {
        labels.emplace_back(t.header[c], t.Text(r, static_cast<int>(c)));
      }
      const fs::path p = fs::path(rel).is_absolute() ? fs::path(rel) : base / rel;
      Path(p.lexically_normal().string(), labels, fmt::format("{}:{}", path, t.lines.at(r)));
    }
  }

  void Add(const std::string& path, const Labels& labels) {
    std::error_code ec;
    const std::string key = fs::weakly_canonical(path, ec).string();
    if (!seen_.emplace(ec ? path : key, path).second) {
      Fail("{}: given twice (also as {}): its demonstrations would count twice", path,
           seen_[ec ? path : key]);
    }
    list_.inputs.push_back({path, labels});
  }

  ExpandOptions options_;
  InputList list_;
  std::map<std::string, std::string> seen_;  // canonical path -> path as first given
};

}  // namespace

std::string InputList::Label(const Labels& labels, const std::string& name) {
  for (const auto& [k, v] : labels) {
    if (k == name) return v;
  }
  return {};
}

std::vector<std::string> InputList::Row(const Labels& labels) const {
  std::vector<std::string> row;
  for (const auto& n : label_names) row.push_back(Label(labels, n));
  return row;
}

bool IsManifestCsv(const std::string& path) {
  const std::string header = FirstLine(path);
  const std::string first = header.substr(0, header.find(','));
  const size_t e = first.find_last_not_of(" \t\r\"");
  const size_t b = first.find_first_not_of(" \t\"");
  return b != std::string::npos && first.substr(b, e + 1 - b) == "path";
}

InputList ExpandInputs(const std::vector<std::string>& args, const ExpandOptions& options) {
  if (args.empty()) throw Error("no input given");
  Expander e(options);
  for (const auto& a : args) e.Arg(a);
  InputList list = e.Take();
  if (list.inputs.empty()) Fail("no input files in {}", fmt::join(args, ", "));
  return list;
}

}  // namespace pbdvr::session

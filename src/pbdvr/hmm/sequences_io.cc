#include "pbdvr/hmm/sequences_io.h"

#include <cmath>
#include <map>

#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"

namespace pbdvr::hmm {

SequenceSet ParseSequencesCsv(const std::string& text, const std::string& source) {
  const CsvTable table = ParseCsv(text, source);
  const int seq_col = table.RequireColumn("seq");
  SequenceSet set;
  std::vector<int> obs_cols;
  for (int c = 0; c < static_cast<int>(table.header.size()); ++c) {
    if (c == seq_col) continue;
    obs_cols.push_back(c);
    set.columns.push_back(table.header[static_cast<size_t>(c)]);
  }
  if (obs_cols.empty())
    Fail("{}: no observation column besides 'seq' (expected seq,o1,o2,...)", source);
  if (table.num_rows() == 0) Fail("{}: no data rows", source);
  std::map<std::string, size_t> seen;
  std::vector<std::vector<Eigen::RowVectorXd>> rows;
  for (size_t r = 0; r < table.num_rows(); ++r) {
    const std::string& id = table.Text(r, seq_col);
    if (id.empty()) table.FailAt(r, seq_col, "empty sequence label");
    if (set.ids.empty() || set.ids.back() != id) {
      if (auto it = seen.find(id); it != seen.end()) {
        table.FailAt(r, seq_col,
                     fmt::format("rows of sequence '{}' are not contiguous (it began on line {})",
                                 id, set.first_lines[it->second]));
      }
      seen[id] = set.ids.size();
      set.ids.push_back(id);
      set.first_lines.push_back(table.lines[r]);
      rows.emplace_back();
    }
    Eigen::RowVectorXd v(static_cast<Eigen::Index>(obs_cols.size()));
    for (size_t k = 0; k < obs_cols.size(); ++k)
      v(static_cast<Eigen::Index>(k)) = table.Number(r, obs_cols[k]);
    rows.back().push_back(std::move(v));
  }
  for (const auto& seq : rows) {
    Eigen::MatrixXd m(static_cast<Eigen::Index>(seq.size()),
                      static_cast<Eigen::Index>(obs_cols.size()));
    for (size_t t = 0; t < seq.size(); ++t) m.row(static_cast<Eigen::Index>(t)) = seq[t];
    set.sequences.push_back(std::move(m));
  }
  return set;
}

SequenceSet ReadSequencesCsv(const std::string& path) {
  return ParseSequencesCsv(ReadFile(path), path);
}

std::vector<Eigen::MatrixXi> ToSymbols(const SequenceSet& set, const std::string& source) {
  std::vector<Eigen::MatrixXi> out;
  for (size_t k = 0; k < set.sequences.size(); ++k) {
    const auto& s = set.sequences[k];
    Eigen::MatrixXi m(s.rows(), s.cols());
    for (Eigen::Index t = 0; t < s.rows(); ++t) {
      for (Eigen::Index c = 0; c < s.cols(); ++c) {
        const double v = s(t, c);
        if (v < 0.0 || v > 1e7 || std::floor(v) != v) {
          Fail("{}: sequence '{}' step {} column '{}': {} is not a symbol (an integer >= 0)",
               source, set.ids[k], t, set.columns[static_cast<size_t>(c)], v);
        }
        m(t, c) = static_cast<int>(v);
      }
    }
    out.push_back(std::move(m));
  }
  return out;
}

void WriteSequencesCsv(const std::string& path, const SequenceSet& set) {
  AtomicFile file(path);
  CsvWriter csv(file.stream());
  std::vector<std::string> header{"seq"};
  header.insert(header.end(), set.columns.begin(), set.columns.end());
  csv.Row(header);
  for (size_t k = 0; k < set.sequences.size(); ++k) {
    for (Eigen::Index t = 0; t < set.sequences[k].rows(); ++t) {
      csv << set.ids[k];
      for (Eigen::Index c = 0; c < set.sequences[k].cols(); ++c) csv << set.sequences[k](t, c);
      csv.End();
    }
  }
  file.Commit();
}

}  // namespace pbdvr::hmm

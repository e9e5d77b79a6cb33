#pragma once
// Sequences CSV (HMM input, DESIGN.md): header `seq,o1,o2,...`, one row per time step, the rows
// of one sequence contiguous and in time order. `seq` is a label (any text); the observation
// columns are every other column, in file order, and must be finite numbers.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace pbdvr::hmm {

struct SequenceSet {
  std::vector<std::string> ids;            // seq labels, in order of first appearance
  std::vector<Eigen::MatrixXd> sequences;  // T_k x dim
  std::vector<std::string> columns;        // observation column names
  std::vector<long> first_lines;           // 1-based file line of each sequence's first row
  int dim() const { return static_cast<int>(columns.size()); }
};

// Throws pbdvr::Error naming file, line and column: missing `seq` column, no observation
// column, no rows, non-finite numbers, ragged rows, a sequence whose rows are not contiguous.
SequenceSet ReadSequencesCsv(const std::string& path);
SequenceSet ParseSequencesCsv(const std::string& text, const std::string& source);

// The symbols of a set whose observations are all non-negative integers (discrete models);
// throws naming the sequence otherwise.
std::vector<Eigen::MatrixXi> ToSymbols(const SequenceSet& set, const std::string& source);

// Writes `seq,<columns...>` atomically.
void WriteSequencesCsv(const std::string& path, const SequenceSet& set);

}  // namespace pbdvr::hmm

#pragma once
// A results table written as CSV (for scripts), Markdown (for the report) and LaTeX (for a
// paper), from one description so that the three never disagree.

#include <string>
#include <vector>

namespace pbdvr::report {

struct Table {
  std::string caption;
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  std::string note;  // printed under the table (source of numbers, synthetic or thesis)

  void AddRow(std::vector<std::string> row);  // checks the width
  std::string ToCsv() const;
  std::string ToMarkdown() const;
  std::string ToLatex() const;
};

// Number formatting for tables: fixed decimals; "—" for an empty cell (never "nan").
std::string Fixed(double value, int decimals);
std::string Percent(double fraction, int decimals = 1);  // 0.875 -> "87.5%"
std::string Empty();

}  // namespace pbdvr::report

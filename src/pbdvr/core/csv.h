#pragma once
// Plain-text tables in and out. Reading validates as it goes: every error names the file, the
// line and the column, numbers must be finite, and rows must have as many fields as the header.

#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace pbdvr {

struct CsvTable {
  std::string source;                          // file name used in error messages
  std::vector<std::string> header;             // column names, trimmed
  std::vector<std::vector<std::string>> rows;  // fields, unquoted and trimmed
  std::vector<long> lines;                     // 1-based line number of each row in `source`

  size_t num_rows() const { return rows.size(); }
  // Index of column `name`, or -1 when absent.
  int Column(std::string_view name) const;
  // Index of column `name`; throws naming the file and the columns it has when absent.
  int RequireColumn(std::string_view name) const;
  // Throws unless every name is a column.
  void RequireColumns(const std::vector<std::string>& names) const;

  const std::string& Text(size_t row, int col) const;
  // A finite number (NaN, Inf and non-numbers are errors naming file, line and column).
  double Number(size_t row, int col) const;
  int64_t Integer(size_t row, int col) const;
  // Throws "FILE:LINE: field 'COL': MESSAGE" for this row and column.
  [[noreturn]] void FailAt(size_t row, int col, std::string_view message) const;
};

// Reads a CSV file with a header line. Empty lines and lines starting with '#' are skipped.
// Fields may be double-quoted ("a,b" and "" escapes). Throws pbdvr::Error when the file cannot
// be read, is empty, has no header, or has a row whose field count differs from the header's.
CsvTable ReadCsv(const std::string& path);
CsvTable ParseCsv(std::string_view text, std::string source);

// Shortest text that reads back to the same double ("0.1", "1e-07", "3"). Throws on NaN/Inf:
// a NaN must never be printed as a number.
std::string FormatNumber(double value);

// Writes one CSV row: fields are quoted only when they contain a comma, quote or newline.
class CsvWriter {
 public:
  explicit CsvWriter(std::ostream& out) : out_(out) {}
  void Row(const std::vector<std::string>& fields);
  // Begins a row field by field; End() finishes it.
  CsvWriter& operator<<(std::string_view field);
  CsvWriter& operator<<(double value);
  CsvWriter& operator<<(int64_t value);
  CsvWriter& operator<<(int value) { return *this << static_cast<int64_t>(value); }
  CsvWriter& operator<<(size_t value) { return *this << static_cast<int64_t>(value); }
  void End();

 private:
  void Field(std::string_view field);
  std::ostream& out_;
  bool first_ = true;
};

}  // namespace pbdvr

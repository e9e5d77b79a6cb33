#pragma once
// ReadCsv's table without a string per field, for large numeric files (a demonstrations CSV of
// 300,000 rows, where a std::string per field cost ten times the parse itself).

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "pbdvr/core/csv.h"

namespace pbdvr {

// Each field is a view into the file's text (or, for a quoted field, into an unquoted copy the
// view keeps). The same rules and the same errors, in the same order, as ReadCsv / ParseCsv
// (one splitter serves both). Moving it keeps the views valid.
class CsvView {
 public:
  // Source, header and the line of each row; head.rows stays empty (use the view's Text and
  // Number). Column, RequireColumn and FailAt of head apply to the view's rows.
  CsvTable head;

  size_t num_rows() const { return head.lines.size(); }
  std::string_view Text(size_t row, int col) const;
  // CsvTable::Number and Integer of this field (same checks, same messages).
  double Number(size_t row, int col) const;
  int64_t Integer(size_t row, int col) const;
  [[noreturn]] void FailAt(size_t row, int col, std::string_view message) const {
    head.FailAt(row, col, message);
  }

 private:
  friend CsvView ParseCsvView(std::string text, std::string source);
  std::unique_ptr<const std::string> text_;            // what the views point into
  std::unique_ptr<std::deque<std::string>> unquoted_;  // quoted fields, unescaped
  std::vector<std::string_view> fields_;               // row-major, header.size() a row
};

CsvView ReadCsvView(const std::string& path);
CsvView ParseCsvView(std::string text, std::string source);

}  // namespace pbdvr

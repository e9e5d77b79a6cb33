#pragma once
// ReadCsv's table without a string per field, for large numeric files (a demonstrations CSV of
// 300,000 rows, where a std::string per field cost ten times the parse itself): the text is
// checked whole first, then its rows are handed out one at a time as views into the text.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "pbdvr/core/csv.h"

namespace pbdvr {

// ReadCsv's checks of the whole text (header, quotes, NUL bytes, field counts: the same errors
// in the same order); returns the source, header and the line of each row, with no rows (use
// ForEachCsvRow). Its Column, RequireColumn and FailAt apply to the rows.
CsvTable CheckCsv(std::string_view text, std::string source);
// Calls on_row(row, fields) for every data row of a text that CheckCsv accepted, in order; the
// fields are views valid during the call (a quoted field's are an unquoted copy).
void ForEachCsvRow(
    std::string_view text, const std::string& source,
    const std::function<void(size_t row, const std::vector<std::string_view>& fields)>& on_row);
// The header alone (CheckCsv's table with no lines): the columns a caller of
// ForEachCsvRowInParts looks up before the rows are read. Throws CheckCsv's header errors.
CsvTable CsvHeader(std::string_view text, std::string source);
// ForEachCsvRow on `parts` threads (ParallelFor): the data rows are cut at line starts into
// `parts` ranges in file order, and on_row(part, fields) gets each range's rows in order on one
// thread. It is a fast path, not a reader: it gives up, returning false, on anything that is
// not a plain row (a quote or NUL byte anywhere in the text, a row whose field count is not
// head's) and when on_row returns false; the caller then discards what on_row got and reads
// the text with CheckCsv and ForEachCsvRow, which name the first problem in file order.
bool ForEachCsvRowInParts(
    std::string_view text, const CsvTable& head, size_t parts,
    const std::function<bool(size_t part, const std::vector<std::string_view>& fields)>& on_row);
// CsvTable::Number and Integer of a field's text (same checks, messages naming table's line
// of `row` and column `col`).
double CsvNumber(const CsvTable& table, std::string_view field, size_t row, int col);
int64_t CsvInteger(const CsvTable& table, std::string_view field, size_t row, int col);

}  // namespace pbdvr

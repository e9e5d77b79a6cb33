#include "pbdvr/core/csv.h"
#include "pbdvr/core/csv_view.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <deque>
#include <fstream>
#include <sstream>

#include <fmt/compile.h>
#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/parallel.h"

namespace pbdvr {
namespace {

std::string_view Trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

// Splits one logical record starting at `pos` into `fields`; advances pos past its newline.
// Quoted fields may span lines; `line` counts the newlines consumed. Plain fields are views
// into `text`; the fields of a record with a quote are unescaped into `store` (whose elements
// never move) and viewed there.
void SplitRecord(std::string_view text, size_t& pos, long& line, const std::string& source,
                 std::vector<std::string_view>& fields, std::deque<std::string>& store) {
  fields.clear();
  // Fast path for the common line without quotes or NUL bytes: one pass splitting on commas
  // (the character loop below gives the same fields for it, one append at a time).
  const char* const data = text.data();
  const size_t n = text.size();
  size_t b = pos, i = pos;
  for (;; ++i) {
    if (i == n || data[i] == '\n') {
      fields.push_back(Trim(text.substr(b, i - b)));
      pos = i < n ? i + 1 : n;
      if (i < n) ++line;
      return;
    }
    const char c = data[i];
    if (c == ',') {
      fields.push_back(Trim(text.substr(b, i - b)));
      b = i + 1;
    } else if (c == '"' || c == '\0') {
      break;
    }
  }
  fields.clear();
  std::vector<std::string> owned;
  std::string field;
  bool quoted = false, was_quoted = false;
  const long start_line = line;
  while (pos < text.size()) {
    const char c = text[pos++];
    if (quoted) {
      if (c == '"') {
        if (pos < text.size() && text[pos] == '"') {
          field += '"';
          ++pos;
        } else {
          quoted = false;
        }
      } else {
        if (c == '\n') ++line;
        field += c;
      }
    } else if (c == '"' && Trim(field).empty()) {
      quoted = was_quoted = true;
      field.clear();
    } else if (c == ',') {
      owned.push_back(was_quoted ? field : std::string(Trim(field)));
      field.clear();
      was_quoted = false;
    } else if (c == '\n') {
      ++line;
      break;
    } else if (c == '\0') {
      FailAt(source, line, "", "binary data (NUL byte): not a text CSV file");
    } else {
      field += c;
    }
  }
  if (quoted) FailAt(source, start_line, "", "unterminated quoted field");
  owned.push_back(was_quoted ? field : std::string(Trim(field)));
  for (auto& f : owned) fields.push_back(store.emplace_back(std::move(f)));
}

// Skips blank and comment lines from `pos` without splitting them; true when a record starts there.
bool SkipToRecord(std::string_view text, size_t& pos, long& line) {
  while (pos < text.size()) {
    size_t lead = pos;
    while (lead < text.size() && (text[lead] == ' ' || text[lead] == '\t' || text[lead] == '\r'))
      ++lead;
    if (lead != text.size() && text[lead] != '\n' && text[lead] != '#') return true;
    const size_t eol = text.find('\n', lead);
    pos = eol == std::string_view::npos ? text.size() : eol + 1;
    ++line;
  }
  return false;
}

// The header of ParseCsv, CheckCsv and ForEachCsvRow: fills head.header from the first record and
// leaves pos and line after it.
void ScanHeader(std::string_view text, CsvTable& head, std::deque<std::string>& store, size_t& pos,
                long& line) {
  pos = 0;
  line = 1;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") pos = 3;  // UTF-8 byte-order mark
  if (!SkipToRecord(text, pos, line)) {
    Fail("{}: empty file (expected a CSV header line)", head.source);
  }
  std::vector<std::string_view> fields;
  const long this_line = line;
  SplitRecord(text, pos, line, head.source, fields, store);
  for (auto f : fields) {
    if (f.empty()) pbdvr::FailAt(head.source, this_line, "", "empty column name in header");
  }
  head.header.assign(fields.begin(), fields.end());
}

// The data rows from `pos` to the end of `text`: checks each one's field count against the
// header and calls on_row(line, fields) (fields of quoted records live in `store`).
template <class OnRow>
void ScanRows(std::string_view text, const CsvTable& head, std::deque<std::string>& store,
              size_t pos, long line, OnRow&& on_row) {
  std::vector<std::string_view> fields;
  fields.reserve(head.header.size());
  while (SkipToRecord(text, pos, line)) {
    const long this_line = line;
    SplitRecord(text, pos, line, head.source, fields, store);
    if (fields.size() != head.header.size()) {
      pbdvr::FailAt(
          head.source, this_line, "",
          fmt::format("{} fields, but the header has {} columns (truncated or ragged row)",
                      fields.size(), head.header.size()));
    }
    on_row(this_line, fields);
  }
}

// The one pass of ParseCsv, CheckCsv and ForEachCsvRow: fills head's source, header and lines, and
// calls on_row(fields) for every data row (fields of quoted records live in `store`).
template <class OnRow>
void ScanCsv(std::string_view text, CsvTable& head, std::deque<std::string>& store,
             OnRow&& on_row) {
  size_t pos = 0;
  long line = 1;
  ScanHeader(text, head, store, pos, line);
  ScanRows(text, head, store, pos, line,
           [&](long this_line, const std::vector<std::string_view>& fields) {
             on_row(fields);
             head.lines.push_back(this_line);
           });
}

// CsvTable::Number and Integer of one field's text.
double FieldNumber(const CsvTable& t, std::string_view s, size_t row, int col) {
  if (s.empty()) t.FailAt(row, col, "empty value, expected a number");
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range)
    t.FailAt(row, col, fmt::format("'{}' is out of range", s));
  if (ec != std::errc() || ptr != s.data() + s.size()) {
    t.FailAt(row, col, fmt::format("'{}' is not a number", s));
  }
  if (!std::isfinite(v)) t.FailAt(row, col, fmt::format("'{}' is not a finite number", s));
  return v;
}

int64_t FieldInteger(const CsvTable& t, std::string_view s, size_t row, int col) {
  int64_t v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) {
    t.FailAt(row, col, fmt::format("'{}' is not an integer", s));
  }
  return v;
}

}  // namespace

int CsvTable::Column(std::string_view name) const {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

int CsvTable::RequireColumn(std::string_view name) const {
  const int c = Column(name);
  if (c < 0) {
    std::string have;
    for (const auto& h : header) have += (have.empty() ? "" : ",") + h;
    Fail("{}: missing column '{}' (header has: {})", source, name, have);
  }
  return c;
}

void CsvTable::RequireColumns(const std::vector<std::string>& names) const {
  for (const auto& n : names) RequireColumn(n);
}

const std::string& CsvTable::Text(size_t row, int col) const {
  return rows.at(row).at(static_cast<size_t>(col));
}

void CsvTable::FailAt(size_t row, int col, std::string_view message) const {
  pbdvr::FailAt(source, lines.at(row), header.at(static_cast<size_t>(col)), message);
}

double CsvTable::Number(size_t row, int col) const {
  return FieldNumber(*this, Text(row, col), row, col);
}

int64_t CsvTable::Integer(size_t row, int col) const {
  return FieldInteger(*this, Text(row, col), row, col);
}

CsvTable ParseCsv(std::string_view text, std::string source) {
  CsvTable t;
  t.source = std::move(source);
  std::deque<std::string> store;
  ScanCsv(text, t, store, [&](const std::vector<std::string_view>& fields) {
    t.rows.emplace_back(fields.begin(), fields.end());
    store.clear();
  });
  return t;
}

CsvTable ReadCsv(const std::string& path) {
  return ParseCsv(ReadRegularFile(path, "a CSV file"), path);
}

CsvTable CheckCsv(std::string_view text, std::string source) {
  CsvTable t;
  t.source = std::move(source);
  std::deque<std::string> store;
  ScanCsv(text, t, store, [&](const std::vector<std::string_view>&) { store.clear(); });
  return t;
}

void ForEachCsvRow(
    std::string_view text, const std::string& source,
    const std::function<void(size_t row, const std::vector<std::string_view>& fields)>& on_row) {
  CsvTable scratch;  // the second pass of a checked text: its header and lines again
  scratch.source = source;
  std::deque<std::string> store;
  size_t row = 0;
  ScanCsv(text, scratch, store, [&](const std::vector<std::string_view>& fields) {
    on_row(row++, fields);
    store.clear();
  });
}

CsvTable CsvHeader(std::string_view text, std::string source) {
  CsvTable t;
  t.source = std::move(source);
  std::deque<std::string> store;
  size_t pos = 0;
  long line = 1;
  ScanHeader(text, t, store, pos, line);
  return t;
}

bool ForEachCsvRowInParts(
    std::string_view text, const CsvTable& head, size_t parts,
    const std::function<bool(size_t part, const std::vector<std::string_view>& fields)>& on_row) {
  // A quote can open a field that spans lines, so a line start is not known to be a record
  // start: such texts (and those with a NUL byte, an error) are left to the serial reader.
  if (text.find('"') != std::string_view::npos || text.find('\0') != std::string_view::npos) {
    return false;
  }
  std::deque<std::string> store;  // stays empty: no record has a quote
  size_t begin = 0;
  long line = 1;
  CsvTable scratch;  // the header again, to find where the data rows begin
  scratch.source = head.source;
  try {
    ScanHeader(text, scratch, store, begin, line);
  } catch (const Error&) {
    return false;
  }
  if (scratch.header.size() != head.header.size()) return false;
  // Part k ends at the first line start at or after k/parts of the data: every part is whole
  // lines, and the parts in order are the text.
  parts = std::max<size_t>(1, parts);
  std::vector<size_t> cut(parts + 1, text.size());
  cut[0] = begin;
  for (size_t k = 1; k < parts; ++k) {
    const size_t at = std::max(cut[k - 1], begin + (text.size() - begin) * k / parts);
    const size_t eol = at == 0 ? 0 : text.find('\n', at - 1);
    cut[k] = eol == std::string_view::npos ? text.size() : eol + 1;
  }
  std::vector<char> ok(parts, 1);
  ParallelFor(parts, [&](size_t k) {
    try {
      std::deque<std::string> none;
      ScanRows(text.substr(0, cut[k + 1]), head, none, cut[k], 0,
               [&](long, const std::vector<std::string_view>& fields) {
                 if (ok[k] && !on_row(k, fields)) ok[k] = 0;
               });
    } catch (const Error&) {
      ok[k] = 0;
    }
  });
  return std::all_of(ok.begin(), ok.end(), [](char c) { return c != 0; });
}

double CsvNumber(const CsvTable& table, std::string_view field, size_t row, int col) {
  return FieldNumber(table, field, row, col);
}

int64_t CsvInteger(const CsvTable& table, std::string_view field, size_t row, int col) {
  return FieldInteger(table, field, row, col);
}

namespace {

// FormatNumber's text written at `out` (at most 24 characters), returning its end. No
// allocation, and the format string compiled (FMT_COMPILE: fmt's same shortest round-trip
// digits, without parsing "{}" for each of the ~20,000 numbers of a trajectory CSV).
char* FormatNumberAt(double value, char* out) {
  if (!std::isfinite(value)) Fail("internal: refusing to write a non-finite number ({})", value);
  if (value == 0.0) {  // also turns -0 into 0 so outputs compare byte for byte
    *out = '0';
    return out + 1;
  }
  return fmt::format_to(out, FMT_COMPILE("{}"), value);
}

}  // namespace

std::string FormatNumber(double value) {
  std::array<char, 32> buffer;
  return std::string(buffer.data(), FormatNumberAt(value, buffer.data()));
}

void CsvWriter::Field(std::string_view field) {
  if (!first_) out_ << ',';
  first_ = false;
  if (field.find_first_of(",\"\n\r") == std::string_view::npos) {
    out_.write(field.data(), static_cast<std::streamsize>(field.size()));
    return;
  }
  out_ << '"';
  for (char c : field) {
    if (c == '"') out_ << '"';
    out_ << c;
  }
  out_ << '"';
}

void CsvWriter::Row(const std::vector<std::string>& fields) {
  for (const auto& f : fields) Field(f);
  End();
}

CsvWriter& CsvWriter::operator<<(std::string_view field) {
  Field(field);
  return *this;
}
CsvWriter& CsvWriter::operator<<(double value) {
  // The separator and the number in one write: a number never needs quotes.
  std::array<char, 32> buffer;
  char* begin = buffer.data() + 1;
  if (!first_) *--begin = ',';
  first_ = false;
  const char* end = FormatNumberAt(value, buffer.data() + 1);
  out_.write(begin, end - begin);
  return *this;
}
CsvWriter& CsvWriter::operator<<(int64_t value) {
  Field(std::to_string(value));
  return *this;
}
void CsvWriter::End() {
  out_ << '\n';
  first_ = true;
}

}  // namespace pbdvr

#include "pbdvr/core/csv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"

namespace pbdvr {
namespace {

std::string_view Trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

// Splits one logical record starting at `pos`; advances pos past its newline. Quoted fields may
// span lines; `line` counts the newlines consumed.
std::vector<std::string> SplitRecord(std::string_view text, size_t& pos, long& line,
                                     const std::string& source, size_t expected_fields) {
  std::vector<std::string> fields;
  fields.reserve(expected_fields);
  // Fast path for the common line without quotes or NUL bytes: split on commas directly (the
  // character loop below gives the same fields for it, one append at a time).
  const size_t eol = std::min(text.find('\n', pos), text.size());
  const std::string_view raw = text.substr(pos, eol - pos);
  if (raw.find('"') == std::string_view::npos &&
      std::char_traits<char>::find(raw.data(), raw.size(), '\0') == nullptr) {
    for (size_t b = 0;;) {
      const size_t comma = raw.find(',', b);
      fields.emplace_back(
          Trim(raw.substr(b, comma == std::string_view::npos ? raw.size() - b : comma - b)));
      if (comma == std::string_view::npos) break;
      b = comma + 1;
    }
    pos = eol < text.size() ? eol + 1 : eol;
    if (eol < text.size()) ++line;
    return fields;
  }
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
      fields.push_back(was_quoted ? field : std::string(Trim(field)));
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
  fields.push_back(was_quoted ? field : std::string(Trim(field)));
  return fields;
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
  const std::string& s = Text(row, col);
  if (s.empty()) FailAt(row, col, "empty value, expected a number");
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range)
    FailAt(row, col, fmt::format("'{}' is out of range", s));
  if (ec != std::errc() || ptr != s.data() + s.size()) {
    FailAt(row, col, fmt::format("'{}' is not a number", s));
  }
  if (!std::isfinite(v)) FailAt(row, col, fmt::format("'{}' is not a finite number", s));
  return v;
}

int64_t CsvTable::Integer(size_t row, int col) const {
  const std::string& s = Text(row, col);
  int64_t v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) {
    FailAt(row, col, fmt::format("'{}' is not an integer", s));
  }
  return v;
}

CsvTable ParseCsv(std::string_view text, std::string source) {
  CsvTable t;
  t.source = std::move(source);
  size_t pos = 0;
  long line = 1;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") pos = 3;  // UTF-8 byte-order mark
  bool have_header = false;
  while (pos < text.size()) {
    const long this_line = line;
    const size_t start = pos;
    // Skip blank and comment lines without splitting them.
    size_t eol = text.find('\n', pos);
    std::string_view raw =
        text.substr(pos, eol == std::string_view::npos ? text.size() - pos : eol - pos);
    if (Trim(raw).empty() || Trim(raw).front() == '#') {
      pos = eol == std::string_view::npos ? text.size() : eol + 1;
      ++line;
      continue;
    }
    pos = start;
    auto fields = SplitRecord(text, pos, line, t.source, have_header ? t.header.size() : 0);
    if (!have_header) {
      for (auto& f : fields) {
        if (f.empty()) pbdvr::FailAt(t.source, this_line, "", "empty column name in header");
      }
      t.header = std::move(fields);
      have_header = true;
      continue;
    }
    if (fields.size() != t.header.size()) {
      pbdvr::FailAt(
          t.source, this_line, "",
          fmt::format("{} fields, but the header has {} columns (truncated or ragged row)",
                      fields.size(), t.header.size()));
    }
    t.rows.push_back(std::move(fields));
    t.lines.push_back(this_line);
  }
  if (!have_header) Fail("{}: empty file (expected a CSV header line)", t.source);
  return t;
}

CsvTable ReadCsv(const std::string& path) {
  return ParseCsv(ReadRegularFile(path, "a CSV file"), path);
}

std::string FormatNumber(double value) {
  if (!std::isfinite(value)) Fail("internal: refusing to write a non-finite number ({})", value);
  if (value == 0.0) return "0";  // also turns -0 into 0 so outputs compare byte for byte
  return fmt::format("{}", value);
}

void CsvWriter::Field(std::string_view field) {
  if (!first_) out_ << ',';
  first_ = false;
  if (field.find_first_of(",\"\n\r") == std::string_view::npos) {
    out_ << field;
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
  Field(FormatNumber(value));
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

#include "pbdvr/report/table.h"

#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"

namespace pbdvr::report {
namespace {

std::string LatexEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '%':
      case '&':
      case '_':
      case '#':
      case '$':
      case '{':
      case '}':
        out += '\\';
        out += c;
        break;
      default:
        out += c;
    }
  }
  // The em dash of empty cells.
  std::string r;
  for (size_t i = 0; i < out.size(); ++i) {
    if (out.compare(i, 3, "\xE2\x80\x94") == 0) {
      r += "---";
      i += 2;
    } else {
      r += out[i];
    }
  }
  return r;
}

}  // namespace

void Table::AddRow(std::vector<std::string> row) {
  if (row.size() != columns.size()) {
    Fail("internal: table '{}' row has {} cells, {} columns", caption, row.size(), columns.size());
  }
  rows.push_back(std::move(row));
}

std::string Table::ToCsv() const {
  std::ostringstream ss;
  CsvWriter w(ss);
  w.Row(columns);
  for (const auto& r : rows) w.Row(r);
  return ss.str();
}

std::string Table::ToMarkdown() const {
  std::string out;
  if (!caption.empty()) out += "**" + caption + "**\n\n";
  out += "|";
  for (const auto& c : columns) out += " " + c + " |";
  out += "\n|";
  for (size_t i = 0; i < columns.size(); ++i) out += i == 0 ? " --- |" : " ---: |";
  out += "\n";
  for (const auto& r : rows) {
    out += "|";
    for (const auto& c : r) out += " " + c + " |";
    out += "\n";
  }
  if (!note.empty()) out += "\n" + note + "\n";
  return out;
}

std::string Table::ToLatex() const {
  std::string out = "\\begin{table}[ht]\n\\centering\n";
  if (!caption.empty()) out += "\\caption{" + LatexEscape(caption) + "}\n";
  out += "\\begin{tabular}{l";
  for (size_t i = 1; i < columns.size(); ++i) out += "r";
  out += "}\n\\hline\n";
  for (size_t i = 0; i < columns.size(); ++i) out += (i ? " & " : "") + LatexEscape(columns[i]);
  out += " \\\\\n\\hline\n";
  for (const auto& r : rows) {
    for (size_t i = 0; i < r.size(); ++i) out += (i ? " & " : "") + LatexEscape(r[i]);
    out += " \\\\\n";
  }
  out += "\\hline\n\\end{tabular}\n";
  if (!note.empty()) out += "\\\\[2pt]{\\footnotesize " + LatexEscape(note) + "}\n";
  out += "\\end{table}\n";
  return out;
}

std::string Fixed(double value, int decimals) {
  if (!std::isfinite(value)) return Empty();
  std::string s = fmt::format("{:.{}f}", value, decimals);
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);  // "-0.00"
  return s;
}

std::string Percent(double fraction, int decimals) {
  if (!std::isfinite(fraction)) return Empty();
  return Fixed(100.0 * fraction, decimals) + "%";
}

std::string Empty() { return "\xE2\x80\x94"; }

}  // namespace pbdvr::report

#include "pbdvr/core/csv.h"
#include "pbdvr/core/csv_view.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"

namespace pbdvr {
namespace {

TEST(Csv, ParsesQuotedFieldsCommentsAndBlankLines) {
  const auto t = ParseCsv("# comment\na, b ,c\n\n1,\"x, \"\"y\"\"\",3\r\n", "t.csv");
  ASSERT_EQ(t.header, (std::vector<std::string>{"a", "b", "c"}));
  ASSERT_EQ(t.num_rows(), 1u);
  EXPECT_EQ(t.Text(0, 1), "x, \"y\"");
  EXPECT_EQ(t.lines[0], 4);
  EXPECT_DOUBLE_EQ(t.Number(0, 2), 3.0);
}

TEST(Csv, ErrorsNameFileLineAndColumn) {
  const auto t = ParseCsv("a,b\n1,2\n3,nan\n", "data.csv");
  try {
    t.Number(1, t.RequireColumn("b"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "data.csv:3: field 'b': 'nan' is not a finite number");
  }
  EXPECT_THROW(t.RequireColumn("zz"), Error);
  EXPECT_THROW(ParseCsv("a,b\n1\n", "r.csv"), Error);
  EXPECT_THROW(ParseCsv("", "e.csv"), Error);
  EXPECT_THROW(ParseCsv("a\n\"open\n", "q.csv"), Error);
  EXPECT_THROW(ParseCsv(std::string("a\n1\0", 5), "n.csv"), Error);
  EXPECT_THROW(ParseCsv("a\n1e999\n", "o.csv").Number(0, 0), Error);
  EXPECT_THROW(ParseCsv("a\n1.5\n", "i.csv").Integer(0, 0), Error);
}

// Lines without quotes take a direct split; a quoted line the character loop. Both must give
// the same fields, trimming, empty fields and line numbers.
TEST(Csv, PlainAndQuotedLinesSplitAlike) {
  const auto t = ParseCsv("a,b,c\n 1 ,\t2,3\r\n,,\n\"1\",\" 2\",3\nx\"y,b, c\n4,5,6", "p.csv");
  ASSERT_EQ(t.num_rows(), 5u);
  EXPECT_EQ(t.rows[0], (std::vector<std::string>{"1", "2", "3"}));
  EXPECT_EQ(t.rows[1], (std::vector<std::string>{"", "", ""}));
  EXPECT_EQ(t.rows[2], (std::vector<std::string>{"1", " 2", "3"}));
  EXPECT_EQ(t.rows[3], (std::vector<std::string>{"x\"y", "b", "c"}));
  EXPECT_EQ(t.rows[4], (std::vector<std::string>{"4", "5", "6"}));
  EXPECT_EQ(t.lines, (std::vector<long>{2, 3, 4, 5, 6}));
}

// The reference: the rules of csv.h as one character loop over the whole text (no fast path,
// no views). Returns false where the reader must throw.
struct RefTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<long> lines;
};

std::string RefTrim(const std::string& s) {
  size_t b = 0, e = s.size();
  auto ws = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (b < e && ws(s[b])) ++b;
  while (e > b && ws(s[e - 1])) --e;
  return s.substr(b, e - b);
}

bool RefParse(const std::string& text, RefTable* out) {
  size_t pos = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
  long line = 1;
  bool have_header = false;
  while (pos < text.size()) {
    const size_t eol = std::min(text.find('\n', pos), text.size());
    const std::string trimmed = RefTrim(text.substr(pos, eol - pos));
    if (trimmed.empty() || trimmed[0] == '#') {
      pos = eol + 1;
      ++line;
      continue;
    }
    const long first_line = line;
    std::vector<std::string> fields;
    std::string field;
    bool quoted = false, was_quoted = false, done = false;
    while (pos < text.size() && !done) {
      const char c = text[pos++];
      if (quoted && c == '"' && pos < text.size() && text[pos] == '"') {
        field += c;
        ++pos;
      } else if (quoted && c == '"') {
        quoted = false;
      } else if (quoted) {
        line += c == '\n';
        field += c;
      } else if (c == '"' && RefTrim(field).empty()) {
        quoted = was_quoted = true;
        field.clear();
      } else if (c == ',' || c == '\n') {
        fields.push_back(was_quoted ? field : RefTrim(field));
        field.clear();
        was_quoted = false;
        done = c == '\n';
        line += c == '\n';
      } else if (c == '\0') {
        return false;
      } else {
        field += c;
      }
    }
    if (quoted) return false;
    if (!done) fields.push_back(was_quoted ? field : RefTrim(field));
    if (!have_header) {
      for (const auto& f : fields) {
        if (f.empty()) return false;
      }
      out->header = fields;
      have_header = true;
    } else if (fields.size() != out->header.size()) {
      return false;
    } else {
      out->rows.push_back(fields);
      out->lines.push_back(first_line);
    }
  }
  return have_header;
}

// Random texts over the characters that matter (separators, quotes, blanks, comments, NUL,
// CR): ParseCsv and CheckCsv + ForEachCsvRow give the reference's fields and lines, or both throw.
TEST(Csv, ReadersMatchAReferenceOnRandomTexts) {
  const std::string alphabet = std::string("0123456789.-e,,,,\"\"  \t\r\n\n\n#x") + '\0';
  Rng rng(7);
  int accepted = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    std::string text = rng.Bernoulli(0.1) ? "\xEF\xBB\xBF" : "";
    // Mostly well-formed numeric tables, some pure noise.
    const bool noise = rng.Bernoulli(0.3);
    const int cols = static_cast<int>(rng.UniformInt(1, 4));
    if (!noise) {
      for (int c = 0; c < cols; ++c) text += (c ? "," : "") + std::string(1, 'a' + c);
      text += '\n';
    }
    const int len = static_cast<int>(rng.UniformInt(0, 60));
    for (int i = 0; i < len; ++i) {
      text += alphabet[static_cast<size_t>(
          rng.UniformInt(0, static_cast<int64_t>(alphabet.size()) - 1))];
    }
    RefTable ref;
    const bool ok = RefParse(text, &ref);
    bool table_ok = true, view_ok = true;
    CsvTable t;
    try {
      t = ParseCsv(text, "r.csv");
    } catch (const Error&) {
      table_ok = false;
    }
    CsvTable checked;
    std::vector<std::vector<std::string>> streamed;
    try {
      checked = CheckCsv(text, "r.csv");
      ForEachCsvRow(text, "r.csv", [&](size_t row, const std::vector<std::string_view>& fields) {
        EXPECT_EQ(row, streamed.size());
        streamed.emplace_back(fields.begin(), fields.end());
      });
    } catch (const Error&) {
      view_ok = false;
    }
    ASSERT_EQ(table_ok, ok) << trial;
    ASSERT_EQ(view_ok, ok) << trial;
    if (!ok) continue;
    ++accepted;
    EXPECT_EQ(t.header, ref.header);
    EXPECT_EQ(checked.header, ref.header);
    EXPECT_EQ(t.rows, ref.rows);
    EXPECT_EQ(streamed, ref.rows) << trial;
    EXPECT_TRUE(checked.rows.empty());
    EXPECT_EQ(t.lines, ref.lines);
    EXPECT_EQ(checked.lines, ref.lines);
  }
  EXPECT_GT(accepted, 200);  // the rest must throw, and did
}

// The parallel fast path on the same kind of random texts, cut into 1-4 parts: where the
// reference accepts a text without quotes or NUL bytes, the parts' rows in order are its rows;
// everywhere else it gives up (false), leaving the error to the serial reader.
TEST(Csv, RowsInPartsAreTheReferenceRowsOrGiveUp) {
  const std::string alphabet = std::string("0123456789.-e,,,,\"  \t\r\n\n\n\n#x") + '\0';
  Rng rng(8);
  int accepted = 0, refused = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string text;
    const int cols = static_cast<int>(rng.UniformInt(1, 4));
    for (int c = 0; c < cols; ++c) text += (c ? "," : "") + std::string(1, 'a' + c);
    text += '\n';
    const int len = static_cast<int>(rng.UniformInt(0, 24));
    for (int i = 0; i < len; ++i) {
      // Mostly whole rows of the header's width, some single characters of noise.
      if (rng.Bernoulli(0.8)) {
        for (int c = 0; c < cols; ++c) text += (c ? "," : "") + std::to_string(i * cols + c);
        text += '\n';
        continue;
      }
      text += alphabet[static_cast<size_t>(
          rng.UniformInt(0, static_cast<int64_t>(alphabet.size()) - 1))];
    }
    RefTable ref;
    const bool ok = RefParse(text, &ref);
    const bool plain = text.find('"') == std::string::npos && text.find('\0') == std::string::npos;
    CsvTable head;
    try {
      head = CsvHeader(text, "p.csv");
    } catch (const Error&) {
      ASSERT_FALSE(ok) << trial;
      continue;
    }
    if (ok) {
      EXPECT_EQ(head.header, ref.header);
    }
    for (size_t parts = 1; parts <= 4; ++parts) {
      std::vector<std::vector<std::vector<std::string>>> got(parts);
      const bool fast = ForEachCsvRowInParts(
          text, head, parts, [&](size_t part, const std::vector<std::string_view>& fields) {
            got[part].emplace_back(fields.begin(), fields.end());
            return true;
          });
      ASSERT_EQ(fast, ok && plain) << trial << " parts " << parts;
      if (!fast) continue;
      std::vector<std::vector<std::string>> rows;
      for (auto& g : got) rows.insert(rows.end(), g.begin(), g.end());
      EXPECT_EQ(rows, ref.rows) << trial << " parts " << parts;
    }
    (ok && plain ? accepted : refused) += 1;
  }
  EXPECT_GT(accepted, 300);
  EXPECT_GT(refused, 300);
}

// CsvNumber and CsvInteger give the table's numbers and its errors, word for word.
TEST(Csv, FieldNumbersAndErrorsAreTheTables) {
  const std::string text = "a,b\n1,\"2.5\"\n-3,x\n4,\n5,nan\n6,1e999\n";
  const CsvTable t = ParseCsv(text, "v.csv");
  const CsvTable checked = CheckCsv(text, "v.csv");
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  size_t rows = 0;
  ForEachCsvRow(text, "v.csv", [&](size_t r, const std::vector<std::string_view>& f) {
    ++rows;
    for (int c = 0; c < 2; ++c) {
      const std::string_view s = f[static_cast<size_t>(c)];
      EXPECT_EQ(message([&] { (void)CsvNumber(checked, s, r, c); }),
                message([&] { (void)t.Number(r, c); }));
      EXPECT_EQ(message([&] { (void)CsvInteger(checked, s, r, c); }),
                message([&] { (void)t.Integer(r, c); }));
    }
  });
  EXPECT_EQ(rows, t.num_rows());
  EXPECT_EQ(CsvNumber(checked, "2.5", 0, 1), 2.5);
  EXPECT_EQ(message([&] { (void)CsvNumber(checked, "nan", 3, 1); }),
            "v.csv:5: field 'b': 'nan' is not a finite number");
}

TEST(Csv, NumbersRoundTripExactly) {
  for (double v : {0.1, 1.0 / 3.0, -2.5e-12, 123456789.125, 1e300}) {
    std::ostringstream ss;
    CsvWriter w(ss);
    w << v;
    w.End();
    const auto t = ParseCsv("v\n" + ss.str(), "rt");
    EXPECT_EQ(t.Number(0, 0), v);
  }
  EXPECT_EQ(FormatNumber(-0.0), "0");
  EXPECT_THROW(FormatNumber(std::numeric_limits<double>::quiet_NaN()), Error);
  EXPECT_THROW(FormatNumber(std::numeric_limits<double>::infinity()), Error);
}

// The writer's numbers are fmt's "{}" (shortest round-trip digits), byte for byte, on numbers
// of every magnitude and on the edges of the double range; mixed with text fields in a row.
TEST(Csv, WriterNumbersAreFmtsShortestDigits) {
  Rng rng(7);
  std::vector<double> values = {std::numeric_limits<double>::min(),
                                std::numeric_limits<double>::max(),
                                std::numeric_limits<double>::denorm_min(),
                                -std::numeric_limits<double>::max(),
                                1e16,
                                1e15,
                                123456.0,
                                0.1,
                                1e-5,
                                1e-4};
  for (int i = 0; i < 20000; ++i) {
    const uint64_t bits = rng.NextU64();
    double v = 0.0;
    std::memcpy(&v, &bits, sizeof(v));
    if (std::isfinite(v) && v != 0.0) values.push_back(v);
    values.push_back(rng.Normal() * std::pow(10.0, rng.UniformInt(-12, 12)));
  }
  std::ostringstream ss;
  CsvWriter w(ss);
  std::string expected;
  for (size_t i = 0; i < values.size(); ++i) {
    w << "a" << values[i];
    w.End();
    expected += "a," + fmt::format("{}", values[i]) + "\n";
  }
  EXPECT_EQ(ss.str(), expected);
}

TEST(Csv, WriterQuotesOnlyWhenNeeded) {
  std::ostringstream ss;
  CsvWriter w(ss);
  w.Row({"plain", "a,b", "say \"hi\""});
  EXPECT_EQ(ss.str(), "plain,\"a,b\",\"say \"\"hi\"\"\"\n");
}

}  // namespace
}  // namespace pbdvr

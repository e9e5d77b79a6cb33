#include "pbdvr/core/csv.h"

#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"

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

TEST(Csv, WriterQuotesOnlyWhenNeeded) {
  std::ostringstream ss;
  CsvWriter w(ss);
  w.Row({"plain", "a,b", "say \"hi\""});
  EXPECT_EQ(ss.str(), "plain,\"a,b\",\"say \"\"hi\"\"\"\n");
}

}  // namespace
}  // namespace pbdvr

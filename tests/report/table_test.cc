#include "pbdvr/report/table.h"

#include <limits>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"

namespace pbdvr::report {
namespace {

Table Sample() {
  Table t;
  t.caption = "Table 4.1: results";
  t.columns = {"cluster", "rate_%", "note"};
  t.AddRow({"1", Percent(0.875), "a, b"});
  t.AddRow({"2", Fixed(std::numeric_limits<double>::quiet_NaN(), 2), "x_y"});
  t.note = "synthetic";
  return t;
}

TEST(Table, ThreeFormatsAgree) {
  const Table t = Sample();
  EXPECT_EQ(t.ToCsv(), "cluster,rate_%,note\n1,87.5%,\"a, b\"\n2,\xE2\x80\x94,x_y\n");
  const std::string md = t.ToMarkdown();
  EXPECT_NE(md.find("| 1 | 87.5% | a, b |"), std::string::npos) << md;
  EXPECT_NE(md.find("synthetic"), std::string::npos);
  const std::string tex = t.ToLatex();
  EXPECT_NE(tex.find("rate\\_\\%"), std::string::npos) << tex;
  EXPECT_NE(tex.find("2 & --- & x\\_y"), std::string::npos) << tex;
}

TEST(Table, NeverPrintsNanAndChecksWidth) {
  EXPECT_EQ(Fixed(std::numeric_limits<double>::infinity(), 1), Empty());
  EXPECT_EQ(Fixed(-0.0001, 2), "0.00");
  EXPECT_EQ(Percent(1.0 / 3.0, 2), "33.33%");
  Table t;
  t.columns = {"a", "b"};
  EXPECT_THROW(t.AddRow({"1"}), Error);
}

}  // namespace
}  // namespace pbdvr::report

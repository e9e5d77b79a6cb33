#include <filesystem>

#include <gtest/gtest.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/report/thesis_report.h"
#include "testing/temp_dir.h"

namespace pbdvr::report {
namespace {

TEST(ThesisReport, IndexListsEveryExpectedItemWithItsStatus) {
  const pbdvr::testing::TempDir dir;
  AtomicDir out(dir.Path("report"));
  ThesisReport r(out, {});
  Item done = ExpectedItems().front();
  done.regenerated = true;
  done.link = "ch3/table3_1.md";
  done.source = "synthetic";
  r.Record(done);
  const std::string index = r.IndexMarkdown();
  for (const auto& item : ExpectedItems()) {
    EXPECT_NE(index.find("| " + item.id + " |") == std::string::npos &&
                      index.find("[" + item.id + "]") == std::string::npos
                  ? std::string::npos
                  : 0u,
              std::string::npos)
        << item.id;
  }
  EXPECT_NE(index.find("[table 3.1](ch3/table3_1.md)"), std::string::npos) << index;
  EXPECT_NE(index.find("not yet"), std::string::npos);
  EXPECT_NE(index.find("1 of " + std::to_string(ExpectedItems().size())), std::string::npos);
}

}  // namespace
}  // namespace pbdvr::report

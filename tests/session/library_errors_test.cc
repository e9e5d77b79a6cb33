// Former UsageError sites of the session library (issue 17): they throw pbdvr::Error with the
// same message; only the CLI and the Python bindings, where a value was typed, make it a usage
// error (through the Check* functions pinned here too).

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pbdvr/session/demos.h"
#include "pbdvr/session/inputs.h"
#include "pbdvr/session/plain_text.h"
#include "pbdvr/session/positions.h"
#include "pbdvr/session/session.h"
#include "testing/library_error.h"

namespace pbdvr::session {
namespace {

using pbdvr::testing::LibraryErrorOf;

TEST(SessionLibraryErrors, ArgumentChecksThrowErrorWithTheirMessage) {
  EXPECT_EQ(LibraryErrorOf([] { ExpandInputs({}); }), "no input given");
  EXPECT_EQ(LibraryErrorOf([] { ParseColumnMap("x"); }),
            "--columns: 'x' is not NAME=COLUMN (e.g. x=px)");
  EXPECT_EQ(LibraryErrorOf([] { ParsePlainTextKind("nope"); }),
            "--what must be demos, tracker, glove or events, not 'nope'");
  EXPECT_EQ(LibraryErrorOf([] { SessionWriter::Create(""); }), "empty session path");
  EXPECT_EQ(LibraryErrorOf([] { LoadDemonstrations(std::vector<std::string>{}); }),
            "no input given (sessions or demonstrations CSV)");
  EXPECT_EQ(LibraryErrorOf([] { ImportCsv({}, "out.db", {}); }), "import: no CSV file given");
  DemoCsvOptions zero_rate;
  zero_rate.rate_hz = 0;
  EXPECT_EQ(LibraryErrorOf([&] { ReadDemonstrationsCsv("unread.csv", zero_rate); }),
            "rate must be a positive number of Hz, got 0");
}

TEST(SessionLibraryErrors, ChecksGiveTheSameTextWithoutThrowing) {
  EXPECT_EQ(CheckPlainTextKind("nope"),
            "--what must be demos, tracker, glove or events, not 'nope'");
  for (const char* kind : {"demos", "tracker", "glove", "events"}) {
    EXPECT_EQ(CheckPlainTextKind(kind), "") << kind;
  }
  EXPECT_EQ(CheckDemonstrationInputs({}), "no input given (sessions or demonstrations CSV)");
  EXPECT_EQ(CheckDemonstrationInputs({"a.db"}), "");
  EXPECT_EQ(CheckImportCsv({}, {}), "import: no CSV file given");
  ImportOptions bad_span;
  bad_span.input.max_span_m = -1;
  EXPECT_EQ(CheckImportCsv({"a.csv"}, bad_span), "max_span_m must be positive");
  DemoCsvOptions o;
  EXPECT_EQ(o.Check(), "");
  o.rate_hz = -1;
  EXPECT_EQ(o.Check(), "rate must be a positive number of Hz, got -1");
}

}  // namespace
}  // namespace pbdvr::session

// The report's viewer figures (ThesisReport::DrawViewerFigure): a screenshot when node,
// chromium and the viewer bundle are there, and one note instead of a failure when any is not.

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/report/thesis_report.h"
#include "pbdvr/viewer/server.h"
#include "testing/temp_dir.h"

namespace pbdvr::report {
namespace {
namespace fs = std::filesystem;

// A scratch folder with a two-point curve and a minimal viewer bundle (the export contract's
// script tag and marker, no script).
struct Fixture {
  pbdvr::testing::TempDir scratch;
  fs::path dir = scratch.dir();
  std::string curve, bundle;
  Fixture() {
    fs::create_directories(dir / "bundle");
    curve = (dir / "curve.json").string();
    std::ofstream(curve) << R"({"degree":1,"knots":[0,0,1,1],"control_points":)"
                         << R"([[0,0,0],[0.1,0,0.1]]})";
    bundle = (dir / "bundle").string();
    std::ofstream(dir / "bundle" / "index.html")
        << "<html><body><!--PBDVR_SCENE--><script src=\"viewer.js\"></script></body></html>";
    std::ofstream(dir / "bundle" / "viewer.js") << "";
  }
  ViewerFigure Figure() const {
    ViewerFigure f;
    f.stem = "ch/viewer_curve";
    f.thesis = "figure 4.11";
    f.title = "a curve";
    f.beside = "ch/figure.png";
    f.inputs = {curve};
    return f;
  }
};

// Draws one figure with `options` into a report folder; returns the recorded figure and the
// index, and whether the picture exists.
struct Drawn {
  ViewerFigure figure;
  std::string markdown, index;
  bool png = false;
  uintmax_t png_bytes = 0;
  std::string png_head;
};

Drawn Draw(const ReportOptions& options, ViewerFigure f) {
  const pbdvr::testing::TempDir out;
  AtomicDir dir(out.Path("report"));
  ThesisReport r(dir, options);
  Drawn d;
  d.markdown = r.DrawViewerFigure(std::move(f));
  EXPECT_EQ(r.viewer_figures().size(), 1u);
  if (!r.viewer_figures().empty()) d.figure = r.viewer_figures().front();
  d.index = r.IndexMarkdown();
  const std::string png = r.Path("ch/viewer_curve.png");
  d.png = fs::is_regular_file(png);
  if (d.png) {
    d.png_bytes = fs::file_size(png);
    std::ifstream in(png, std::ios::binary);
    d.png_head.resize(8);
    in.read(d.png_head.data(), 8);
  }
  return d;
}

TEST(ViewerFigure, MissingNodeIsANoteNotAFailure) {
  const Fixture fx;
  ReportOptions o;
  o.viewer_bundle_dir = fx.bundle;
  o.node = "/nonexistent/node";
  const Drawn d = Draw(o, fx.Figure());
  EXPECT_FALSE(d.figure.drawn);
  EXPECT_FALSE(d.png);
  EXPECT_NE(d.figure.note.find("/nonexistent/node (Node.js) not found"), std::string::npos)
      << d.figure.note;
  EXPECT_NE(d.markdown.find("not drawn: /nonexistent/node"), std::string::npos) << d.markdown;
  EXPECT_NE(d.index.find("## Viewer figures"), std::string::npos);
  EXPECT_NE(d.index.find("0 of 1 drawn"), std::string::npos) << d.index;
  EXPECT_NE(d.index.find("| figure 4.11 | a curve (not drawn) | [ch/figure.png](ch/figure.png) |"),
            std::string::npos)
      << d.index;
}

TEST(ViewerFigure, MissingBundleOrBadInputIsANote) {
  const Fixture fx;
  ReportOptions o;
  o.viewer_bundle_dir = (fx.dir / "no-bundle").string();
  Drawn d = Draw(o, fx.Figure());
  EXPECT_FALSE(d.figure.drawn);
  EXPECT_NE(d.figure.note.find("no-bundle"), std::string::npos) << d.figure.note;

  o.viewer_bundle_dir = fx.bundle;
  ViewerFigure bad = fx.Figure();
  bad.inputs = {(fx.dir / "missing.json").string()};
  d = Draw(o, bad);
  EXPECT_FALSE(d.figure.drawn);
  EXPECT_NE(d.figure.note.find("the scene document failed"), std::string::npos) << d.figure.note;
}

TEST(ViewerFigure, QuickModeBuildsThePageOnlyAndOffDrawsNothing) {
  const Fixture fx;
  ReportOptions o;
  o.viewer_bundle_dir = fx.bundle;
  o.quick = true;
  Drawn d = Draw(o, fx.Figure());
  EXPECT_FALSE(d.png);
  EXPECT_EQ(d.figure.note,
            "quick mode: the page was built (0 nodes, 1 curves, 0 polylines), "
            "no screenshot taken");
  o.viewer_figures = "off";
  d = Draw(o, fx.Figure());
  EXPECT_FALSE(d.png);
  EXPECT_EQ(d.figure.note, "--viewer-figures off");
}

// The real thing: the built bundle, node and Debian's chromium (skipped without them).
TEST(ViewerFigure, ScreenshotWithTheRealViewer) {
  const Fixture fx;
  std::string bundle;
  try {
    bundle = viewer::FindBundleDir();
  } catch (const std::exception& e) {
    GTEST_SKIP() << e.what();
  }
  const char* chromium = std::getenv("PBDVR_CHROMIUM");
  if (!fs::exists(chromium && *chromium ? chromium : "/usr/bin/chromium") ||
      !fs::exists(PBDVR_SOURCE_DIR "/apps/viewer/node_modules/playwright-core") ||
      std::system("node --version >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "no chromium, node or playwright-core";
  }
  ReportOptions o;
  o.viewer_size = "400x300";
  ViewerFigure f = fx.Figure();
  f.adjust = [](Json& doc) { doc["curves"][0]["color"] = "#00ff00"; };
  const Drawn d = Draw(o, std::move(f));
  EXPECT_TRUE(d.figure.drawn) << d.figure.note;
  ASSERT_TRUE(d.png);
  EXPECT_EQ(d.png_head, "\x89PNG\r\n\x1a\n");
  EXPECT_GT(d.png_bytes, 2000u);
  EXPECT_EQ(d.figure.note, "0 nodes, 1 curves, 0 polylines");
  EXPECT_NE(d.markdown.find("![figure 4.11 (viewer)](viewer_curve.png)"), std::string::npos)
      << d.markdown;
  EXPECT_NE(d.index.find("1 of 1 drawn"), std::string::npos);
}

}  // namespace
}  // namespace pbdvr::report

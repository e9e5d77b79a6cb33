// End-to-end tests of `pbdvr view`: bad input gives one line, a non-zero exit and no file; the
// export is one page with the scene inside; the served mode prints its URL, serves the scene
// with the token and stops cleanly on SIGTERM. The page bundle is a small stand-in written
// here (PBDVR_VIEWER_DIR), so these tests do not need npm.

#include <arpa/inet.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli_util.h"

namespace pbdvr::testing {
namespace {

class ViewCli : public ::testing::Test {
 protected:
  void SetUp() override {
    bundle_ = dir_.Path("bundle");
    ::mkdir(bundle_.c_str(), 0755);
    WriteText(bundle_ + "/index.html",
              "<!doctype html><html><head><script src=\"viewer.js\"></script></head>"
              "<body><!--PBDVR_SCENE--></body></html>\n");
    WriteText(bundle_ + "/viewer.js", "window.pbdvrStandIn = true;\n");
    ::setenv("PBDVR_VIEWER_DIR", bundle_.c_str(), 1);
    out_ = dir_.Path("out.html");
  }
  void TearDown() override { ::unsetenv("PBDVR_VIEWER_DIR"); }

  // Fails with exactly one line on stderr and leaves no export.
  void ExpectRefused(const std::vector<std::string>& args, int code, const std::string& needle) {
    std::vector<std::string> full = {"view"};
    full.insert(full.end(), args.begin(), args.end());
    full.insert(full.end(), {"--export", out_});
    const RunResult r = RunPbdvr(full);
    EXPECT_EQ(r.exit_code, code) << r.err;
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
    EXPECT_FALSE(Exists(out_));
  }

  std::string Session() {
    const std::string db = dir_.Path("s.db");
    if (!Exists(db)) {
      EXPECT_EQ(RunPbdvr({"synth", "ch3-exp2", "--seed", "1", "-o", db}).exit_code, 0);
    }
    return db;
  }

  TempDir dir_;
  std::string bundle_, out_;
};

TEST_F(ViewCli, BadInputIsOneLine) {
  ExpectRefused({dir_.Path("missing.db")}, 1, "no such file");
  ExpectRefused({dir_.dir()}, 1, "neither a `pbdvr learn` output");
  const std::string fifo = dir_.Path("pipe.db");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  ExpectRefused({fifo}, 1, "FIFO");
  WriteText(dir_.Path("notes.txt"), "hello\n");
  ExpectRefused({dir_.Path("notes.txt")}, 1, "unknown input");
  WriteText(dir_.Path("other.json"), "{\"a\": 1}\n");
  ExpectRefused({dir_.Path("other.json")}, 1, "unknown JSON input");
  WriteText(dir_.Path("broken.json"), "{\"degree\": \n");
  ExpectRefused({dir_.Path("broken.json")}, 1, "not valid JSON");
  // A good input after a bad one: still nothing written.
  ExpectRefused({Session(), dir_.Path("missing.json")}, 1, "missing.json");
}

TEST_F(ViewCli, EditNeedsOneCurveAndTheServer) {
  const RunResult r = RunPbdvr({"view", Session(), "--edit", "--no-open"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--edit takes exactly one curve"), std::string::npos) << r.err;
  ExpectRefused({Session(), "--edit"}, 2, "--edit needs the server");
}

TEST_F(ViewCli, MissingBundleSaysHowToBuildIt) {
  ::setenv("PBDVR_VIEWER_DIR", dir_.Path("nowhere").c_str(), 1);
  ExpectRefused({Session()}, 1, "pbdvr_viewer_web");
}

TEST_F(ViewCli, ExportOntoAFolderIsRefused) {
  const RunResult r = RunPbdvr({"view", Session(), "--export", dir_.dir()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("is a folder"), std::string::npos) << r.err;
}

TEST_F(ViewCli, ExportHoldsTheSceneInline) {
  const RunResult r = RunPbdvr({"view", Session(), "--export", out_});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string page = ReadText(out_);
  EXPECT_EQ(page.find("src=\"viewer.js\""), std::string::npos);
  EXPECT_NE(page.find("window.pbdvrStandIn"), std::string::npos);
  const std::string open = "<script id=\"pbdvr-scene\" type=\"application/json\">";
  const size_t a = page.find(open);
  ASSERT_NE(a, std::string::npos);
  const size_t b = page.find("</script>", a);
  const auto doc = nlohmann::json::parse(page.substr(a + open.size(), b - a - open.size()));
  EXPECT_EQ(doc["format"], "pbdvr-view-scene");
  int hand = 0;
  for (const auto& n : doc["nodes"]) hand += n["layer"] == "hand";
  EXPECT_EQ(hand, 16);
}

TEST_F(ViewCli, HelpExampleRunsAsWritten) {
  const RunResult help = RunPbdvr({"view", "--help"});
  ASSERT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("pbdvr synth ch3-exp2 --seed 1 -o s.db"), std::string::npos);
  EXPECT_NE(help.out.find("pbdvr view s.db --export s.html"), std::string::npos);
  // The two lines of the example, in a scratch folder.
  ASSERT_EQ(RunPbdvr({"synth", "ch3-exp2", "--seed", "1", "-o", dir_.Path("s.db")}).exit_code, 0);
  ASSERT_EQ(RunPbdvr({"view", dir_.Path("s.db"), "--export", dir_.Path("s.html")}).exit_code, 0);
  EXPECT_TRUE(Exists(dir_.Path("s.html")));
  // The curve example's data lines (cli_examples_test runs every example as written).
  ASSERT_EQ(RunPbdvr({"synth", "ch4-exp3", "--seed", "1", "-o", dir_.Path("exp3")}).exit_code, 0);
  ASSERT_EQ(RunPbdvr({"nurbs", "fit", dir_.Path("exp3/demo.csv"), "--control-points", "8", "-o",
                      dir_.Path("curve.json")})
                .exit_code,
            0);
  EXPECT_EQ(RunPbdvr({"view", dir_.Path("curve.json"), "--export", dir_.Path("c.html")}).exit_code,
            0);
}

// GET over a plain socket; returns the status code (0 when the connection fails).
int HttpStatus(int port, const std::string& target, std::string* body = nullptr) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  ::inet_pton(AF_INET, "127.0.0.1", &addr.sin_addr);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    ::close(fd);
    return 0;
  }
  const std::string req =
      "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
  if (::send(fd, req.data(), req.size(), 0) < 0) return 0;
  std::string raw;
  char buf[65536];
  for (ssize_t n; (n = ::recv(fd, buf, sizeof(buf), 0)) > 0;)
    raw.append(buf, static_cast<size_t>(n));
  ::close(fd);
  if (body) *body = raw.substr(std::min(raw.size(), raw.find("\r\n\r\n") + 4));
  return raw.size() > 12 ? std::atoi(raw.c_str() + 9) : 0;
}

TEST_F(ViewCli, ServedModePrintsItsPortAndStopsOnSigterm) {
  const std::string db = Session();
  int out_pipe[2];
  ASSERT_EQ(::pipe(out_pipe), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::dup2(out_pipe[1], 1);
    ::close(out_pipe[0]);
    const int null = ::open("/dev/null", O_RDWR);
    ::dup2(null, 0);
    ::execl(PBDVR_BINARY, PBDVR_BINARY, "view", db.c_str(), "--port", "0", "--no-open", nullptr);
    ::_exit(127);
  }
  ::close(out_pipe[1]);
  // The first two lines: "... serving on port N" and the URL with the token.
  std::string text;
  char c;
  while (CountLines(text) < 2 && ::read(out_pipe[0], &c, 1) == 1) text.push_back(c);
  const size_t at = text.find("token=");
  ASSERT_NE(at, std::string::npos) << text;
  const std::string token = text.substr(at + 6, 32);
  const size_t p = text.find("port ");
  ASSERT_NE(p, std::string::npos);
  const int port = std::atoi(text.c_str() + p + 5);
  ASSERT_GT(port, 0);
  std::string body;
  EXPECT_EQ(HttpStatus(port, "/scene.json?token=" + token, &body), 200);
  EXPECT_EQ(nlohmann::json::parse(body)["format"], "pbdvr-view-scene");
  EXPECT_EQ(HttpStatus(port, "/scene.json"), 403);
  EXPECT_EQ(HttpStatus(port, "/../s.db?token=" + token), 404);
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 0);
  ::close(out_pipe[0]);
}

}  // namespace
}  // namespace pbdvr::testing

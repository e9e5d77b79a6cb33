// The viewer server's rules, checked with plain HTTP over POSIX sockets (not Beast) against a
// server on 127.0.0.1, port 0, in this process: only the page, its script and the scene are
// served; `..`, absolute and unnamed paths are 404; scene.json and the save endpoint need the
// token; a bad curve is refused with the file byte-identical; a good one is written as `pbdvr
// nurbs edit` writes it.

#include "pbdvr/viewer/server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/nurbs/curve_io.h"
#include "test_data.h"

namespace pbdvr::viewer {
namespace {

struct HttpReply {
  int status = 0;
  std::string body;
};

// One request on a fresh connection ("Connection: close"), the raw target as given.
HttpReply Http(int port, const std::string& method, const std::string& target,
               const std::string& body = "", const std::string& extra_headers = "") {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  inet_pton(AF_INET, "127.0.0.1", &addr.sin_addr);
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    close(fd);
    return {};
  }
  std::string req = method + " " + target +
                    " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n" + extra_headers;
  if (!body.empty() || method == "POST") {
    req +=
        "Content-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) + "\r\n";
  }
  req += "\r\n" + body;
  for (size_t sent = 0; sent < req.size();) {
    const ssize_t n = send(fd, req.data() + sent, req.size() - sent, 0);
    if (n <= 0) break;
    sent += static_cast<size_t>(n);
  }
  std::string raw;
  char buf[4096];
  for (ssize_t n; (n = recv(fd, buf, sizeof(buf), 0)) > 0;) raw.append(buf, static_cast<size_t>(n));
  close(fd);
  HttpReply r;
  if (raw.rfind("HTTP/1.1 ", 0) == 0) r.status = std::stoi(raw.substr(9, 3));
  const size_t head_end = raw.find("\r\n\r\n");
  if (head_end != std::string::npos) r.body = raw.substr(head_end + 4);
  return r;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

nurbs::Curve TestCurve() {
  return nurbs::Curve(
      3, {0, 0, 0, 0, 0.5, 1, 1, 1, 1},
      {{0.3, -0.2, 0.1}, {0.35, -0.1, 0.2}, {0.4, 0.0, 0.25}, {0.35, 0.1, 0.2}, {0.3, 0.2, 0.1}});
}

class ViewerServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::DataDir() + "/server_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::create_directories(dir_);
    curve_path_ = dir_ + "/curve.json";
    nurbs::WriteCurveJson(curve_path_, TestCurve());
    EditTarget target;
    target.curve_path = curve_path_;
    Json doc = {{"format", "pbdvr-view-scene"}, {"version", 1}, {"nodes", Json::array()}};
    server_ = std::make_unique<ViewerServer>(
        ServerOptions{"127.0.0.1", 0, ""},
        Bundle{"<html><script src=\"viewer.js\"></script><!--PBDVR_SCENE--></html>", "var x = 1;"},
        doc, target);
    server_->Start();
    port_ = server_->port();
    token_ = server_->token();
  }
  void TearDown() override { server_->Stop(); }

  std::string dir_, curve_path_, token_;
  int port_ = 0;
  std::unique_ptr<ViewerServer> server_;
};

TEST_F(ViewerServerTest, ServesThePageScriptAndSceneOnly) {
  ASSERT_GT(port_, 0);
  EXPECT_EQ(token_.size(), 32u);
  EXPECT_NE(server_->url().find("127.0.0.1:" + std::to_string(port_) + "/?token=" + token_),
            std::string::npos);
  const auto page = Http(port_, "GET", "/?token=" + token_);
  EXPECT_EQ(page.status, 200);
  EXPECT_NE(page.body.find("viewer.js"), std::string::npos);
  EXPECT_EQ(Http(port_, "GET", "/index.html").status, 200);
  EXPECT_EQ(Http(port_, "GET", "/viewer.js").body, "var x = 1;");
  const auto scene = Http(port_, "GET", "/scene.json?token=" + token_);
  ASSERT_EQ(scene.status, 200);
  EXPECT_EQ(Json::parse(scene.body)["format"], "pbdvr-view-scene");
}

TEST_F(ViewerServerTest, NotFoundOutsideTheBundle) {
  for (const std::string& t : std::vector<std::string>{
           "/../curve.json", "/..", "/%2e%2e/curve.json", "/viewer.js/../curve.json",
           "//etc/passwd", "/etc/passwd", "/curve.json", "/server_test", "/index.htm",
           "/scene.json/", "*", "http://127.0.0.1/scene.json", "/.%2e/x", "/a\\..\\b",
           curve_path_}) {
    const auto r = Http(port_, "GET", t + "?token=" + token_);
    EXPECT_TRUE(r.status == 404 || r.status == 400) << t << " -> " << r.status;
    EXPECT_EQ(r.body.find("control_points"), std::string::npos) << t;
  }
}

TEST_F(ViewerServerTest, TokenGuardsSceneAndWrites) {
  EXPECT_EQ(Http(port_, "GET", "/scene.json").status, 403);
  EXPECT_EQ(Http(port_, "GET", "/scene.json?token=" + std::string(32, '0')).status, 403);
  EXPECT_EQ(Http(port_, "GET", "/scene.json?token=").status, 403);
  const std::string before = Slurp(curve_path_);
  nurbs::Curve moved = TestCurve();
  moved.MoveControlPoint(2, {0, 0, 0.05});
  const std::string body = nurbs::CurveToJson(moved).dump();
  EXPECT_EQ(Http(port_, "POST", "/api/curve", body).status, 403);
  EXPECT_EQ(Http(port_, "POST", "/api/curve?token=" + token_.substr(1), body).status, 403);
  EXPECT_EQ(Http(port_, "POST", "/api/curve", body, "X-Pbdvr-Token: nope\r\n").status, 403);
  EXPECT_EQ(Slurp(curve_path_), before);
  // The page's save sends the token in a header as well.
  EXPECT_EQ(Http(port_, "POST", "/api/curve", body, "X-Pbdvr-Token: " + token_ + "\r\n").status,
            200);
  EXPECT_NE(Slurp(curve_path_), before);
}

TEST_F(ViewerServerTest, BadCurveRefusedFileUntouched) {
  const std::string before = Slurp(curve_path_);
  for (
      const std::string& body : std::vector<std::string>{
          "not json", "{}", R"({"degree": 3, "knots": [0, 1], "control_points": [[0,0,0]]})",
          R"({"degree": 1, "knots": [0,0,1,1], "control_points": [[0,0,0],[1,0,"x"]]})",
          R"({"degree": 1, "knots": [0,0,1,1], "control_points": [[0,0,0],[1,0,0]], "weights": [1, -1]})"}) {
    const auto r = Http(port_, "POST", "/api/curve?token=" + token_, body);
    EXPECT_EQ(r.status, 400) << body;
    const Json reply = Json::parse(r.body);
    ASSERT_TRUE(reply.contains("error")) << r.body;
    EXPECT_EQ(reply["error"].get<std::string>().find('\n'), std::string::npos);
    EXPECT_EQ(Slurp(curve_path_), before) << body;
  }
  EXPECT_EQ(Http(port_, "GET", "/api/curve?token=" + token_).status, 405);
  // Only the files of the folder as before: no temporary left behind.
  size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 1u);
}

TEST_F(ViewerServerTest, GoodCurveWrittenAsNurbsEditWritesIt) {
  nurbs::Curve moved = TestCurve();
  moved.MoveControlPoint(2, {0.01, -0.02, 0.05});
  const auto r =
      Http(port_, "POST", "/api/curve?token=" + token_, nurbs::CurveToJson(moved).dump());
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(Json::parse(r.body)["saved"], true);
  const nurbs::Curve back = nurbs::ReadCurveJson(curve_path_);
  ASSERT_EQ(back.num_control_points(), moved.num_control_points());
  for (int i = 0; i < back.num_control_points(); ++i) {
    EXPECT_EQ(back.control_points()[i], moved.control_points()[i]) << i;
  }
  // Byte for byte what `pbdvr nurbs edit` writes for the same edit of the same curve.
  const std::string original = dir_ + "/../server_original.json",
                    reference = dir_ + "/../server_reference.json";
  nurbs::WriteCurveJson(original, TestCurve());
  ASSERT_TRUE(
      testing::Pbdvr("nurbs edit " + original + " --move 2 0.01 -0.02 0.05 -o " + reference));
  EXPECT_EQ(Slurp(curve_path_), Slurp(reference));
  EXPECT_TRUE(testing::Pbdvr("nurbs info " + curve_path_));
}

TEST(ViewerServerCheck, SaveWithRobotReportsTheSimulation) {
  const std::string dir = testing::DataDir() + "/server_check";
  std::filesystem::create_directories(dir);
  EditTarget target;
  target.curve_path = dir + "/curve.json";
  target.robot = "puma560";
  target.simulate.base_x_m = -0.5;
  target.trajectory.sample_period_s = 0.1;
  nurbs::WriteCurveJson(target.curve_path, TestCurve());
  int status = 0;
  const Json reply = SaveCurve(target, nurbs::CurveToJson(TestCurve()).dump(), &status);
  ASSERT_EQ(status, 200);
  ASSERT_TRUE(reply.contains("check"));
  EXPECT_TRUE(reply["check"]["passed"].is_boolean());
  EXPECT_EQ(reply["check"]["robot"], "puma560");
  // A curve far outside the arm's reach fails, naming the waypoints.
  nurbs::Curve far(1, {0, 0, 1, 1}, {{3, 3, 3}, {3.5, 3, 3}});
  const Json bad = SaveCurve(target, nurbs::CurveToJson(far).dump(), &status);
  ASSERT_EQ(status, 200);
  EXPECT_FALSE(bad["check"]["passed"].get<bool>());
  EXPECT_GT(bad["check"]["failed_waypoints"].size(), 0u);
  EXPECT_EQ(bad["check"]["failed_waypoints"][0]["position_m"].size(), 3u);
}

}  // namespace
}  // namespace pbdvr::viewer

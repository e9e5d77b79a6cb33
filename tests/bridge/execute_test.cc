// pbdvr execute against pbdvr robot-server, both the built binary, on loopback.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "pbdvr/bridge/execute.h"
#include "pbdvr/core/json.h"
#include "testing/temp_dir.h"

extern char** environ;

namespace pbdvr::bridge {
namespace {
namespace fs = std::filesystem;

int RunCli(const std::vector<std::string>& args) {
  std::string cmd = std::string("cd ") + PBDVR_SOURCE_DIR + " && " + PBDVR_BINARY;
  for (const auto& a : args) cmd += " '" + a + "'";
  return WEXITSTATUS(std::system((cmd + " > /dev/null 2>&1 < /dev/null").c_str()));
}

// The server as a child process on a free port, stopped with SIGINT like Ctrl-C.
class ServerProcess {
 public:
  explicit ServerProcess(const std::string& dir, const std::string& time_scale = "1") {
    port_file_ = dir + "/port";
    fs::remove(port_file_);  // a previous server's
    std::vector<std::string> a = {
        PBDVR_BINARY, "robot-server",        "--simulated", "--robot",
        "puma560",    "--server.port",       "0",           "--server.port_file",
        port_file_,   "--server.time_scale", time_scale};
    std::vector<char*> argv;
    for (auto& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    EXPECT_EQ(posix_spawn(&pid_, PBDVR_BINARY, &fa, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&fa);
    for (int i = 0; i < 3000 && !fs::exists(port_file_); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::ifstream(port_file_) >> port_;
  }
  ~ServerProcess() {
    kill(pid_, SIGINT);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
  int port() const { return port_; }

 private:
  pid_t pid_ = -1;
  std::string port_file_;
  int port_ = 0;
};

// One session and program for the suite (synth and tasks are the slow part).
class Execute : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<pbdvr::testing::TempDir>();
    ASSERT_EQ(RunCli({"synth", "ch3-exp1", "--seed", "1", "-o", Path("c1.db")}), 0);
    ASSERT_EQ(RunCli({"tasks", Path("c1.db"), "--workspace", "datasets/scenes/ch3-exp1.json", "-o",
                      Path("program.json")}),
              0);
  }
  static void TearDownTestSuite() { dir_.reset(); }
  static std::string Path(const std::string& n) { return dir_->Path(n); }
  static std::unique_ptr<pbdvr::testing::TempDir> dir_;
};
std::unique_ptr<pbdvr::testing::TempDir> Execute::dir_;

TEST_F(Execute, TheRobotEndsWhereSimulateEnds) {
  ASSERT_EQ(RunCli({"simulate", Path("program.json"), "--robot", "puma560", "-o", Path("sim")}), 0);
  const Json joints = ReadJsonFile(Path("sim/joints.json"));
  ServerProcess server(dir_->dir(), "40");  // the program's ~2 minutes in a few seconds
  ASSERT_GT(server.port(), 0);
  const std::string at = "127.0.0.1:" + std::to_string(server.port());
  ASSERT_EQ(RunCli({"execute", Path("program.json"), "--robot", "puma560", "--robot-server", at}),
            0);
  BridgeClient c("127.0.0.1", server.port());
  const Json s = c.Request({{"op", "state"}});
  EXPECT_EQ(s["stopped_by"], "end");
  EXPECT_EQ(s["q"], joints["q"].back());
  EXPECT_GT(s["trajectories"].get<int>(), 1);
}

TEST_F(Execute, AProgramThatFailsSimulationIsNeverSent) {
  ServerProcess server(dir_->dir());
  const std::string at = "127.0.0.1:" + std::to_string(server.port());
  // The base 5 m away: nothing is reachable.
  EXPECT_EQ(RunCli({"execute", Path("program.json"), "--robot", "puma560", "--robot-server", at,
                    "--program.placement", "options", "--simulate.base_x_m", "5"}),
            1);
  BridgeClient c("127.0.0.1", server.port());
  EXPECT_EQ(c.Request({{"op", "state"}})["trajectories"], 0);
}

TEST_F(Execute, KillingTheClientStopsTheRobot) {
  ServerProcess server(dir_->dir());
  const std::string at = "127.0.0.1:" + std::to_string(server.port());
  pid_t client = fork();
  if (client == 0) {
    const std::string out = Path("client.log");
    freopen(out.c_str(), "w", stdout);
    execl(PBDVR_BINARY, PBDVR_BINARY, "execute", Path("program.json").c_str(), "--robot", "puma560",
          "--robot-server", at.c_str(), "--execute.speed_fraction", "0.02",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  BridgeClient c("127.0.0.1", server.port());
  Json s;
  for (int i = 0; i < 3000; ++i) {  // until the client's first motion runs
    s = c.Request({{"op", "state"}});
    if (s["moving"].get<bool>()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(s["moving"].get<bool>());
  kill(client, SIGKILL);
  waitpid(client, nullptr, 0);
  for (int i = 0; i < 3000 && s["moving"].get<bool>(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    s = c.Request({{"op", "state"}});
  }
  EXPECT_EQ(s["stopped_by"], "disconnect");
}

TEST_F(Execute, NoServerIsAClearError) {
  EXPECT_EQ(RunCli({"execute", Path("program.json"), "--robot-server", "127.0.0.1:1"}), 1);
  EXPECT_EQ(RunCli({"execute", Path("program.json"), "--robot-server", "nonsense"}), 1);
}

}  // namespace
}  // namespace pbdvr::bridge

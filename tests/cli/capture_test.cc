// End-to-end: pbdvr emulate, capture and calibrate glove as separate processes talking over
// pseudo-terminals, including a capture killed with SIGKILL and one that runs out of space.

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <regex>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include "cli_util.h"
#include "pbdvr/core/json.h"

namespace pbdvr::testing {
namespace {

// A pbdvr child running in the background (stdin /dev/null, output to files in `dir`).
class Child {
 public:
  Child(const std::vector<std::string>& args, const std::string& dir, const std::string& name,
        rlim_t file_size_limit = 0)
      : out_(dir + "/" + name + ".out"), err_(dir + "/" + name + ".err") {
    pid_ = ::fork();
    if (pid_ == 0) {
      if (file_size_limit) {
        rlimit lim{file_size_limit, file_size_limit};
        ::setrlimit(RLIMIT_FSIZE, &lim);
      }
      const int in = ::open("/dev/null", O_RDONLY);
      const int out = ::open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err = ::open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(in, 0);
      ::dup2(out, 1);
      ::dup2(err, 2);
      std::vector<std::string> copy = args;
      std::string bin = PBDVR_BINARY;
      std::vector<char*> argv{bin.data()};
      for (auto& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(bin.c_str(), argv.data());
      ::_exit(127);
    }
  }
  ~Child() {
    if (pid_ > 0 && !done_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  void Signal(int sig) { ::kill(pid_, sig); }
  // Exit code (128 + signal when killed).
  int Wait() {
    int status = 0;
    ::waitpid(pid_, &status, 0);
    done_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  std::string out() const { return ReadText(out_); }
  std::string err() const { return ReadText(err_); }

 private:
  pid_t pid_ = -1;
  bool done_ = false;
  std::string out_, err_;
};

bool WaitForPath(const std::string& path, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (::access(path.c_str(), F_OK) == 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

double InfoDuration(const std::string& session) {
  const RunResult info = RunPbdvr({"info", session});
  std::smatch m;
  static const std::regex re("duration +([0-9.]+) s");
  if (!std::regex_search(info.out, m, re)) return -1;
  return std::stod(m[1]);
}

class CaptureCli : public ::testing::Test {
 protected:
  void StartEmulators(std::vector<std::string> glove_extra = {},
                      std::vector<std::string> tracker_extra = {}) {
    std::vector<std::string> g = {"emulate", "cyberglove", "--link", dir_.Path("glove")};
    g.insert(g.end(), glove_extra.begin(), glove_extra.end());
    std::vector<std::string> t = {"emulate", "fastrak", "--link", dir_.Path("tracker")};
    t.insert(t.end(), tracker_extra.begin(), tracker_extra.end());
    glove_ = std::make_unique<Child>(g, dir_.dir(), "glove-emu");
    tracker_ = std::make_unique<Child>(t, dir_.dir(), "tracker-emu");
    ASSERT_TRUE(WaitForPath(dir_.Path("glove"), 10)) << glove_->err();
    ASSERT_TRUE(WaitForPath(dir_.Path("tracker"), 10)) << tracker_->err();
  }
  std::vector<std::string> CaptureArgs(const std::string& out) {
    // The emulators answer within microseconds, but under ctest -j2 on a loaded 2-core host
    // their thread can wait past the 0.5 s a real glove gets (CI saw it once): give them 5 s.
    return {
        "capture", "--glove", dir_.Path("glove"),        "--tracker", dir_.Path("tracker"),
        "-o",      out,       "--glove.reply_timeout_s", "5",         "--tracker.reply_timeout_s",
        "5"};
  }
  TempDir dir_;
  std::unique_ptr<Child> glove_, tracker_;
};

TEST_F(CaptureCli, EmulateCaptureValidate) {
  StartEmulators({"--sensors", "18", "--variant", "ack3", "--variant", "caret-stop"},
                 {"--stations", "2"});
  auto args = CaptureArgs(dir_.Path("s.db"));
  args.insert(args.end(), {"--stations", "2", "--glove-sensors", "18", "--duration", "1",
                           "--subject", "anna", "--tracker.format", "binary"});
  const RunResult r = RunPbdvr(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("captured"), std::string::npos);
  EXPECT_NE(r.out.find("glove"), std::string::npos);
  const RunResult v = RunPbdvr({"validate", dir_.Path("s.db")});
  EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
  const RunResult info = RunPbdvr({"info", dir_.Path("s.db")});
  EXPECT_NE(info.out.find("CyberGlove 18"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("station 2"), std::string::npos) << info.out;
  glove_->Signal(SIGTERM);
  tracker_->Signal(SIGTERM);
  EXPECT_EQ(glove_->Wait(), 0);
  EXPECT_EQ(tracker_->Wait(), 0);
  EXPECT_NE(tracker_->out().find("sent"), std::string::npos);
  EXPECT_EQ(tracker_->out().find("forbidden"), std::string::npos);  // never W or Ctrl-K
  EXPECT_FALSE(Exists(dir_.Path("glove")));                         // the emulator removes its link

  // The session replays through a new emulator and records again.
  Child replay(
      {"emulate", "cyberglove", "--link", dir_.Path("replay"), "--replay", dir_.Path("s.db")},
      dir_.dir(), "replay");
  ASSERT_TRUE(WaitForPath(dir_.Path("replay"), 10));
  const RunResult again = RunPbdvr({"capture", "--glove", dir_.Path("replay"), "--duration", "0.5",
                                    "--glove-sensors", "18", "-o", dir_.Path("r.db")});
  EXPECT_EQ(again.exit_code, 0) << again.err;
}

TEST_F(CaptureCli, RefusesWithOneLineAndLeavesNothing) {
  StartEmulators({"--glove-unplugged"});
  WriteText(dir_.Path("old.db"), "precious");
  RunResult r = RunPbdvr(CaptureArgs(dir_.Path("old.db")));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("already exists"), std::string::npos) << r.err;
  EXPECT_EQ(ReadText(dir_.Path("old.db")), "precious");

  r = RunPbdvr(CaptureArgs(dir_.Path("s.db")));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("glove on " + dir_.Path("glove")), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not connected"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(Exists(dir_.Path("s.db")));

  r = RunPbdvr({"capture", "--glove", dir_.Path("nothing"), "-o", dir_.Path("s.db")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("cannot open serial port"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(dir_.Path("s.db")));

  r = RunPbdvr(
      {"capture", "--tracker", dir_.Path("tracker"), "--stations", "2", "-o", dir_.Path("s.db")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("station 2 is not active"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(dir_.Path("s.db")));

  // Usage errors exit 2.
  EXPECT_EQ(RunPbdvr({"capture", "-o", dir_.Path("s.db")}).exit_code, 2);
  EXPECT_EQ(RunPbdvr({"capture", "--tracker", dir_.Path("tracker"), "--stations", "9", "-o",
                      dir_.Path("s.db")})
                .exit_code,
            2);
  EXPECT_EQ(
      RunPbdvr({"emulate", "cyberglove", "--link", dir_.Path("x"), "--sensors", "20"}).exit_code,
      2);
  EXPECT_EQ(
      RunPbdvr({"emulate", "cyberglove", "--link", dir_.Path("x"), "--variant", "odd"}).exit_code,
      2);
  // A bad calibration file names the file and the field.
  WriteText(
      dir_.Path("c.json"),
      R"({"format":"pbdvr-glove-calibration","version":1,"sensors":22,"offset":[1],"gain":[1]})");
  r = RunPbdvr({"capture", "--glove", dir_.Path("glove"), "--calibration", dir_.Path("c.json"),
                "-o", dir_.Path("s.db")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("c.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("offset"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(dir_.Path("s.db")));
  for (const auto& name : ListDir(dir_.dir())) {
    EXPECT_NE(name.rfind("s.db", 0), 0u) << name;  // no session, WAL or temporary left
  }
}

TEST_F(CaptureCli, KilledWithSigkillLeavesAValidFile) {
  StartEmulators();
  Child capture(CaptureArgs(dir_.Path("s.db")), dir_.dir(), "capture");
  ASSERT_TRUE(WaitForPath(dir_.Path("s.db"), 15)) << capture.err();
  // Read the file while the capture writes it (as any reader may) until it holds over a
  // second, then kill: everything committed before the kill must be there after it. Counted in
  // the file, not slept for: a loaded machine records less in the same wall-clock time.
  double committed_s = -1;
  for (int i = 0; i < 300 && committed_s <= 1.0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    committed_s = InfoDuration(dir_.Path("s.db"));
  }
  ASSERT_GT(committed_s, 1.0) << capture.err();
  capture.Signal(SIGKILL);
  EXPECT_EQ(capture.Wait(), 128 + SIGKILL);
  const RunResult v = RunPbdvr({"validate", dir_.Path("s.db")});
  EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
  EXPECT_GE(InfoDuration(dir_.Path("s.db")), committed_s);
}

TEST_F(CaptureCli, StopsOnSigtermAndRecordsAnUnpluggedDevice) {
  StartEmulators({}, {"--unplug-at", "1.0"});
  auto args = CaptureArgs(dir_.Path("s.db"));
  args.insert(args.end(), {"--capture.watchdog_s", "0.5"});
  Child capture(args, dir_.dir(), "capture");
  ASSERT_TRUE(WaitForPath(dir_.Path("s.db"), 15)) << capture.err();
  std::this_thread::sleep_for(std::chrono::milliseconds(2000));
  capture.Signal(SIGTERM);
  EXPECT_EQ(capture.Wait(), 0) << capture.err();
  // The unplugged tracker's gap at least; on a loaded machine the emulators may also stall past
  // the gap threshold, and such an outage is a gap too (the file must list what validate flags).
  std::smatch gaps;
  const std::string out = capture.out();
  ASSERT_TRUE(std::regex_search(out, gaps, std::regex("; ([0-9]+) gaps"))) << out;
  EXPECT_GE(std::stoi(gaps[1]), 1) << out;
  const RunResult info = RunPbdvr({"info", dir_.Path("s.db")});
  EXPECT_NE(info.out.find("disconnect"), std::string::npos) << info.out;
  EXPECT_EQ(RunPbdvr({"validate", dir_.Path("s.db")}).exit_code, 0);
}

TEST_F(CaptureCli, DiskFullGivesAClearMessageAndAValidFile) {
  // RLIMIT_FSIZE stands in for a full disk: writes past 256 KiB fail (EFBIG), as on a full
  // file system, without needing a small tmpfs or a loop device.
  StartEmulators();
  auto args = CaptureArgs(dir_.Path("s.db"));
  args.insert(args.end(), {"--duration", "30"});
  Child capture(args, dir_.dir(), "capture", 256 * 1024);
  const int code = capture.Wait();
  EXPECT_EQ(code, 1) << capture.err();
  const std::string err = capture.err();
  EXPECT_TRUE(err.find("disk full") != std::string::npos ||
              err.find("I/O error") != std::string::npos)
      << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  const RunResult v = RunPbdvr({"validate", dir_.Path("s.db")});
  EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
  EXPECT_GT(InfoDuration(dir_.Path("s.db")), 0.1);
}

TEST_F(CaptureCli, CalibrateGlove) {
  StartEmulators();
  RunResult r = RunPbdvr({"calibrate", "glove", "--glove", dir_.Path("glove"), "-o",
                          dir_.Path("c.json"), "--calibrate.settle_s", "0.05", "--calibrate.hold_s",
                          "0.2", "--calibrate.min_raw_range", "0"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("fitted 22 sensors from 6 postures"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("posture 1/6 'flat'"), std::string::npos) << r.err;
  const std::string json = ReadText(dir_.Path("c.json"));
  EXPECT_NE(json.find("pbdvr-glove-calibration"), std::string::npos);
  // The file is accepted by capture.
  r = RunPbdvr({"capture", "--glove", dir_.Path("glove"), "--calibration", dir_.Path("c.json"),
                "--duration", "0.3", "-o", dir_.Path("s.db")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // Existing output without --overwrite.
  r = RunPbdvr({"calibrate", "glove", "--glove", dir_.Path("glove"), "-o", dir_.Path("c.json")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("already exists"), std::string::npos);
}

// The capture flow rehearsed without hardware (README "Rehearse a capture"): a thesis session
// replayed through both emulators, the glove calibrated against the emulator holding the
// calibration postures, the tracker registered from point pairs, then captured with the scene
// and the registration: the recognised program is the original session's.
TEST_F(CaptureCli, RehearsalThroughTheEmulatorsGivesTheOriginalProgram) {
  const std::string orig = dir_.Path("orig.db");
  ASSERT_EQ(RunPbdvr({"synth", "ch3-exp2", "--seed", "1", "-o", orig}).exit_code, 0);
  RunResult r = RunPbdvr({"tasks", orig, "-o", dir_.Path("orig.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;

  {  // calibrate glove: settle 0.5 s + hold 1.0 s per posture = the emulator's 1.5 s default
    Child postures(
        {"emulate", "cyberglove", "--link", dir_.Path("cal"), "--replay", orig, "--postures"},
        dir_.dir(), "postures");
    ASSERT_TRUE(WaitForPath(dir_.Path("cal"), 10)) << postures.err();
    r = RunPbdvr({"calibrate", "glove", "--glove", dir_.Path("cal"), "-o", dir_.Path("cal.json")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  // The fit recovers the replayed session's calibration to the raw byte's quantisation.
  const Json cal = ReadJsonFile(dir_.Path("cal.json"));
  // Read with the sqlite3 shell, independently of pbdvr's session reader.
  std::string rows;
  {
    const std::string command =
        "sqlite3 '" + orig + "' 'select offset, gain from calibration order by sensor'";
    FILE* pipe = ::popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    char buf[256];
    while (std::fgets(buf, sizeof buf, pipe)) rows += buf;
    ASSERT_EQ(::pclose(pipe), 0) << command;
  }
  std::istringstream lines(rows);
  std::string line;
  size_t sensor = 0;
  while (std::getline(lines, line)) {
    const double offset = std::stod(line.substr(0, line.find('|')));
    const double gain = std::stod(line.substr(line.find('|') + 1));
    ASSERT_LT(sensor, cal["offset"].size());
    EXPECT_NEAR(cal["offset"][sensor].get<double>(), offset, 1.0) << "sensor " << sensor;
    EXPECT_NEAR(cal["gain"][sensor].get<double>(), gain, 0.05 * std::abs(gain))
        << "sensor " << sensor;
    ++sensor;
  }
  EXPECT_EQ(sensor, 22u);

  ASSERT_EQ(RunPbdvr({"synth", "registration-pairs", "--from", orig, "-o", dir_.Path("pairs.csv")})
                .exit_code,
            0);
  r = RunPbdvr({"calibrate", "registration", dir_.Path("pairs.csv"), "-o", dir_.Path("reg.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;

  StartEmulators({"--replay", orig}, {"--replay", orig});
  // A little shorter than the session, so that the loop of the replay does not start again.
  const double duration_s = InfoDuration(orig) - 0.2;
  ASSERT_GT(duration_s, 10);
  auto args = CaptureArgs(dir_.Path("cap.db"));
  args.insert(args.end(),
              {"--calibration", dir_.Path("cal.json"), "--registration", dir_.Path("reg.json"),
               "--scene", std::string(PBDVR_SOURCE_DIR) + "/datasets/scenes/ch3-exp2.json",
               "--duration", std::to_string(duration_s)});
  r = RunPbdvr(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunPbdvr({"tasks", dir_.Path("cap.db"), "-o", dir_.Path("cap.json")});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;

  // Same tasks, same basic tasks, the same targets to a centimetre and a few degrees.
  const Json want = ReadJsonFile(dir_.Path("orig.json"))["tasks"];
  const Json got = ReadJsonFile(dir_.Path("cap.json"))["tasks"];
  ASSERT_EQ(got.size(), want.size()) << ReadText(dir_.Path("cap.txt"));
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(got[i]["type"], want[i]["type"]) << "task " << i;
    EXPECT_EQ(got[i]["object"], want[i]["object"]) << "task " << i;
    EXPECT_EQ(got[i]["target"], want[i]["target"]) << "task " << i;
    const Json& wb = want[i]["basic_tasks"];
    const Json& gb = got[i]["basic_tasks"];
    ASSERT_EQ(gb.size(), wb.size()) << "task " << i;
    for (size_t k = 0; k < wb.size(); ++k) {
      EXPECT_EQ(gb[k]["op"], wb[k]["op"]) << "task " << i << " step " << k;
      for (const char* key : {"x_m", "y_m", "z_m"}) {
        if (wb[k].contains(key)) {
          EXPECT_NEAR(gb[k][key].get<double>(), wb[k][key].get<double>(), 0.01)
              << "task " << i << " step " << k << " " << key;
        }
      }
      if (wb[k].contains("yaw_rad")) {
        EXPECT_NEAR(gb[k]["yaw_rad"].get<double>(), wb[k]["yaw_rad"].get<double>(), 0.1)
            << "task " << i << " step " << k;
      }
    }
  }
}

// Rows of `sql` from the sqlite3 shell (independent of pbdvr's reader).
std::vector<std::string> SqlRows(const std::string& db, const std::string& sql) {
  const std::string command = "sqlite3 '" + db + "' \"" + sql + "\"";
  std::vector<std::string> rows;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return rows;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe)) {
    std::string line = buf;
    if (!line.empty() && line.back() == '\n') line.pop_back();
    rows.push_back(line);
  }
  ::pclose(pipe);
  return rows;
}

// Rows of a trials CSV (`fixtures trials`) as column -> value, the label columns included.
std::vector<std::map<std::string, std::string>> TrialRows(const std::string& csv) {
  std::istringstream in(ReadText(csv));
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  const auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::stringstream ss(l);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    return f;
  };
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header.empty()) {
      header = split(line);
      continue;
    }
    const auto f = split(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < f.size(); ++i) row[header[i]] = f[i];
    rows.push_back(row);
  }
  return rows;
}

// The chapter 6 task through the whole rig: a ch6-devices session (glove and tracker samples of
// two peg-in-hole attempts, with the events the demonstration environment finds in them)
// replayed by the emulators into `capture --fixtures`, which computes grasps, poses and trial
// events online and writes them with the samples. `fixtures trials` on the captured file gives
// the original's trials: same count, outcomes and condition, and times within one tracker plus
// one glove sample interval of the captured streams (each end of an attempt is decided at a
// tracker frame from the newest glove sample, and the replay is re-timed by its arrival: 15 ms
// on an idle machine, more where a loaded host stalls the emulators).
TEST_F(CaptureCli, FixturesRehearsalGivesTheOriginalTrials) {
  const std::string orig = dir_.Path("orig.db");
  // Seed 2: aid sound, an error then a success, 14 s.
  RunResult r = RunPbdvr({"synth", "ch6-devices", "--seed", "2", "--subject", "s01", "-o", orig});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunPbdvr({"fixtures", "trials", orig, "-o", dir_.Path("orig.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto want = TrialRows(dir_.Path("orig.csv"));
  ASSERT_EQ(want.size(), 2u) << ReadText(dir_.Path("orig.csv"));

  StartEmulators({"--replay", orig}, {"--replay", orig});
  const double duration_s = InfoDuration(orig) - 0.2;
  ASSERT_GT(duration_s, 5);
  auto args = CaptureArgs(dir_.Path("cap.db"));
  args.insert(args.end(),
              {"--scene", std::string(PBDVR_SOURCE_DIR) + "/datasets/scenes/ch6-peg-in-hole.json",
               "--subject", "s01", "--fixtures", want[0].at("fixture"), "--duration",
               std::to_string(duration_s)});
  r = RunPbdvr(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("fixtures: 2 attempts"), std::string::npos) << r.out;
  r = RunPbdvr({"validate", dir_.Path("cap.db")});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  r = RunPbdvr({"fixtures", "trials", dir_.Path("cap.db"), "-o", dir_.Path("cap.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto got = TrialRows(dir_.Path("cap.csv"));
  double tolerance_s = 0;
  for (const char* table : {"tracker_samples", "glove_samples"}) {
    const auto rows = SqlRows(dir_.Path("cap.db"),
                              std::string("select max(d) from (select t_ns - lag(t_ns) over (order "
                                          "by t_ns) as d from ") +
                                  table + ")");
    ASSERT_EQ(rows.size(), 1u) << table;
    tolerance_s += std::stod(rows[0]) * 1e-9;
  }
  ASSERT_EQ(got.size(), want.size()) << ReadText(dir_.Path("cap.csv"));
  for (size_t i = 0; i < want.size(); ++i) {
    for (const char* column : {"experiment", "subject", "id", "fixture", "attempt", "success"}) {
      EXPECT_EQ(got[i].at(column), want[i].at(column)) << "attempt " << i << " " << column;
    }
    // The emulators pace their streams by the wall clock, so a loaded host stretches the
    // captured timeline as a whole (2.5% seen under ctest -j2) besides its largest gaps: the
    // completion times get 10% on top of the gaps. The exact equality of the online and the
    // offline trial events is LiveState.FixtureTrialsOnlineAreTheOfflineOnes (viewer_test).
    const double want_s = std::stod(want[i].at("time_s"));
    EXPECT_NEAR(std::stod(got[i].at("time_s")), want_s, tolerance_s + 0.1 * want_s)
        << "attempt " << i;
  }
}

// `capture --view` over a replayed thesis session: a WebSocket client gets the live document's
// socket, pose frames and the online grasp and release events, which are the events `pbdvr
// grasping --recompute` finds on the captured file (same count, kinds and objects; times within
// a frame: the same samples, so in practice equal). The file holds the samples a capture
// without --view holds (tests/capture/capture_tap_test.cc checks that by content).
TEST_F(CaptureCli, LiveViewGraspsAreTheOfflineGraspsOfTheCapturedFile) {
  namespace asio = boost::asio;
  namespace beast = boost::beast;
  const std::string orig = dir_.Path("orig.db");
  ASSERT_EQ(RunPbdvr({"synth", "ch3-exp2", "--seed", "1", "-o", orig}).exit_code, 0);
  ASSERT_EQ(RunPbdvr({"synth", "registration-pairs", "--from", orig, "-o", dir_.Path("pairs.csv")})
                .exit_code,
            0);
  ASSERT_EQ(
      RunPbdvr({"calibrate", "registration", dir_.Path("pairs.csv"), "-o", dir_.Path("reg.json")})
          .exit_code,
      0);
  // The replayed session's own glove calibration, so that the hand closes on the objects.
  Json cal = {{"format", "pbdvr-glove-calibration"},
              {"version", 1},
              {"sensors", 22},
              {"right_handed", true},
              {"offset", Json::array()},
              {"gain", Json::array()}};
  for (const auto& row : SqlRows(orig, "select offset, gain from calibration order by sensor")) {
    cal["offset"].push_back(std::stod(row.substr(0, row.find('|'))));
    cal["gain"].push_back(std::stod(row.substr(row.find('|') + 1)));
  }
  ASSERT_EQ(cal["offset"].size(), 22u);
  WriteText(dir_.Path("cal.json"), cal.dump());
  StartEmulators({"--replay", orig}, {"--replay", orig});
  // The first 8 s: the cylinder is grasped at 2.4 s and released at 5.9 s.
  const double duration_s = 8;
  auto args = CaptureArgs(dir_.Path("cap.db"));
  args.insert(args.end(),
              {"--calibration", dir_.Path("cal.json"), "--registration", dir_.Path("reg.json"),
               "--scene", std::string(PBDVR_SOURCE_DIR) + "/datasets/scenes/ch3-exp2.json",
               "--duration", std::to_string(duration_s), "--view", "--no-open"});
  Child capture(args, dir_.dir(), "capture");
  // The URL (with its token) is printed before the devices start.
  std::smatch m;
  static const std::regex url_re("http://127\\.0\\.0\\.1:([0-9]+)/\\?token=([0-9a-f]+)");
  std::string out;
  for (int i = 0; i < 300 && !std::regex_search(out, m, url_re); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    out = ReadText(dir_.Path("capture.out"));
  }
  ASSERT_TRUE(std::regex_search(out, m, url_re)) << out << ReadText(dir_.Path("capture.err"));
  const std::string port = m[1], token = m[2];
  asio::io_context io;
  beast::websocket::stream<asio::ip::tcp::socket> ws(io);
  asio::ip::tcp::resolver resolver(io);
  asio::connect(ws.next_layer(), resolver.resolve("127.0.0.1", port));
  ws.handshake("127.0.0.1", "/live?token=" + token);
  std::vector<Json> events;
  int frames = 0, statuses = 0;
  bool hand_moved = false;
  while (true) {
    beast::flat_buffer b;
    beast::error_code ec;
    ws.read(b, ec);
    if (ec) break;  // the capture ended and closed the server
    const Json msg = Json::parse(beast::buffers_to_string(b.data()));
    if (msg["type"] == "event") events.push_back(msg);
    if (msg["type"] == "status") ++statuses;
    if (msg["type"] == "frame") {
      ++frames;
      hand_moved = hand_moved || msg["poses"].contains("hand/palm");
      // Acknowledge as the page does, so that the capture reports a latency.
      ws.write(asio::buffer(Json({{"type", "ack"},
                                  {"seq", msg["seq"]},
                                  {"arrival_unix_ms", msg["arrival_unix_ms"]},
                                  {"drawn_unix_ms", msg["arrival_unix_ms"].get<double>()}})
                                .dump()),
               ec);
    }
  }
  ASSERT_EQ(capture.Wait(), 0) << ReadText(dir_.Path("capture.err"));
  out = ReadText(dir_.Path("capture.out"));
  EXPECT_NE(out.find("live view: "), std::string::npos) << out;
  EXPECT_NE(out.find("latency from sample arrival"), std::string::npos) << out;
  EXPECT_GT(frames, 100);
  EXPECT_GT(statuses, 3);
  EXPECT_TRUE(hand_moved);

  const RunResult g =
      RunPbdvr({"grasping", dir_.Path("cap.db"), "--recompute", "-o", dir_.Path("g.db")});
  ASSERT_EQ(g.exit_code, 0) << g.err;
  const auto rows = SqlRows(
      dir_.Path("g.db"),
      "select t_ns, kind, object from events where kind in ('grasp','release') order by rowid");
  ASSERT_GE(rows.size(), 2u);
  ASSERT_EQ(events.size(), rows.size()) << out;
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto a = rows[i].find('|'), b = rows[i].find('|', a + 1);
    const double t_s = std::stod(rows[i].substr(0, a)) * 1e-9;
    EXPECT_EQ(events[i]["kind"], rows[i].substr(a + 1, b - a - 1)) << i;
    EXPECT_EQ(events[i]["object"], rows[i].substr(b + 1)) << i;
    EXPECT_NEAR(events[i]["t_s"].get<double>(), t_s, 1.0 / 60) << i;
  }
  // The live environment wrote the same grasps and releases into the session itself.
  EXPECT_EQ(SqlRows(dir_.Path("cap.db"),
                    "select t_ns, kind, object from events where kind in ('grasp','release') "
                    "order by rowid"),
            rows);
}

}  // namespace
}  // namespace pbdvr::testing

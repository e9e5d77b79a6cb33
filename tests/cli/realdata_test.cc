// End-to-end: real users' data in. Units and column names of positions, the plausibility check,
// folders and manifests of sessions, many files in info and validate, and inputs that are not
// regular files (FIFO, device, folder).

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "cli_util.h"

namespace pbdvr::testing {
namespace {
namespace fs = std::filesystem;

// Four demonstrations along two routes (two clusters), 120 samples at 50 Hz, positions times
// `per_metre` with 17 significant digits: the same numbers in every unit.
std::string Routes(double per_metre, const std::string& header = "demo,t,x,y,z") {
  std::string s = header + "\n";
  for (int d = 0; d < 4; ++d) {
    for (int k = 0; k < 120; ++k) {
      const double u = k / 119.0, side = d < 2 ? 1.0 : -1.0;
      const double x = 0.2 + 0.4 * u, y = side * 0.15 * std::sin(M_PI * u) + 0.004 * d;
      const double z = 0.1 + 0.05 * std::sin(M_PI * u) + 0.002 * d * u;
      s += fmt::format("{},{},{:.17g},{:.17g},{:.17g}\n", d, 0.02 * k, x * per_metre, y * per_metre,
                       z * per_metre);
    }
  }
  return s;
}

// Every number in `text`, in order.
std::vector<double> Numbers(const std::string& text) {
  static const std::regex kNumber(R"([-+]?[0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)");
  std::vector<double> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), kNumber);
       it != std::sregex_iterator(); ++it) {
    out.push_back(std::stod(it->str()));
  }
  return out;
}

void ExpectSameNumbers(const std::string& a, const std::string& b, double tolerance) {
  const auto x = Numbers(a), y = Numbers(b);
  ASSERT_EQ(x.size(), y.size()) << a << "\n---\n" << b;
  for (size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(x[i], y[i], tolerance) << "number " << i;
}

TEST(RealDataCli, MetresCentimetresAndMillimetresGiveTheSameClustersAndCurves) {
  TempDir t;
  WriteText(t.Path("m.csv"), Routes(1));
  WriteText(t.Path("cm.csv"), Routes(100));
  WriteText(t.Path("mm.csv"), Routes(1000, "trial,time,px,py,pz"));
  const std::vector<std::vector<std::string>> reads = {
      {t.Path("m.csv")},
      {t.Path("cm.csv"), "--units", "cm"},
      {t.Path("mm.csv"), "--units", "mm", "--columns", "demo=trial,t=time,x=px,y=py,z=pz"}};
  std::vector<std::string> clusters, linkage, curves;
  for (size_t i = 0; i < reads.size(); ++i) {
    std::vector<std::string> cluster = {"cluster"};
    cluster.insert(cluster.end(), reads[i].begin(), reads[i].end());
    for (const char* a : {"--num-clusters", "2", "-o"}) cluster.push_back(a);
    cluster.push_back(t.Path(fmt::format("c{}.csv", i)));
    cluster.push_back("--linkage");
    cluster.push_back(t.Path(fmt::format("z{}.csv", i)));
    auto r = RunPbdvr(cluster);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    clusters.push_back(ReadText(t.Path(fmt::format("c{}.csv", i))));
    linkage.push_back(ReadText(t.Path(fmt::format("z{}.csv", i))));
    std::vector<std::string> fit = {"nurbs", "fit"};
    fit.insert(fit.end(), reads[i].begin(), reads[i].end());
    for (const char* a :
         {"--method", "lsq", "--control-points", "9", "--order", "arclength", "-o"}) {
      fit.push_back(a);
    }
    fit.push_back(t.Path(fmt::format("curve{}.json", i)));
    r = RunPbdvr(fit);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    curves.push_back(ReadText(t.Path(fmt::format("curve{}.json", i))));
  }
  EXPECT_EQ(clusters[0], "demo,cluster\n0,1\n1,1\n2,2\n3,2\n");
  for (size_t i = 1; i < reads.size(); ++i) {
    SCOPED_TRACE(reads[i][0]);
    EXPECT_EQ(clusters[i], clusters[0]);
    ExpectSameNumbers(linkage[i], linkage[0], 1e-9);
    ExpectSameNumbers(curves[i], curves[0], 1e-9);
  }
}

TEST(RealDataCli, MillimetresWithoutUnitsAreRefusedWithTheHint) {
  TempDir t;
  WriteText(t.Path("mm.csv"), Routes(1000));
  const std::vector<std::vector<std::string>> commands = {
      {"learn", t.Path("mm.csv"), "-o", t.Path("out")},
      {"cluster", t.Path("mm.csv"), "-o", t.Path("out.csv")},
      {"demos", t.Path("mm.csv"), "-o", t.Path("out.csv")},
      {"import", t.Path("mm.csv"), "-o", t.Path("out.db")},
      {"nurbs", "fit", t.Path("mm.csv"), "--method", "lsq", "--control-points", "8", "-o",
       t.Path("out.json")},
  };
  for (const auto& c : commands) {
    SCOPED_TRACE(c[0]);
    const auto r = RunPbdvr(c);
    ExpectOneLineError(r, 1, "mm.csv: positions span");
    EXPECT_NE(r.err.find("are they millimetres? use --units mm"), std::string::npos) << r.err;
    EXPECT_EQ(ListDir(t.dir()), std::vector<std::string>{"mm.csv"});
  }
  auto r = RunPbdvr({"demos", t.Path("mm.csv"), "--units", "mm", "-o", t.Path("d.csv")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r = RunPbdvr({"demos", t.Path("mm.csv"), "--no-plausibility-check", "-o", t.Path("raw.csv")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r = RunPbdvr({"demos", t.Path("mm.csv"), "--units", "km", "-o", t.Path("x.csv")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  WriteText(t.Path("cfg.toml"), "[input]\nunits = \"mm\"\n");
  r = RunPbdvr({"demos", t.Path("mm.csv"), "--config", t.Path("cfg.toml"), "-o", t.Path("c.csv")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadText(t.Path("c.csv")), ReadText(t.Path("d.csv")));
}

class SessionsCli : public ::testing::Test {
 protected:
  // Twenty synthetic sessions (thesis experiment 1, one demonstration each, seeds 1..20).
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    fs::create_directories(dir_->Path("sessions"));
    for (int i = 1; i <= 20; ++i) {
      const std::string name = fmt::format("s{:02d}.db", i);
      const auto r = RunPbdvr(
          {"synth", "ch4-exp1", "--seed", std::to_string(i), "-o", dir_->Path("sessions/" + name)});
      ASSERT_EQ(r.exit_code, 0) << r.err;
      files_.push_back(dir_->Path("sessions/" + name));
    }
  }
  static void TearDownTestSuite() { delete dir_; }
  static TempDir* dir_;
  static std::vector<std::string> files_;
};
TempDir* SessionsCli::dir_ = nullptr;
std::vector<std::string> SessionsCli::files_;

TEST_F(SessionsCli, AFolderLearnsWhatItsFilesListedLearn) {
  TempDir t;
  std::vector<std::string> listed = {"learn"};
  listed.insert(listed.end(), files_.begin(), files_.end());
  for (const char* a :
       {"--num-clusters", "2", "--select.num_selected", "3", "--hmm.states", "4", "-o"})
    listed.push_back(a);
  listed.push_back(t.Path("listed"));
  auto r = RunPbdvr(listed);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunPbdvr({"learn", dir_->Path("sessions"), "--num-clusters", "2", "--select.num_selected",
                "3", "--hmm.states", "4", "-o", t.Path("folder")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> names = ListDir(t.Path("listed"));
  EXPECT_EQ(ListDir(t.Path("folder")), names);
  EXPECT_GE(names.size(), 8u);
  for (const auto& f : names) {
    if (f == "config.toml") continue;  // holds the command line
    EXPECT_EQ(ReadText(t.Path("folder/" + f)), ReadText(t.Path("listed/" + f))) << f;
  }
  EXPECT_EQ(CountLines(ReadText(t.Path("folder/clusters.csv"))), 21);
  // A quoted glob pattern is the same list again.
  r = RunPbdvr(
      {"cluster", dir_->Path("sessions/s*.db"), "--num-clusters", "2", "-o", t.Path("glob.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadText(t.Path("glob.csv")), ReadText(t.Path("folder/clusters.csv")));
}

TEST_F(SessionsCli, ManifestColumnsReachTheOutputTables) {
  TempDir t;
  std::string manifest = "path,subject,condition\n";
  for (int i = 0; i < 20; ++i) {
    manifest += fmt::format("{},p{},{}\n", files_[i], i / 4, i % 2 ? "vr" : "real");
  }
  WriteText(t.Path("manifest.csv"), manifest);
  auto r = RunPbdvr({"learn", t.Path("manifest.csv"), "--num-clusters", "2",
                     "--select.num_selected", "3", "--hmm.states", "4", "-o", t.Path("learn")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string clusters = ReadText(t.Path("learn/clusters.csv"));
  EXPECT_EQ(clusters.rfind("demo,cluster,subject,condition\n", 0), 0u) << clusters;
  // Demo ids repeat (each session has demo 0): rows are named by file, labels follow them.
  EXPECT_NE(clusters.find("\ns07:0,"), std::string::npos) << clusters;
  const size_t row = clusters.find("\ns07:0,");
  const std::string line = clusters.substr(row + 1, clusters.find('\n', row + 1) - row - 1);
  EXPECT_EQ(line.substr(line.size() - 8), ",p1,real") << line;
  const std::string selection = ReadText(t.Path("learn/selection.csv"));
  EXPECT_EQ(selection.rfind("cluster,demo,loglik,selected,subject,condition\n", 0), 0u);
  EXPECT_NE(selection.find(",p4,vr\n"), std::string::npos) << selection;
  // The same labels in the demonstrations table, which reads back as 20 demonstrations.
  r = RunPbdvr({"demos", t.Path("manifest.csv"), "-o", t.Path("d.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string demos = ReadText(t.Path("d.csv"));
  EXPECT_EQ(demos.rfind("demo,t,x,y,z,source,subject,condition\n", 0), 0u);
  r = RunPbdvr({"cluster", t.Path("d.csv"), "--num-clusters", "2", "-o", t.Path("again.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(CountLines(ReadText(t.Path("again.csv"))), 21);
  // info and validate: one line per file, with its labels, and a total.
  r = RunPbdvr({"info", t.Path("manifest.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(CountLines(r.out), 21);
  EXPECT_NE(r.out.find("s03.db [subject=p0, condition=real]: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("total: 20 sessions, "), std::string::npos) << r.out;
}

TEST_F(SessionsCli, InfoAndValidateTakeManyFilesAndValidateFailsIfAnyFails) {
  TempDir t;
  auto r = RunPbdvr({"validate", dir_->Path("sessions")});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(CountLines(r.out), 21) << r.out;
  EXPECT_NE(r.out.find("total: 20 sessions, 20 ok, 0 with problems"), std::string::npos);
  fs::create_directories(t.Path("mixed/sub"));
  fs::copy_file(files_[0], t.Path("mixed/a.db"));
  fs::copy_file(files_[1], t.Path("mixed/sub/b.db"));
  WriteText(t.Path("mixed/broken.db"), "not a session");
  r = RunPbdvr({"validate", t.Path("mixed"), "--recursive"});
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_EQ(CountLines(r.out), 4) << r.out;
  EXPECT_NE(r.out.find("broken.db: 1 problem line(s), first: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sub/b.db: ok"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("total: 3 sessions, 2 ok, 1 with problems"), std::string::npos);
  r = RunPbdvr({"info", files_[0], files_[1]});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(CountLines(r.out), 3) << r.out;
  EXPECT_NE(r.out.find("total: 2 sessions, "), std::string::npos) << r.out;
  // One file keeps the one-screen summary.
  r = RunPbdvr({"info", files_[0]});
  EXPECT_NE(r.out.find("session    "), std::string::npos) << r.out;
}

TEST(RealDataCli, FifoDeviceAndFolderAreRefusedAtOnce) {
  TempDir t;
  ASSERT_EQ(::mkfifo(t.Path("pipe.csv").c_str(), 0600), 0);
  ASSERT_EQ(::mkfifo(t.Path("pipe.db").c_str(), 0600), 0);
  fs::create_directories(t.Path("walks.csv"));
  fs::create_directories(t.Path("out"));
  WriteText(t.Path("curve.json"),
            R"({"degree": 1, "knots": [0, 0, 1, 1], "control_points": [[0, 0, 0], [0.1, 0, 0]]})");
  WriteText(t.Path("d.csv"), Routes(1));
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"learn", t.Path("pipe.csv"), "-o", t.Path("out/l")}, "pipe.csv is a named pipe (FIFO)"},
      {{"demos", "/dev/null", "-o", t.Path("out/d.csv")}, "/dev/null is a character device"},
      {{"cluster", t.Path("pipe.db"), "-o", t.Path("out/c.csv")}, "pipe.db is a named pipe"},
      {{"import", t.Path("pipe.csv"), "-o", t.Path("out/i.db")}, "pipe.csv is a named pipe"},
      {{"import", "/dev/null", "-o", t.Path("out/i.db")}, "/dev/null is a character device"},
      {{"info", t.Path("pipe.db")}, "pipe.db is a named pipe"},
      {{"info", "/dev/null"}, "/dev/null is a character device"},
      {{"export", t.Path("pipe.db"), "--what", "demos", "-o", t.Path("out/e.csv")},
       "pipe.db is a named pipe"},
      {{"nurbs", "fit", t.Path("pipe.csv"), "--method", "lsq", "--control-points", "4", "-o",
        t.Path("out/f.json")},
       "pipe.csv is a named pipe"},
      {{"nurbs", "info", t.Path("walks.csv")}, "walks.csv is a folder: expected"},
      {{"tasks", t.Path("walks.csv"), "-o", t.Path("out/p.json")}, "walks.csv is a folder"},
      {{"learn", t.Path("walks.csv"), "-o", t.Path("out/l")}, "walks.csv is a folder without"},
      {{"trajectory", t.Path("curve.json"), "--demos", "/dev/null", "-o", t.Path("out/t.json")},
       "/dev/null is a character device"},
      {{"learn", t.Path("d.csv"), "-o", t.Path("curve.json")},
       "curve.json is a file: expected a folder"},
      {{"demos", t.Path("pipe.csv"), "-o", t.Path("out")}, "pipe.csv is a named pipe"},
  };
  for (const auto& [args, needle] : cases) {
    SCOPED_TRACE(fmt::format("{}", fmt::join(args, " ")));
    ExpectOneLineError(RunPbdvr(args), 1, needle);
    EXPECT_TRUE(ListDir(t.Path("out")).empty());
  }
  // validate reports the FIFO as its one problem and exits 1.
  const auto v = RunPbdvr({"validate", t.Path("pipe.db")});
  EXPECT_EQ(v.exit_code, 1);
  EXPECT_NE(v.out.find("pipe.db is a named pipe"), std::string::npos) << v.out;
  // A folder where an output file goes.
  ExpectOneLineError(RunPbdvr({"demos", t.Path("d.csv"), "-o", t.Path("out")}), 1,
                     "out is a folder: expected a file to write");
}

TEST(RealDataCli, BundledRealDataAndEverySyntheticGeneratorPassTheCheck) {
  const std::string real = std::string(PBDVR_SOURCE_DIR) + "/datasets/kinesthetic-3d/";
  TempDir t;
  for (const char* f :
       {"3D-cube-pick.csv", "3D-pick-box.csv", "3D_sink.csv", "3D_Cshape_top.csv"}) {
    SCOPED_TRACE(f);
    const auto r = RunPbdvr({"demos", real + f, "--rate-hz", "97", "-o", t.Path("d.csv")});
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  auto r = RunPbdvr({"demos", real + "2D_multi-behavior.csv", "--planar", "-o", t.Path("d.csv")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r = RunPbdvr({"demos", std::string(PBDVR_SOURCE_DIR) + "/datasets/manifests/kinesthetic-3d.csv",
                "-o", t.Path("k.csv")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadText(t.Path("k.csv")).rfind("demo,t,x,y,z,source,task,subject\n", 0), 0u);
  // Every generator: its demonstrations CSVs and sessions read with the check on.
  r = RunPbdvr({"synth", "list"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // `synth list`: a header line, then "NAME  KIND  description" per generator.
  std::vector<std::pair<std::string, std::string>> generators;
  std::istringstream lines(r.out);
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string name, kind;
    if (words >> name >> kind) generators.emplace_back(name, kind);
  }
  ASSERT_GE(generators.size(), 5u) << r.out;
  int checked = 0;
  for (const auto& [name, kind] : generators) {
    SCOPED_TRACE(name);
    if (name == "registration-pairs") continue;  // measures a session (--from): no positions
    const std::string dir = t.Path("synth-" + name);
    const std::string out = kind == "session" ? dir + "/out.db"
                            : kind == "csv"   ? dir + "/out.csv"
                                              : dir + "/out";
    const auto s = RunPbdvr({"synth", name, "--seed", "1", "-o", out});
    ASSERT_EQ(s.exit_code, 0) << s.err;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      const std::string p = e.path().string(), ext = e.path().extension().string();
      if (ext != ".db" && !(ext == ".csv" && ReadText(p).rfind("demo,", 0) == 0)) continue;
      const auto d = RunPbdvr({"demos", p, "-o", t.Path("check.csv")});
      EXPECT_EQ(d.err.find("positions span"), std::string::npos) << p << ": " << d.err;
      checked += d.exit_code == 0;
    }
  }
  EXPECT_GE(checked, 5);
}

}  // namespace
}  // namespace pbdvr::testing

namespace pbdvr::testing {
namespace {

TEST(RealDataCli, FixtureTrialsFromAFolderAndAManifest) {
  TempDir t;
  auto r = RunPbdvr({"synth", "ch6-session", "--seed", "1", "-o", t.Path("f/s1.db")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunPbdvr({"fixtures", "trials", t.Path("f/s1.db"), "-o", t.Path("listed.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunPbdvr({"fixtures", "trials", t.Path("f"), "-o", t.Path("folder.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadText(t.Path("folder.csv")), ReadText(t.Path("listed.csv")));
  WriteText(t.Path("m.csv"), "path,condition,block\nf/s1.db,\"vr, gloves\",2\n");
  r = RunPbdvr({"fixtures", "trials", t.Path("m.csv"), "-o", t.Path("labelled.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string listed = ReadText(t.Path("listed.csv"));
  const std::string labelled = ReadText(t.Path("labelled.csv"));
  EXPECT_EQ(CountLines(labelled), CountLines(listed));
  const std::string header = labelled.substr(0, labelled.find('\n'));
  EXPECT_EQ(header, listed.substr(0, listed.find('\n')) + ",condition,block");
  const std::string row = labelled.substr(
      header.size() + 1, labelled.find('\n', header.size() + 1) - header.size() - 1);
  EXPECT_EQ(row.substr(row.size() - 15), ",\"vr, gloves\",2") << row;
  // The labelled table is still a trials CSV.
  r = RunPbdvr({"fixtures", "analyze", t.Path("labelled.csv"), "-o", t.Path("an")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

}  // namespace
}  // namespace pbdvr::testing

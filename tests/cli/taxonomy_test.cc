// `pbdvr grasp` with a subset of the thesis taxonomy, a custom taxonomy, other glove layouts,
// degrees and postures without contacts. The reference for the predictions is a brute-force
// 1-nearest-neighbour written here over the CSV text.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "cli_util.h"

namespace pbdvr::testing {
namespace {

using Rows = std::vector<std::vector<std::string>>;

struct Csv {
  std::vector<std::string> header;
  Rows rows;
  int Col(const std::string& name) const {
    auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  }
  std::string Text() const {
    std::string out;
    auto line = [&](const std::vector<std::string>& v) {
      for (size_t i = 0; i < v.size(); ++i) out += (i ? "," : "") + v[i];
      out += "\n";
    };
    line(header);
    for (const auto& r : rows) line(r);
    return out;
  }
};

Csv Parse(const std::string& text) {
  Csv c;
  std::istringstream in(text);
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) f.push_back(cell);
    if (!line.empty() && line.back() == ',') f.push_back("");
    if (first)
      c.header = f;
    else
      c.rows.push_back(f);
    first = false;
  }
  return c;
}

const std::vector<std::string> kJoints22 = {"thumb_rotation",
                                            "thumb_mcp",
                                            "thumb_ip",
                                            "thumb_abduction",
                                            "index_mcp",
                                            "index_pip",
                                            "index_dip",
                                            "middle_mcp",
                                            "middle_pip",
                                            "middle_dip",
                                            "middle_index_abduction",
                                            "ring_mcp",
                                            "ring_pip",
                                            "ring_dip",
                                            "ring_middle_abduction",
                                            "pinky_mcp",
                                            "pinky_pip",
                                            "pinky_dip",
                                            "pinky_ring_abduction",
                                            "palm_arch",
                                            "wrist_pitch",
                                            "wrist_yaw"};

// Label of the nearest training row over `joints` (lower label on ties), one per test row.
std::vector<int> BruteForce(const Csv& train, const Csv& test,
                            const std::vector<std::string>& joints) {
  std::vector<int> out;
  for (const auto& q : test.rows) {
    double best = std::numeric_limits<double>::infinity();
    int label = 0;
    for (const auto& t : train.rows) {
      double d = 0;
      for (const auto& j : joints) {
        d += std::pow(std::stod(t[train.Col(j)]) - std::stod(q[test.Col(j)]), 2);
      }
      const int l = std::stoi(t[train.Col("label")]);
      if (d < best || (d == best && l < label)) {
        best = d;
        label = l;
      }
    }
    out.push_back(label);
  }
  return out;
}

std::vector<int> Predicted(const std::string& path) {
  const Csv p = Parse(ReadText(path));
  std::vector<int> out;
  for (const auto& r : p.rows) out.push_back(std::stoi(r[p.Col("predicted")]));
  return out;
}

Csv Keep(const Csv& c, const std::set<std::string>& labels) {
  Csv out{c.header, {}};
  for (const auto& r : c.rows) {
    if (labels.count(r[c.Col("label")])) out.rows.push_back(r);
  }
  return out;
}

Csv DropColumns(const Csv& c, const std::set<std::string>& names) {
  Csv out;
  std::vector<int> keep;
  for (size_t i = 0; i < c.header.size(); ++i) {
    if (names.count(c.header[i])) continue;
    // contacts and normals go with "contacts"
    if (names.count("contacts") &&
        (c.header[i].rfind("part", 0) == 0 || (c.header[i][0] == 'n' && isdigit(c.header[i][1])))) {
      continue;
    }
    keep.push_back(static_cast<int>(i));
    out.header.push_back(c.header[i]);
  }
  for (const auto& r : c.rows) {
    std::vector<std::string> row;
    for (int i : keep) row.push_back(i < static_cast<int>(r.size()) ? r[i] : "");
    out.rows.push_back(row);
  }
  return out;
}

class TaxonomyCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    const auto r = RunPbdvr({"synth", "ch5-grasp", "--seed", "3", "-o", dir_->Path("data")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // Experienced user e1's repetitions train; inexperienced s01..s03 test.
    Csv train = Parse(ReadText(dir_->Path("data/training.csv")));
    std::erase_if(train.rows, [&](const auto& row) { return row[0] != "e1"; });
    Csv test = Parse(ReadText(dir_->Path("data/postures.csv")));
    std::erase_if(test.rows, [&](const auto& row) {
      return row[0] != "s01" && row[0] != "s02" && row[0] != "s03";
    });
    train_ = new Csv(train);
    test_ = new Csv(test);
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete train_;
    delete test_;
  }
  static std::string Repo(const std::string& rel) {
    return fmt::format("{}/{}", PBDVR_SOURCE_DIR, rel);
  }
  static TempDir* dir_;
  static Csv* train_;
  static Csv* test_;
};
TempDir* TaxonomyCli::dir_ = nullptr;
Csv* TaxonomyCli::train_ = nullptr;
Csv* TaxonomyCli::test_ = nullptr;

TEST_F(TaxonomyCli, FiveClassSubsetIsOneNearestNeighbourAndTablesListFive) {
  TempDir t;
  const std::set<std::string> five = {"1", "3", "5", "8", "10"};
  const Csv train = Keep(*train_, five), test = Keep(*test_, five);
  WriteText(t.Path("train.csv"), train.Text());
  WriteText(t.Path("test.csv"), test.Text());
  auto r = RunPbdvr({"grasp", "classify", "--train", t.Path("train.csv"), "--test",
                     t.Path("test.csv"), "--no-heuristics", "--features", "all", "--grasp.patterns",
                     "all", "-o", t.Path("p.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<int> got = Predicted(t.Path("p.csv"));
  const std::vector<int> want = BruteForce(train, test, kJoints22);
  EXPECT_EQ(got, want);
  EXPECT_TRUE(std::all_of(got.begin(), got.end(),
                          [&](int l) { return five.count(std::to_string(l)) > 0; }));
  r = RunPbdvr({"grasp", "evaluate", t.Path("p.csv"), "-o", t.Path("eval")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string confusion = ReadText(t.Path("eval/confusion.csv"));
  EXPECT_EQ(confusion.substr(0, confusion.find('\n')), "true\\predicted,1,3,5,8,10") << confusion;
  EXPECT_EQ(std::count(confusion.begin(), confusion.end(), '\n'), 6);
  // With the heuristics (the default) it trains and predicts among the five as well.
  r = RunPbdvr({"grasp", "train", t.Path("train.csv"), "-o", t.Path("m.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("5 of the 11 classes"), std::string::npos) << r.out;
  r = RunPbdvr({"grasp", "classify", "--train", t.Path("m.json"), "--test", t.Path("test.csv"),
                "-o", t.Path("h.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(TaxonomyCli, CustomTaxonomyTrainsClassifiesAndEvaluates) {
  TempDir t;
  // The synthetic grasps 1..5 relabelled as five grasps the thesis left out (12..16), 6..11
  // kept: a 16-class taxonomy of which 11 are trained.
  const std::map<std::string, std::string> relabel = {
      {"1", "small_diameter"}, {"2", "14"}, {"3", "power_disk"}, {"4", "15"}, {"5", "12"}};
  auto apply = [&](Csv c) {
    for (auto& row : c.rows) {
      auto it = relabel.find(row[c.Col("label")]);
      if (it != relabel.end()) row[c.Col("label")] = it->second;
    }
    return c;
  };
  const Csv train = apply(*train_), test = apply(*test_);
  WriteText(t.Path("train.csv"), train.Text());
  WriteText(t.Path("test.csv"), test.Text());
  const std::string taxonomy = Repo("datasets/taxonomies/cutkosky16.json");
  auto r = RunPbdvr({"grasp", "train", t.Path("train.csv"), "--grasp.taxonomy", taxonomy,
                     "--features", "all", "--grasp.patterns", "all", "-o", t.Path("m.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("11 of the 16 classes of taxonomy 'cutkosky16'"), std::string::npos)
      << r.out;
  // The model carries its taxonomy: no --grasp.taxonomy needed to classify with it.
  r = RunPbdvr({"grasp", "classify", "--train", t.Path("m.json"), "--test", t.Path("test.csv"),
                "--no-heuristics", "-o", t.Path("p.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Brute force over the numeric labels of the relabelled training file.
  Csv numeric = train;
  const std::map<std::string, std::string> ids = {{"small_diameter", "16"}, {"power_disk", "13"}};
  for (auto& row : numeric.rows) {
    auto it = ids.find(row[numeric.Col("label")]);
    if (it != ids.end()) row[numeric.Col("label")] = it->second;
  }
  EXPECT_EQ(Predicted(t.Path("p.csv")), BruteForce(numeric, test, kJoints22));
  // Evaluate needs the taxonomy to know labels 12..16 and their power/precision side.
  r = RunPbdvr({"grasp", "evaluate", t.Path("p.csv"), "-o", t.Path("e0")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--grasp.taxonomy"), std::string::npos) << r.err;
  r = RunPbdvr(
      {"grasp", "evaluate", t.Path("p.csv"), "--grasp.taxonomy", taxonomy, "-o", t.Path("eval")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string rates = ReadText(t.Path("eval/rates.csv"));
  EXPECT_NE(rates.find("\n16,"), std::string::npos) << rates;
  EXPECT_EQ(rates.find("\n1,"), std::string::npos) << rates;  // relabelled: not present
  EXPECT_NE(rates.find("\npower,"), std::string::npos);
  // A different taxonomy beside a model is refused.
  r = RunPbdvr({"grasp", "classify", "--train", t.Path("m.json"), "--test", t.Path("test.csv"),
                "--grasp.taxonomy", Repo("datasets/taxonomies/thesis11.json"), "-o",
                t.Path("x.csv")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_FALSE(Exists(t.Path("x.csv")));
}

TEST_F(TaxonomyCli, GloveLayoutsDegreesAndMissingContacts) {
  TempDir t;
  WriteText(t.Path("train.csv"), train_->Text());
  const std::set<std::string> dips = {"index_dip", "middle_dip", "ring_dip", "pinky_dip"};
  // An 18-sensor test file against a 22-joint model: the error names the DIP joints.
  WriteText(t.Path("test18.csv"), DropColumns(*test_, dips).Text());
  auto r = RunPbdvr({"grasp", "classify", "--train", t.Path("train.csv"), "--test",
                     t.Path("test18.csv"), "--features", "all", "-o", t.Path("p.csv")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("index_dip, middle_dip, ring_dip, pinky_dip"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(t.Path("p.csv")));
  // 18 sensors on both sides: 1-NN over the 18 joints.
  const Csv train18 = DropColumns(*train_, dips), test18 = DropColumns(*test_, dips);
  WriteText(t.Path("train18.csv"), train18.Text());
  r = RunPbdvr({"grasp", "classify", "--train", t.Path("train18.csv"), "--test",
                t.Path("test18.csv"), "--no-heuristics", "--features", "all", "--grasp.patterns",
                "all", "-o", t.Path("p18.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> joints18;
  for (const auto& j : kJoints22) {
    if (!dips.count(j)) joints18.push_back(j);
  }
  EXPECT_EQ(Predicted(t.Path("p18.csv")), BruteForce(train18, test18, joints18));
  // Degrees: refused with a hint; read with --angle-units deg they give the same predictions.
  Csv deg = *test_;
  for (auto& row : deg.rows) {
    for (const auto& j : kJoints22) {
      std::ostringstream v;
      v.precision(17);
      v << std::stod(row[deg.Col(j)]) * 180.0 / M_PI;
      row[deg.Col(j)] = v.str();
    }
  }
  WriteText(t.Path("deg.csv"), deg.Text());
  WriteText(t.Path("rad.csv"), test_->Text());
  r = RunPbdvr({"grasp", "classify", "--train", t.Path("train.csv"), "--test", t.Path("deg.csv"),
                "-o", t.Path("d.csv")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--angle-units deg"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(t.Path("d.csv")));
  r = RunPbdvr({"grasp", "classify", "--train", t.Path("train.csv"), "--test", t.Path("rad.csv"),
                "-o", t.Path("r.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The training file is in radians: only the test file is in degrees, so train a model first.
  r = RunPbdvr({"grasp", "train", t.Path("train.csv"), "-o", t.Path("m.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunPbdvr({"grasp", "classify", "--train", t.Path("m.json"), "--test", t.Path("deg.csv"),
                "--angle-units", "deg", "-o", t.Path("d.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Predicted(t.Path("d.csv")), Predicted(t.Path("r.csv")));
  r = RunPbdvr({"grasp", "classify", "--train", t.Path("m.json"), "--test", t.Path("deg.csv"),
                "--no-plausibility-check", "-o", t.Path("n.csv")});
  EXPECT_EQ(r.exit_code, 0) << r.err;  // accepted as it is (and classified as nonsense)
  // No contacts at all: the rules that need them are skipped with a warning.
  WriteText(t.Path("bare.csv"), DropColumns(*test_, {"contacts"}).Text());
  r = RunPbdvr({"grasp", "classify", "--train", t.Path("m.json"), "--test", t.Path("bare.csv"),
                "-o", t.Path("b.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("no contact counts known: heuristic rule(s) 3-8, 3-6, 3-2 skipped"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("no contact normals known: heuristic rule(s) 5-2, 7-10 skipped"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace pbdvr::testing

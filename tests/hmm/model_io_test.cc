#include "pbdvr/hmm/model_io.h"

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/hmm/inference.h"
#include "pbdvr/hmm/sequences_io.h"
#include "test_models.h"

namespace pbdvr::hmm {
namespace {

std::string ErrorOf(const Json& j) {
  try {
    GmmHmmFromJson(j, "m.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ModelJson, RoundTripIsExact) {
  const GaussianMixtureHmm m = testing::RandomGmm(3, 2, 4, 5);
  const Json j = GmmHmmToJson(m);
  // Exactly the keys of the interchange format.
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  std::sort(keys.begin(), keys.end());
  EXPECT_EQ(keys, (std::vector<std::string>{"dim", "means", "mixtures", "prior", "states",
                                            "transmat", "variances", "weights"}));
  const GaussianMixtureHmm back = GmmHmmFromJson(Json::parse(j.dump()), "m.json");
  EXPECT_EQ(back.transmat, m.transmat);
  EXPECT_EQ(back.means[2], m.means[2]);
  EXPECT_EQ(back.variances[1], m.variances[1]);
  EXPECT_EQ(j["means"].size(), 3u);
  EXPECT_EQ(j["means"][0].size(), 2u);
  EXPECT_EQ(j["means"][0][0].size(), 4u);
}

TEST(ModelJson, ValidationErrorsNameTheKey) {
  const Json good = GmmHmmToJson(testing::RandomGmm(3, 2, 2, 1));
  Json j = good;
  j["transmat"][1] = Json::array({0.5, 0.5});
  EXPECT_NE(ErrorOf(j).find("'transmat[1]': has 2 entries, expected 3"), std::string::npos)
      << ErrorOf(j);
  j = good;
  j["transmat"][2] = Json::array({0.5, 0.4, 0.2});
  EXPECT_NE(ErrorOf(j).find("'transmat[2]': sums to"), std::string::npos) << ErrorOf(j);
  j = good;
  j["variances"][0][1][0] = -1.0;
  EXPECT_NE(ErrorOf(j).find("'variances[0][1][0]': must be > 0"), std::string::npos);
  j = good;
  j["means"][2][0][1] = nullptr;
  EXPECT_NE(ErrorOf(j).find("'means[2][0][1]': must be a number"), std::string::npos);
  j = good;
  j.erase("weights");
  EXPECT_NE(ErrorOf(j).find("missing key 'weights'"), std::string::npos);
  j = good;
  j["dim"] = 3;
  EXPECT_NE(ErrorOf(j).find("'means[0][0]': has 2 entries, expected 3"), std::string::npos)
      << ErrorOf(j);
  j = good;
  j["states"] = 0;
  EXPECT_NE(ErrorOf(j).find("'states'"), std::string::npos);
  j = good;
  j["prior"] = Json::array({1.0, -0.5, 0.5});
  EXPECT_NE(ErrorOf(j).find("'prior': holds a negative probability"), std::string::npos);
  EXPECT_FALSE(ErrorOf(Json::array()).empty());
}

TEST(ModelJson, DiscreteRoundTrip) {
  const DiscreteHmm m = testing::RandomDiscrete(4, {3, 5}, 2);
  const Json j = DiscreteHmmToJson(m);
  EXPECT_TRUE(IsDiscreteHmmJson(j));
  EXPECT_FALSE(IsDiscreteHmmJson(GmmHmmToJson(testing::RandomGmm(2, 1, 1, 1))));
  const DiscreteHmm back = DiscreteHmmFromJson(Json::parse(j.dump()), "d.json");
  EXPECT_EQ(back.emissions[1], m.emissions[1]);
  Json bad = j;
  bad["emissions"][1][2] = Json::array({1, 0, 0});
  EXPECT_THROW(DiscreteHmmFromJson(bad, "d.json"), Error);
}

TEST(SequencesCsv, ParsesContiguousSequences) {
  const SequenceSet s =
      ParseSequencesCsv("seq,o1,o2\na,1,2\na,3,4\nb,5,6\nb,7,8\nb,9,10\n", "s.csv");
  EXPECT_EQ(s.ids, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(s.columns, (std::vector<std::string>{"o1", "o2"}));
  ASSERT_EQ(s.sequences.size(), 2u);
  EXPECT_EQ(s.sequences[1].rows(), 3);
  EXPECT_EQ(s.sequences[1](2, 1), 10.0);
  EXPECT_EQ(s.first_lines[1], 4);
  EXPECT_EQ(ToSymbols(s, "s.csv")[0](1, 0), 3);
}

TEST(SequencesCsv, BadInput) {
  auto err = [](const std::string& text) {
    try {
      ParseSequencesCsv(text, "s.csv");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err("seq,o1\na,1\nb,2\na,3\n").find("not contiguous"), std::string::npos);
  EXPECT_NE(err("id,o1\na,1\n").find("seq"), std::string::npos);
  EXPECT_NE(err("seq\na\n").find("no observation column"), std::string::npos);
  EXPECT_NE(err("seq,o1,o2\na,1,2\na,3\n").find("s.csv"), std::string::npos);  // ragged
  EXPECT_NE(err("seq,o1\na,nan\n").find("s.csv:2"), std::string::npos) << err("seq,o1\na,nan\n");
  EXPECT_FALSE(err("").empty());
  EXPECT_NE(err("seq,o1\n").find("no data rows"), std::string::npos);
  const SequenceSet frac = ParseSequencesCsv("seq,o1\na,1.5\n", "s.csv");
  EXPECT_THROW(ToSymbols(frac, "s.csv"), Error);
}

}  // namespace
}  // namespace pbdvr::hmm

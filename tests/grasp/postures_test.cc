#include "pbdvr/grasp/postures.h"

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "test_util.h"

namespace pbdvr::grasp {
namespace {

std::string Header() {
  std::string h = "subject,trial,label";
  for (int j = 0; j < kNumJoints; ++j) h += "," + std::string(JointNames()[j]);
  return h;
}

std::string Angles(const std::string& first = "0.1") {
  std::string s = first;
  for (int j = 1; j < kNumJoints; ++j) s += ",0.2";
  return s;
}

std::string ErrorOf(const std::string& text) {
  try {
    ParsePosturesCsv(text, "p.csv");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(GraspPostures, RoundTripWithContactsAndNormals) {
  Posture p = testing::MakePosture("s1", 3, 7, 0.25);
  p.angles_rad[21] = -0.125;
  p.contacts = 3;
  p.normals = {{"thumb_distal", {0, 1, 0}}, {"index_distal", {1, 0, 0}}};
  Posture q = testing::MakePosture("s2", 4, 1, 0.5);  // no contact data
  const PostureSet set = ParsePosturesCsv(PosturesToCsv({p, q}), "mem");
  ASSERT_EQ(set.postures.size(), 2u);
  EXPECT_EQ(set.postures[0].subject, "s1");
  EXPECT_EQ(set.postures[0].label, 7);
  EXPECT_EQ(set.postures[0].angles_rad, p.angles_rad);
  EXPECT_EQ(set.postures[0].contacts, 3);
  ASSERT_EQ(set.postures[0].normals.size(), 2u);
  EXPECT_EQ(set.postures[0].normals[1].part, "index_distal");
  EXPECT_EQ(set.postures[1].contacts, -1);
  EXPECT_TRUE(set.postures[1].normals.empty());
}

TEST(GraspPostures, NamesAndNumbersAreLabels) {
  const auto set = ParsePosturesCsv(
      Header() + "\na,1,medium_wrap," + Angles() + "\na,2,5," + Angles() + "\n", "p.csv");
  EXPECT_EQ(set.postures[0].label, 5);
  EXPECT_EQ(set.postures[1].label, 5);
}

TEST(GraspPostures, BadInputNamesFileLineAndField) {
  EXPECT_NE(ErrorOf(Header() + "\na,1,12," + Angles() + "\n").find("p.csv:2: field 'label'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Header() + "\na,1,grip," + Angles() + "\n").find("unknown grasp label"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Header() + "\na,1,3," + Angles("nan") + "\n").find("thumb_rotation"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Header() + "\na,1,3," + Angles("inf") + "\n").find("thumb_rotation"),
            std::string::npos);
  std::string h = Header();
  h.erase(h.find(",wrist_yaw"));
  std::string a = Angles();
  a.erase(a.rfind(','));
  EXPECT_NE(ErrorOf(h + "\na,1,3," + a + "\n").find("missing joint column(s): wrist_yaw"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Header() + "\n").find("no posture rows"), std::string::npos);
  EXPECT_NE(ErrorOf(Header() + "\na,1,3," + Angles() + ",4\n").find("p.csv"), std::string::npos);
  EXPECT_NE(
      ErrorOf(Header() + ",contacts,part1,n1x,n1y,n1z\na,1,3," + Angles() + ",2,elbow,0,0,1\n")
          .find("unknown hand part 'elbow'"),
      std::string::npos);
  EXPECT_NE(ErrorOf(Header() + ",contacts,part1,n1x,n1y,n1z\na,1,3," + Angles() + ",2,palm,0,0,0\n")
                .find("normal is zero"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Header() + ",contacts\na,1,3," + Angles() + ",-2\n").find("contacts"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Header() + ",contacts,part1,n1x\na,1,3," + Angles() + ",2,palm,1\n")
                .find("needs all of part1"),
            std::string::npos);
}

}  // namespace
}  // namespace pbdvr::grasp

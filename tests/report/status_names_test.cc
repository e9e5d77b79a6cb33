// Every status enum of the library has a name (issue 17): ToString gives each enumerator a
// distinct, non-empty lower snake case name. Here because report_test links every module.

#include <set>
#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include "pbdvr/capture/capture.h"
#include "pbdvr/grasp/classifier.h"
#include "pbdvr/grasp/pregrasp.h"
#include "pbdvr/guidance/analysis.h"
#include "pbdvr/hand/registration.h"
#include "pbdvr/hmm/train.h"
#include "pbdvr/nurbs/fit.h"
#include "pbdvr/robot/repair/repair.h"
#include "pbdvr/scene/grasping.h"
#include "pbdvr/signal/equalize.h"
#include "pbdvr/signal/vq.h"
#include "pbdvr/stats/anova.h"
#include "pbdvr/stats/regression.h"
#include "pbdvr/task/recognition.h"
#include "pbdvr/traj/trajectory_export.h"

namespace pbdvr {
namespace {

// Every enumerator 0..last (enumerators take the default values 0, 1, ...). One past `last`
// has no name: an enumerator added after it and named fails here until `last` is moved.
template <class Status>
std::set<std::string_view> NamesUpTo(Status last) {
  std::set<std::string_view> names;
  const int n = static_cast<int>(last) + 1;
  for (int i = 0; i < n; ++i) {
    const std::string_view name = ToString(static_cast<Status>(i));
    EXPECT_FALSE(name.empty()) << "enumerator " << i;
    EXPECT_EQ(name.find_first_not_of("abcdefghijklmnopqrstuvwxyz_"), std::string_view::npos)
        << name;
    EXPECT_TRUE(names.insert(name).second) << "twice: " << name;
  }
  EXPECT_TRUE(ToString(static_cast<Status>(n)).empty()) << "a status after the last one listed";
  return names;
}

using Names = std::set<std::string_view>;

TEST(StatusNames, EveryEnumeratorHasADistinctName) {
  EXPECT_EQ(NamesUpTo(signal::VqStatus::kCapped), (Names{"ok", "capped"}));
  EXPECT_EQ(NamesUpTo(signal::EqualizeStatus::kUnchanged), (Names{"ok", "unchanged"}));
  // The names repair JSON and registration JSON write.
  EXPECT_EQ(NamesUpTo(robot::RepairStatus::kFailed), (Names{"unchanged", "repaired", "failed"}));
  EXPECT_EQ(NamesUpTo(hand::RegistrationResult::Status::kPoorFit), (Names{"ok", "poor_fit"}));
  EXPECT_EQ(ToString(hand::RegistrationResult::Status::kPoorFit), "poor_fit");
  EXPECT_EQ(ToString(robot::RepairStatus::kRepaired), "repaired");
  EXPECT_EQ(NamesUpTo(nurbs::FitStatus::kToleranceNotMet).size(), 2u);
  EXPECT_EQ(NamesUpTo(stats::LineFit::Status::kConstantX).size(), 3u);
  EXPECT_EQ(NamesUpTo(stats::AnovaResult::Status::kNoWithinVariance).size(), 4u);
  EXPECT_EQ(NamesUpTo(task::RecognitionResult::Status::kIssues).size(), 2u);
  EXPECT_EQ(NamesUpTo(scene::GraspingResult::Status::kNoGrasps).size(), 2u);
  EXPECT_EQ(NamesUpTo(traj::ExportStatus::kOk).size(), 1u);
  EXPECT_EQ(NamesUpTo(grasp::PregraspPlan::Status::kToleranceNotMet).size(), 2u);
  EXPECT_EQ(NamesUpTo(grasp::GraspTrainResult::Status::kOk).size(), 1u);
  EXPECT_EQ(NamesUpTo(grasp::GraspClassifyResult::Status::kOk).size(), 1u);
  EXPECT_EQ(NamesUpTo(capture::CaptureResult::Status::kStopped), (Names{"completed", "stopped"}));
  EXPECT_EQ(NamesUpTo(guidance::AnalysisResult::Status::kIncomplete).size(), 2u);
  EXPECT_EQ(NamesUpTo(hmm::TrainStatus::kMaxIterations), (Names{"converged", "max_iterations"}));
}

}  // namespace
}  // namespace pbdvr

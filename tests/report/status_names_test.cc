// Every status enum of the library has a name (issue 17): ToString gives each enumerator a
// distinct, non-empty lower snake case name. So does every choice of an Options struct (its
// enumerators' names are the option's values). Here because report_test links every module.

#include <set>
#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include "pbdvr/capture/capture.h"
#include "pbdvr/devices/cyberglove_driver.h"
#include "pbdvr/devices/fastrak_driver.h"
#include "pbdvr/export/mcap_writer.h"
#include "pbdvr/grasp/classifier.h"
#include "pbdvr/grasp/pregrasp.h"
#include "pbdvr/guidance/analysis.h"
#include "pbdvr/hand/hand_model.h"
#include "pbdvr/hand/registration.h"
#include "pbdvr/hmm/train.h"
#include "pbdvr/nurbs/demo_fit.h"
#include "pbdvr/nurbs/demo_points.h"
#include "pbdvr/nurbs/fit.h"
#include "pbdvr/robot/mobile/mobile_plan.h"
#include "pbdvr/robot/repair/repair.h"
#include "pbdvr/robot/sim/program_sim.h"
#include "pbdvr/scene/grasping.h"
#include "pbdvr/session/array_import.h"
#include "pbdvr/session/positions.h"
#include "pbdvr/signal/equalize.h"
#include "pbdvr/signal/vq.h"
#include "pbdvr/stats/anova.h"
#include "pbdvr/stats/regression.h"
#include "pbdvr/task/recognition.h"
#include "pbdvr/traj/distance.h"
#include "pbdvr/traj/learn.h"
#include "pbdvr/traj/selection.h"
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

// A choice's enumerators 0..last: each has a distinct option name (lower case, digits and '-'
// allowed: "samples-by-dims", "ctrl-c") that parses back to it; one past `last` has none.
// Copies: McapCompression's ToString returns a std::string.
using ChoiceNames = std::set<std::string>;
template <class Choice, class Table>
ChoiceNames ChoiceNamesUpTo(Choice last, const Table& table) {
  ChoiceNames names;
  const int n = static_cast<int>(last) + 1;
  for (int i = 0; i < n; ++i) {
    const auto value = static_cast<Choice>(i);
    const std::string name(ToString(value));
    EXPECT_FALSE(name.empty()) << "enumerator " << i;
    EXPECT_EQ(name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-"), std::string::npos)
        << name;
    EXPECT_TRUE(names.insert(name).second) << "twice: " << name;
    EXPECT_EQ(FromName(name, table), value) << name;
  }
  EXPECT_TRUE(std::string(ToString(static_cast<Choice>(n))).empty())
      << "an enumerator after the last one listed";
  EXPECT_EQ(std::size(table), names.size()) << "a table entry for no enumerator";
  return names;
}

// The names are the options' values of before issue 17 (flags, TOML files, JSON outputs).
TEST(ChoiceNames, EveryEnumeratorHasItsOptionName) {
  EXPECT_EQ(ChoiceNamesUpTo(signal::EqualizeMethod::kNone, signal::kEqualizeMethodNames),
            (ChoiceNames{"random", "arclength", "none"}));
  EXPECT_EQ(ChoiceNamesUpTo(nurbs::Parameterization::kUniform, nurbs::kParameterizationNames),
            (ChoiceNames{"chord", "centripetal", "uniform"}));
  EXPECT_EQ(ChoiceNamesUpTo(nurbs::KnotPlacement::kPiegl, nurbs::kKnotPlacementNames),
            (ChoiceNames{"centered", "piegl"}));
  EXPECT_EQ(ChoiceNamesUpTo(nurbs::PointOrder::kArcLength, nurbs::kPointOrderNames),
            (ChoiceNames{"distance", "arclength"}));
  EXPECT_EQ(ChoiceNamesUpTo(nurbs::DemoFitMethod::kErrorBound, nurbs::kDemoFitMethodNames),
            (ChoiceNames{"lsq", "errbound"}));
  EXPECT_EQ(ChoiceNamesUpTo(traj::FitMethod::kErrorBound, traj::kFitMethodNames),
            (ChoiceNames{"lsq", "errbound"}));
  EXPECT_EQ(ChoiceNamesUpTo(traj::DistanceMetric::kDtw, traj::kDistanceMetricNames),
            (ChoiceNames{"mean", "dtw"}));
  EXPECT_EQ(ChoiceNamesUpTo(traj::SpeedProfile::kMinJerk, traj::kSpeedProfileNames),
            (ChoiceNames{"trapezoid", "minjerk"}));
  EXPECT_EQ(ChoiceNamesUpTo(traj::SelectionMode::kContinuous, traj::kSelectionModeNames),
            (ChoiceNames{"thesis", "discrete", "continuous"}));
  EXPECT_EQ(ChoiceNamesUpTo(session::LengthUnit::kInch, session::kLengthUnitNames),
            (ChoiceNames{"m", "cm", "mm", "in"}));
  EXPECT_EQ(
      ChoiceNamesUpTo(session::ArrayOrientation::kDimsBySamples, session::kArrayOrientationNames),
      (ChoiceNames{"auto", "samples-by-dims", "dims-by-samples"}));
  EXPECT_EQ(ChoiceNamesUpTo(exporter::McapCompression::kLz4, exporter::kMcapCompressionNames),
            (ChoiceNames{"none", "zstd", "lz4"}));
  EXPECT_EQ(ChoiceNamesUpTo(hand::DistalCoupling::kLinear, hand::kDistalCouplingNames),
            (ChoiceNames{"quadratic", "linear"}));
  EXPECT_EQ(ChoiceNamesUpTo(grasp::PatternKind::kAll, grasp::kPatternKindNames),
            (ChoiceNames{"mean", "all"}));
  EXPECT_EQ(ChoiceNamesUpTo(devices::GloveStop::kCaret, devices::kGloveStopNames),
            (ChoiceNames{"auto", "ctrl-c", "caret"}));
  EXPECT_EQ(ChoiceNamesUpTo(devices::fastrak::Format::kBinary, devices::fastrak::kFormatNames),
            (ChoiceNames{"ascii", "binary"}));
  EXPECT_EQ(ChoiceNamesUpTo(devices::TrackerAngles::kEuler, devices::kTrackerAnglesNames),
            (ChoiceNames{"quaternion", "euler"}));
  EXPECT_EQ(ChoiceNamesUpTo(hmm::Topology::kErgodic, hmm::kTopologyNames),
            (ChoiceNames{"leftright", "ergodic"}));
  EXPECT_EQ(ChoiceNamesUpTo(robot::ReplanStateSpace::kReedsShepp, robot::kReplanStateSpaceNames),
            (ChoiceNames{"reedsshepp"}));
  EXPECT_EQ(ChoiceNamesUpTo(robot::ReplanPlanner::kRrtConnect, robot::kReplanPlannerNames),
            (ChoiceNames{"rrtconnect"}));
  EXPECT_EQ(ChoiceNamesUpTo(robot::BasePlacement::kThesis, robot::kBasePlacementNames),
            (ChoiceNames{"options", "thesis"}));
}

}  // namespace
}  // namespace pbdvr

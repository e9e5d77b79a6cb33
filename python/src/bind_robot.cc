// Robot models (DH JSON, URDF, ARM+GRIPPER): forward kinematics, Jacobian, inverse kinematics,
// and `simulate` (the preview before execution) of a Cartesian trajectory.

#include <fmt/format.h>

#include "common.h"
#include "pbdvr/robot/arm/kinematics.h"
#include "pbdvr/robot/arm/model.h"
#include "pbdvr/robot/sim/simulate.h"
#include "pbdvr/scene/scene.h"

namespace pbdvr::python {
namespace {

using namespace pbdvr::robot;

// A name the caller gave: an unknown one is their usage error, as on the command line (the
// library throws a plain Error for it).
RobotModel RobotFromName(const std::string& name_or_path) {
  RequireValid(CheckRobotName(name_or_path));
  return LoadRobotModel(name_or_path);
}

Eigen::VectorXd Joints(const RobotModel& r, const py::handle& q) {
  return ToVector(q, "q", r.dof());
}

py::dict IkBinding(const RobotModel& r, const py::object& target, const py::object& seed,
                   bool position_only, const py::object& options) {
  const auto o = ResolveOptions<IkOptions>(options, "ik");
  RequireValid(o.Check());
  const Eigen::Isometry3d t = ToPose(target, "target");
  const Eigen::VectorXd s = seed.is_none() ? r.Home() : Joints(r, seed);
  IkResult res;
  {
    py::gil_scoped_release release;
    res = SolveIk(r, t, s, o, position_only);
  }
  py::dict d;
  d["converged"] = res.converged;
  d["q"] = Out(std::move(res.q));
  d["position_error_m"] = res.position_error_m;
  d["orientation_error_rad"] = res.orientation_error_rad;
  d["iterations"] = res.iterations;
  return d;
}

py::dict SimulateBinding(const RobotModel& r, const py::object& t, const py::object& positions,
                         const py::object& orientations, const py::object& options,
                         const std::string& scene_path) {
  const auto o = ResolveOptions<SimulateOptions>(options, "simulate");
  RequireValid(o.Check());
  const std::vector<double> ts = ToDoubles(t, "t");
  const auto ps = ToPoints(positions, "positions");
  if (ts.size() != ps.size()) Fail("t: {} times for {} positions", ts.size(), ps.size());
  std::vector<TimedPose> poses(ts.size());
  Eigen::MatrixXd quats;
  if (!orientations.is_none()) {
    quats = ToMatrix(orientations, "orientations", 4);
    if (static_cast<size_t>(quats.rows()) != ts.size()) {
      Fail("orientations: {} rows for {} positions", quats.rows(), ts.size());
    }
  }
  for (size_t i = 0; i < ts.size(); ++i) {
    poses[i].t_s = ts[i];
    poses[i].position_m = ps[i];
    if (quats.size()) {
      const auto row = quats.row(static_cast<Eigen::Index>(i));
      Eigen::Quaterniond q(row[0], row[1], row[2], row[3]);
      if (!(q.norm() > 0)) Fail("orientations[{}]: not a quaternion (qw qx qy qz)", i);
      poses[i].orientation = q.normalized();
    }
  }
  std::optional<scene::Scene> scene;
  if (!scene_path.empty()) scene = scene::ReadScene(scene_path);
  SimulationResult res;
  {
    py::gil_scoped_release release;
    res = SimulateTrajectory(o, r, poses, scene ? &*scene : nullptr);
  }
  Eigen::MatrixXd q(static_cast<Eigen::Index>(res.q.size()), r.dof());
  for (size_t i = 0; i < res.q.size(); ++i) q.row(static_cast<Eigen::Index>(i)) = res.q[i];
  py::list problems;
  for (const auto& s : res.steps) {
    if (!s.passed()) {
      problems.append(py::dict(py::arg("index") = s.index, py::arg("t") = s.t_s,
                               py::arg("problem") = s.problem));
    }
  }
  py::dict d;
  d["passed"] = res.passed;
  d["failing_step"] = res.failing_step;
  d["t"] = Out(std::vector<double>(res.t_s));
  d["q"] = Out(std::move(q));
  d["problems"] = problems;
  d["max_position_error_m"] = res.max_position_error_m;
  d["summary"] = res.summary;
  d["json"] = SimulationToJson(res, r).dump(2);
  return d;
}

}  // namespace

void BindRobot(py::module_& m) {
  py::class_<RobotModel>(m, "Robot",
                         "A serial arm, optionally with a gripper: 'puma560', 'manus', 'spider', "
                         "'ARM+GRIPPER' (e.g. 'puma560+barrett'), or a DH .json / .urdf path.")
      .def(py::init(&RobotFromName), py::arg("name_or_path"))
      .def_readonly("name", &RobotModel::name)
      .def_readonly("source", &RobotModel::source)
      .def_property_readonly("dof", &RobotModel::dof)
      .def_property_readonly("joint_names",
                             [](const RobotModel& r) {
                               std::vector<std::string> n;
                               for (const auto& j : r.joints) n.push_back(j.name);
                               return n;
                             })
      .def_property_readonly("prismatic",
                             [](const RobotModel& r) {
                               std::vector<bool> p;
                               for (const auto& j : r.joints) p.push_back(j.prismatic);
                               return p;
                             })
      .def_property_readonly("lower", [](const RobotModel& r) { return Out(r.Lower()); })
      .def_property_readonly("upper", [](const RobotModel& r) { return Out(r.Upper()); })
      .def_property_readonly("max_velocity",
                             [](const RobotModel& r) { return Out(r.MaxVelocity()); })
      .def_property_readonly("has_gripper",
                             [](const RobotModel& r) { return r.gripper.has_value(); })
      .def(
          "home", [](const RobotModel& r) { return Out(r.Home()); }, "mid-range joint vector")
      .def(
          "fk",
          [](const RobotModel& r, const py::object& q) {
            return OutPose(ForwardKinematics(r, Joints(r, q)));
          },
          py::arg("q"), "base_from_tool (4 x 4) at joint vector q (rad; m for prismatic joints)")
      .def(
          "link_frames",
          [](const RobotModel& r, const py::object& q) {
            const auto frames = LinkFrames(r, Joints(r, q));
            std::vector<double> flat;
            for (const auto& f : frames) {
              for (int i = 0; i < 4; ++i) {
                for (int j = 0; j < 4; ++j) flat.push_back(f.matrix()(i, j));
              }
            }
            return Out(std::move(flat)).attr("reshape")(-1, 4, 4);
          },
          py::arg("q"), "base_from_link_0..dof then the tool: (dof + 2, 4, 4)")
      .def(
          "jacobian",
          [](const RobotModel& r, const py::object& q) { return Out(Jacobian(r, Joints(r, q))); },
          py::arg("q"),
          "geometric Jacobian of the tool in the base frame: (6, dof), vx vy vz wx wy wz")
      .def("ik", &IkBinding, py::arg("target"), py::arg("seed") = py::none(),
           py::arg("position_only") = false, py::arg("options") = py::none(),
           "Inverse kinematics (damped least squares within limits, restarts) for a 4 x 4 "
           "base_from_tool target. Options of stage 'ik'. Returns converged, q, "
           "position_error_m, orientation_error_rad, iterations.")
      .def("__repr__", [](const RobotModel& r) {
        return fmt::format("<pbdvr.Robot {} ({} joints{})>", r.name, r.dof(),
                           r.gripper ? ", gripper" : "");
      });
  AddStage("ik", [] { return DescribeStage<IkOptions>("ik"); });
  m.def("known_robots", &KnownRobots, "Arm and composition names in datasets/robots.");
  m.def("simulate", &SimulateBinding, py::arg("robot"), py::arg("t"), py::arg("positions"),
        py::arg("orientations") = py::none(), py::arg("options") = py::none(),
        py::arg("scene") = "",
        "Preview before execution (`pbdvr simulate` of a trajectory): the robot follows "
        "waypoints (t (n,), positions (n, 3) in the world, orientations (n, 4) qw qx qy qz or "
        "None for tool-down) by IK, checking reach, limits, speeds and collisions with the "
        "scene JSON. Options of stage 'simulate' ({'simulate.base_x_m': -0.5}). Returns passed, "
        "failing_step, t, q (n, dof), problems, max_position_error_m, summary, json.");
  AddStage("simulate", [] { return DescribeStage<SimulateOptions>("simulate"); });
}

}  // namespace pbdvr::python

// Sessions (the SQLite store) and demonstrations: tables as NumPy arrays, demonstrations from
// sessions, demonstrations CSVs or arrays.

#include <optional>

#include <fmt/format.h>

#include "common.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/session/inspect.h"
#include "pbdvr/session/plain_text.h"
#include "pbdvr/session/session.h"

namespace pbdvr::python {
namespace {

using session::Demonstration;
using session::SessionReader;

py::dict TrackerTable(const SessionReader& s, std::optional<int64_t> device,
                      std::optional<int> station) {
  std::vector<int64_t> dev, t_ns;
  std::vector<int> st;
  std::vector<Eigen::Vector3d> pos;
  std::vector<double> quat;  // w, x, y, z per sample
  {
    py::gil_scoped_release release;
    s.ForEachTrackerSample(
        [&](const session::TrackerSample& x) {
          dev.push_back(x.device_id);
          st.push_back(x.station);
          t_ns.push_back(x.t_ns);
          pos.push_back(x.position_m);
          for (double q :
               {x.orientation.w(), x.orientation.x(), x.orientation.y(), x.orientation.z()}) {
            quat.push_back(q);
          }
        },
        {}, device, station);
  }
  std::vector<double> t_s(t_ns.size());
  for (size_t i = 0; i < t_ns.size(); ++i) t_s[i] = t_ns[i] * 1e-9;
  py::dict d;
  d["device_id"] = OutInts(dev);
  d["station"] = OutInts(st);
  d["t_ns"] = OutInts(t_ns);
  d["t"] = Out(std::move(t_s));
  d["position"] = Out(std::move(pos));
  d["orientation"] = Out(std::move(quat)).attr("reshape")(-1, 4);
  return d;
}

py::dict GloveTable(const SessionReader& s, std::optional<int64_t> device) {
  std::vector<int64_t> dev, t_ns;
  std::vector<double> angles;
  size_t width = 0;
  {
    py::gil_scoped_release release;
    s.ForEachGloveSample(
        [&](const session::GloveSample& g) {
          if (t_ns.empty()) width = g.angles_rad.size();
          if (g.angles_rad.size() != width) {
            Fail(
                "{}: glove samples with {} and {} angles cannot share one array (pass "
                "device_id)",
                s.path(), width, g.angles_rad.size());
          }
          dev.push_back(g.device_id);
          t_ns.push_back(g.t_ns);
          angles.insert(angles.end(), g.angles_rad.begin(), g.angles_rad.end());
        },
        {}, device);
  }
  std::vector<double> t_s(t_ns.size());
  for (size_t i = 0; i < t_ns.size(); ++i) t_s[i] = t_ns[i] * 1e-9;
  py::dict d;
  d["device_id"] = OutInts(dev);
  d["t_ns"] = OutInts(t_ns);
  d["t"] = Out(std::move(t_s));
  d["angles"] =
      Out(std::move(angles))
          .attr("reshape")(static_cast<py::ssize_t>(t_ns.size()), static_cast<py::ssize_t>(width));
  return d;
}

py::dict EventsTable(const SessionReader& s) {
  std::vector<int64_t> t_ns;
  std::vector<double> t_s;
  py::list kind, object, data;
  for (const auto& e : s.Events()) {
    t_ns.push_back(e.t_ns);
    t_s.push_back(e.t_ns * 1e-9);
    kind.append(e.kind);
    object.append(e.object);
    data.append(e.data_json);
  }
  py::dict d;
  d["t_ns"] = OutInts(t_ns);
  d["t"] = Out(std::move(t_s));
  d["kind"] = kind;
  d["object"] = object;
  d["data_json"] = data;
  return d;
}

py::list ObjectsTable(const SessionReader& s) {
  py::list out;
  for (const auto& o : s.Objects()) {
    py::dict d;
    d["name"] = o.name;
    d["role"] = o.role;
    d["shape"] = o.shape;
    d["size_json"] = o.size_json;
    d["initial_pose"] = OutPose(o.initial_pose);
    out.append(d);
  }
  return out;
}

py::dict ObjectPosesTable(const SessionReader& s, const std::string& object) {
  std::vector<int64_t> t_ns;
  py::list names;
  std::vector<double> poses;  // 16 per pose, row-major
  for (const auto& p : s.ObjectPoses({}, object)) {
    t_ns.push_back(p.t_ns);
    names.append(p.object);
    const Eigen::Matrix4d m = p.world_from_object.matrix();
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) poses.push_back(m(i, j));
    }
  }
  py::dict d;
  d["t_ns"] = OutInts(t_ns);
  d["object"] = names;
  d["world_from_object"] = Out(std::move(poses)).attr("reshape")(-1, 4, 4);
  return d;
}

Demonstration MakeDemo(const py::handle& positions, const py::handle& t, int index,
                       const std::string& source, const std::string& object, double rate_hz) {
  if (!(rate_hz > 0)) throw UsageError(fmt::format("rate_hz must be positive, got {}", rate_hz));
  Demonstration d;
  d.index = index;
  d.source = source;
  d.object = object;
  d.position_m = ToPoints(positions, "positions");
  if (t.is_none()) {
    for (size_t i = 0; i < d.position_m.size(); ++i) d.t_s.push_back(i / rate_hz);
  } else {
    d.t_s = ToDoubles(t, "t");
    if (d.t_s.size() != d.position_m.size()) {
      Fail("t: {} times for {} positions", d.t_s.size(), d.position_m.size());
    }
    for (size_t i = 1; i < d.t_s.size(); ++i) {
      if (!(d.t_s[i] > d.t_s[i - 1])) Fail("t: time {} does not increase (sample {})", d.t_s[i], i);
    }
  }
  return d;
}

// A NumPy view of a demonstration's samples, kept alive by the Python object `self`.
py::array PositionsView(const py::object& self) {
  auto& d = self.cast<Demonstration&>();
  const py::ssize_t n = static_cast<py::ssize_t>(d.position_m.size()), s = sizeof(double);
  return py::array_t<double>({n, py::ssize_t{3}}, {3 * s, s},
                             n ? d.position_m.front().data() : nullptr, self);
}

py::array TimesView(const py::object& self) {
  auto& d = self.cast<Demonstration&>();
  return py::array_t<double>({static_cast<py::ssize_t>(d.t_s.size())}, {sizeof(double)},
                             d.t_s.data(), self);
}

}  // namespace

void BindSession(py::module_& m) {
  py::class_<Demonstration>(m, "Demonstration",
                            "One demonstration: the grasped object's path between a grasp and "
                            "its release (eq. 2.3), or one demo of a demonstrations CSV.")
      .def(py::init(&MakeDemo), py::arg("positions"), py::arg("t") = py::none(),
           py::arg("index") = 0, py::arg("source") = "", py::arg("object") = "",
           py::arg("rate_hz") = 100.0,
           "From an (n, 3) array of x, y, z in metres; t in seconds (strictly increasing), or "
           "equally spaced at rate_hz when omitted (as a CSV without a t column).")
      .def_readonly("source", &Demonstration::source, "file it came from")
      .def_readonly("index", &Demonstration::index, "demo id (CSV) or grasp ordinal (session)")
      .def_readonly("object", &Demonstration::object, "grasped object ('' for CSV input)")
      .def_property_readonly("positions", &PositionsView, "(n, 3) view of x, y, z (m)")
      .def_property_readonly("t", &TimesView, "(n,) view of times (s from the start)")
      .def("__len__", [](const Demonstration& d) { return d.position_m.size(); })
      .def("__repr__", [](const Demonstration& d) {
        return fmt::format("<pbdvr.Demonstration {} of {} ({} samples)>", d.index,
                           d.source.empty() ? "arrays" : d.source, d.position_m.size());
      });

  py::class_<SessionReader>(m, "Session", "A session file (SQLite, schema 1), read only.")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def_property_readonly("path", &SessionReader::path)
      .def_property_readonly("schema_version", &SessionReader::schema_version)
      .def("meta", &SessionReader::Meta, "the meta table as a dict")
      .def(
          "devices",
          [](const SessionReader& s) {
            py::list out;
            for (const auto& d : s.Devices()) {
              out.append(py::dict(py::arg("id") = d.id, py::arg("kind") = d.kind,
                                  py::arg("model") = d.model, py::arg("port") = d.port,
                                  py::arg("rate_hz") = d.rate_hz,
                                  py::arg("config_json") = d.config_json));
            }
            return out;
          },
          "the devices table as a list of dicts")
      .def("time_span", &SessionReader::TimeSpan, "(first, last) sample or event time, ns")
      .def("tracker", &TrackerTable, py::arg("device_id") = py::none(),
           py::arg("station") = py::none(),
           "tracker_samples as arrays: device_id, station, t_ns, t (s), position (n, 3; m, "
           "transmitter frame), orientation (n, 4; qw qx qy qz)")
      .def("glove", &GloveTable, py::arg("device_id") = py::none(),
           "glove_samples as arrays: device_id, t_ns, t (s), angles (n, sensors; rad)")
      .def("events", &EventsTable, "events: t_ns, t (s) arrays; kind, object, data_json lists")
      .def("objects", &ObjectsTable,
           "objects: list of dicts name, role, shape, size_json, initial_pose (4 x 4)")
      .def("object_poses", &ObjectPosesTable, py::arg("object") = "",
           "object_poses: t_ns, object, world_from_object (n, 4, 4)")
      .def(
          "transform",
          [](const SessionReader& s, const std::string& parent,
             const std::string& child) -> py::object {
            const auto t = s.Transform(parent, child);
            return t ? py::object(OutPose(*t)) : py::object(py::none());
          },
          py::arg("parent"), py::arg("child"),
          "parent_from_child (4 x 4) by chaining frames rows, or None when not linked")
      .def(
          "demonstrations",
          [](const SessionReader& s, int station) {
            py::gil_scoped_release release;
            return session::ExtractDemonstrations(s, station);
          },
          py::arg("station") = 1, "one Demonstration per grasp/release pair (eq. 2.3)")
      .def(
          "summary", [](const SessionReader& s) { return session::SessionSummary(s); },
          "the text of `pbdvr info`");

  m.def(
      "load_demonstrations",
      [](const py::object& inputs, double rate_hz, bool planar) {
        std::vector<std::string> paths;
        if (py::isinstance<py::str>(inputs)) {
          paths.push_back(py::cast<std::string>(inputs));
        } else {
          paths = py::cast<std::vector<std::string>>(inputs);
        }
        session::DemoCsvOptions o;
        o.rate_hz = rate_hz;
        o.planar = planar;
        // The caller's arguments: usage errors, as on the command line (the library throws Error).
        RequireValid(session::CheckDemonstrationInputs(paths));
        RequireValid(o.Check());
        py::gil_scoped_release release;
        return session::LoadDemonstrations(paths, o);
      },
      py::arg("inputs"), py::arg("rate_hz") = 100.0, py::arg("planar") = false,
      "Demonstrations from session files and/or demonstrations CSVs (demo,[t,]x,y,z; planar: "
      "x,y with z = 0), as `pbdvr demos` reads them.");
  m.def(
      "write_demonstrations_csv",
      [](const std::string& path, const std::vector<Demonstration>& demos) {
        session::WriteDemonstrationsCsv(path, demos);
      },
      py::arg("path"), py::arg("demos"), "Writes demo,t,x,y,z (atomically).");
  m.def(
      "import_csv",
      [](const std::vector<std::string>& files, const std::string& out, double rate_hz, bool planar,
         bool overwrite) {
        session::ImportOptions o;
        o.rate_hz = rate_hz;
        o.planar = planar;
        o.overwrite = overwrite;
        RequireValid(session::CheckImportCsv(files, o));  // the caller's usage errors
        py::gil_scoped_release release;
        session::ImportCsv(files, out, o);
      },
      py::arg("files"), py::arg("output"), py::arg("rate_hz") = 100.0, py::arg("planar") = false,
      py::arg("overwrite") = false, "`pbdvr import`: a session file from plain-text CSVs.");
  m.def(
      "validate_session",
      [](const std::string& path, const py::object& options) {
        auto o = ResolveOptions<session::ValidateOptions>(options, "validate");
        RequireValid(o.Check());
        return session::ValidateSession(path, o);
      },
      py::arg("path"), py::arg("options") = py::none(),
      "`pbdvr validate`: the problem lines (empty list when the session is clean).");
  AddStage("validate", [] { return DescribeStage<session::ValidateOptions>("validate"); });
}

}  // namespace pbdvr::python

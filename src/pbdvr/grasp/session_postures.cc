#include "pbdvr/grasp/session_postures.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/core/options.h"
#include "pbdvr/session/session.h"

namespace pbdvr::grasp {

std::string SessionPostureOptions::Check() const {
  if (station < 1 || station > 4) return "postures.station must be 1..4";
  if (!(contact_window_s >= 0.0 && contact_window_s < 10.0)) {
    return "postures.contact_window_s must be in [0, 10)";
  }
  if (!(max_glove_gap_s > 0.0)) return "postures.max_glove_gap_s must be > 0";
  return {};
}

void SessionPostureOptions::Describe(OptionRegistry& r, std::string_view s) {
  r.Add(s, "station", &station, "tracker station on the hand (1..4)");
  r.Add(s, "contact_window_s", &contact_window_s, "contacts within this time of a grasp count (s)");
  r.Add(s, "max_glove_gap_s", &max_glove_gap_s,
        "largest time between a grasp and its glove sample (s)");
}

namespace {

JointAngles GloveAngles(const std::vector<double>& a, const std::string& where) {
  JointAngles out{};
  if (a.size() == kNumJoints) {
    std::copy(a.begin(), a.end(), out.begin());
  } else if (a.size() == 18) {
    // 18-sensor order (PROTOCOLS.md) into the 22-sensor order, DIPs from the coupling.
    auto dip = [](double pip) { return 0.32 * pip * pip + 0.17 * pip; };
    const int map18[18] = {0, 1, 2, 3, 4, 5, 7, 8, 10, 11, 12, 14, 15, 16, 18, 19, 20, 21};
    for (int i = 0; i < 18; ++i) out[static_cast<size_t>(map18[i])] = a[static_cast<size_t>(i)];
    out[6] = dip(out[5]);
    out[9] = dip(out[8]);
    out[13] = dip(out[12]);
    out[17] = dip(out[16]);
  } else {
    Fail("{}: glove sample has {} angles (expected 22 or 18)", where, a.size());
  }
  for (double v : out) {
    if (!std::isfinite(v)) Fail("{}: glove angle is not finite", where);
  }
  return out;
}

int LabelFromData(const Json& data) {
  for (const char* key : {"label", "grasp"}) {
    if (!data.contains(key)) continue;
    const Json& v = data[key];
    if (v.is_number_integer()) return ParseGraspLabel(std::to_string(v.get<int>()));
    if (v.is_string()) return ParseGraspLabel(v.get<std::string>());
  }
  return 0;
}

}  // namespace

std::vector<Posture> PosturesFromSession(const SessionPostureOptions& options,
                                         const std::string& path) {
  if (const std::string why = options.Check(); !why.empty()) throw Error(why);
  const session::SessionReader reader(path);
  const auto meta = reader.Meta();
  std::string subject = meta.count("subject") ? meta.at("subject") : "";
  if (subject.empty()) subject = std::filesystem::path(path).stem().string();
  const Eigen::Isometry3d world_from_transmitter =
      reader.Transform("world", "transmitter").value_or(Eigen::Isometry3d::Identity());
  std::vector<session::Event> grasps;
  for (const auto& e : reader.Events()) {
    if (e.kind == "grasp") grasps.push_back(e);
  }
  if (grasps.empty()) Fail("{}: no grasp events", path);
  const int64_t window_ns = static_cast<int64_t>(std::llround(options.contact_window_s * 1e9));
  const int64_t gap_ns = static_cast<int64_t>(std::llround(options.max_glove_gap_s * 1e9));
  std::vector<Posture> out;
  for (size_t i = 0; i < grasps.size(); ++i) {
    const session::Event& g = grasps[i];
    const std::string where =
        fmt::format("{}: grasp event {} (t = {:.3f} s)", path, i + 1, g.t_ns * 1e-9);
    Posture p;
    p.subject = subject;
    p.trial = static_cast<int>(i + 1);
    Json data = Json::object();
    try {
      data = Json::parse(g.data_json.empty() ? "{}" : g.data_json);
    } catch (const std::exception&) {
      Fail("{}: event data is not JSON", where);
    }
    if (data.contains("trial") && data["trial"].is_number_integer())
      p.trial = data["trial"].get<int>();
    p.label = LabelFromData(data);
    // Last glove sample at or before the grasp.
    std::optional<session::GloveSample> glove;
    reader.ForEachGloveSample([&](const session::GloveSample& s) { glove = s; },
                              {g.t_ns - gap_ns, g.t_ns + 1});
    if (!glove)
      Fail("{}: no glove sample within {} s before the grasp", where, options.max_glove_gap_s);
    p.angles_rad = GloveAngles(glove->angles_rad, where);
    // Hand orientation: the last tracker sample at or before the grasp (any within the gap).
    std::optional<session::TrackerSample> tracker;
    reader.ForEachTrackerSample([&](const session::TrackerSample& s) { tracker = s; },
                                {g.t_ns - gap_ns, g.t_ns + 1}, {}, options.station);
    std::map<std::string, session::Contact> nearest;
    for (const auto& c : reader.Contacts({g.t_ns - window_ns, g.t_ns + window_ns + 1})) {
      if (!g.object.empty() && c.object != g.object) continue;
      if (HandPartIndex(c.hand_part) < 0)
        Fail("{}: unknown hand part '{}' in contacts", where, c.hand_part);
      auto it = nearest.find(c.hand_part);
      if (it == nearest.end() ||
          std::llabs(c.t_ns - g.t_ns) < std::llabs(it->second.t_ns - g.t_ns)) {
        nearest[c.hand_part] = c;
      }
    }
    p.contacts = static_cast<int>(nearest.size());
    if (tracker) {
      const Eigen::Matrix3d world_from_hand =
          world_from_transmitter.rotation() * tracker->orientation.normalized().toRotationMatrix();
      for (int part = 0; part < kNumHandParts; ++part) {
        auto it = nearest.find(std::string(HandParts()[static_cast<size_t>(part)]));
        if (it == nearest.end()) continue;
        const Eigen::Vector3d n = it->second.normal_world;
        if (!n.allFinite() || n.norm() < 1e-9)
          Fail("{}: contact normal of {} is not a direction", where, it->first);
        p.normals.push_back(
            {it->first, (world_from_hand.transpose() * n.normalized()).normalized()});
      }
    }
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace pbdvr::grasp

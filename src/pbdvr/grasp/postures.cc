#include "pbdvr/grasp/postures.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include <fmt/format.h>

#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/grasp/glove_plausibility.h"

namespace pbdvr::grasp {
namespace {

// The joint columns present, as a mask of a known layout: the 18 core joints are required,
// the four DIP joints come all or none (18- or 22-sensor glove), index_abduction is optional.
JointMask JointColumns(const CsvTable& t, std::array<int, kNumJointSlots>& col) {
  JointMask have = 0;
  for (int j = 0; j < kNumJointSlots; ++j) {
    col[static_cast<size_t>(j)] = t.Column(JointNames()[static_cast<size_t>(j)]);
    if (col[static_cast<size_t>(j)] >= 0) have |= JointMask{1} << j;
  }
  const bool any_dip = (have & kDipJoints) != 0;
  const JointMask need = any_dip ? kJoints22 : kJoints18;
  if ((have & need) != need) {
    Fail(
        "{}: missing joint column(s): {} (a postures CSV holds the joints of an 18-sensor "
        "(no DIP), 22-sensor or 23-angle CyberGlove, by column name)",
        t.source, JointList(need & ~have));
  }
  return have;
}

PostureSet FromTable(const CsvTable& t, const PostureReadOptions& o) {
  const bool require_labels = o.require_labels;
  const Taxonomy& taxonomy = o.taxonomy ? *o.taxonomy : ThesisTaxonomy();
  if (o.angle_units != "rad" && o.angle_units != "deg") {
    throw Error("angle units must be rad or deg, not '" + o.angle_units + "'");
  }
  const double to_rad = o.angle_units == "deg" ? std::numbers::pi / 180.0 : 1.0;
  PostureSet set;
  set.source = t.source;
  set.taxonomy = taxonomy;
  if (t.num_rows() == 0) Fail("{}: no posture rows", t.source);
  const int c_subject = t.RequireColumn("subject");
  const int c_trial = t.RequireColumn("trial");
  const int c_label = require_labels ? t.RequireColumn("label") : t.Column("label");
  std::array<int, kNumJointSlots> c_joint{};
  set.joints = JointColumns(t, c_joint);
  const int c_contacts = t.Column("contacts");
  struct Slot {
    int part, x, y, z;
  };
  std::vector<Slot> slots;
  for (int i = 1;; ++i) {
    Slot s{t.Column(fmt::format("part{}", i)), t.Column(fmt::format("n{}x", i)),
           t.Column(fmt::format("n{}y", i)), t.Column(fmt::format("n{}z", i))};
    const int present = (s.part >= 0) + (s.x >= 0) + (s.y >= 0) + (s.z >= 0);
    if (present == 0) break;
    if (present != 4) {
      Fail("{}: contact {} needs all of part{}, n{}x, n{}y, n{}z", t.source, i, i, i, i, i);
    }
    slots.push_back(s);
  }
  for (size_t r = 0; r < t.num_rows(); ++r) {
    Posture p;
    p.source_line = t.lines[r];
    p.subject = t.Text(r, c_subject);
    if (p.subject.empty()) t.FailAt(r, c_subject, "empty subject");
    const int64_t trial = t.Integer(r, c_trial);
    if (trial < 0 || trial > 1000000) t.FailAt(r, c_trial, "trial out of range");
    p.trial = static_cast<int>(trial);
    if (c_label >= 0) {
      const std::string& text = t.Text(r, c_label);
      p.label = taxonomy.Parse(text);
      if (p.label == 0 && (require_labels || !text.empty())) {
        t.FailAt(r, c_label,
                 fmt::format("unknown grasp label '{}' (taxonomy '{}': {})", text, taxonomy.name,
                             taxonomy.List(4)));
      }
    }
    for (int j = 0; j < kNumJointSlots; ++j) {
      if (!HasJoint(set.joints, j)) continue;
      p.angles_rad[static_cast<size_t>(j)] = to_rad * t.Number(r, c_joint[static_cast<size_t>(j)]);
    }
    if (c_contacts >= 0 && !t.Text(r, c_contacts).empty()) {
      const int64_t n = t.Integer(r, c_contacts);
      if (n < 0 || n > 1000) t.FailAt(r, c_contacts, "contact count must be 0..1000");
      p.contacts = static_cast<int>(n);
    }
    for (const Slot& s : slots) {
      const bool empty = t.Text(r, s.part).empty() && t.Text(r, s.x).empty() &&
                         t.Text(r, s.y).empty() && t.Text(r, s.z).empty();
      if (empty) continue;
      ContactNormal cn;
      cn.part = t.Text(r, s.part);
      if (HandPartIndex(cn.part) < 0) {
        t.FailAt(r, s.part,
                 fmt::format("unknown hand part '{}' (palm, thumb_distal, "
                             "index_middle, ...)",
                             cn.part));
      }
      const Eigen::Vector3d n(t.Number(r, s.x), t.Number(r, s.y), t.Number(r, s.z));
      if (n.norm() < 1e-9) t.FailAt(r, s.x, "contact normal is zero");
      cn.normal_hand = n.normalized();
      p.normals.push_back(std::move(cn));
    }
    set.postures.push_back(std::move(p));
  }
  if (o.plausibility_check) CheckGloveAnglesPlausible(set);
  return set;
}

}  // namespace

PostureSet ReadPosturesCsv(const std::string& path, const PostureReadOptions& options) {
  return FromTable(ReadCsv(path), options);
}

PostureSet ParsePosturesCsv(const std::string& text, const std::string& source,
                            const PostureReadOptions& options) {
  return FromTable(ParseCsv(text, source), options);
}

PostureSet ReadPosturesCsv(const std::string& path, bool require_labels) {
  PostureReadOptions o;
  o.require_labels = require_labels;
  return ReadPosturesCsv(path, o);
}

PostureSet ParsePosturesCsv(const std::string& text, const std::string& source,
                            bool require_labels) {
  PostureReadOptions o;
  o.require_labels = require_labels;
  return ParsePosturesCsv(text, source, o);
}

std::string PosturesToCsv(const std::vector<Posture>& postures, JointMask joints) {
  size_t slots = 0;
  bool any_contacts = false;
  for (const auto& p : postures) {
    slots = std::max(slots, p.normals.size());
    any_contacts |= p.contacts >= 0;
  }
  std::ostringstream out;
  CsvWriter w(out);
  std::vector<std::string> header = {"subject", "trial", "label"};
  for (int j = 0; j < kNumJointSlots; ++j) {
    if (HasJoint(joints, j)) header.emplace_back(JointNames()[static_cast<size_t>(j)]);
  }
  if (any_contacts || slots > 0) header.emplace_back("contacts");
  for (size_t i = 1; i <= slots; ++i) {
    header.push_back(fmt::format("part{}", i));
    header.push_back(fmt::format("n{}x", i));
    header.push_back(fmt::format("n{}y", i));
    header.push_back(fmt::format("n{}z", i));
  }
  w.Row(header);
  for (const auto& p : postures) {
    w << p.subject << p.trial << (p.label > 0 ? std::to_string(p.label) : std::string());
    for (int j = 0; j < kNumJointSlots; ++j) {
      if (HasJoint(joints, j)) w << p.angles_rad[static_cast<size_t>(j)];
    }
    if (any_contacts || slots > 0) {
      w << (p.contacts >= 0 ? std::to_string(p.contacts) : std::string());
    }
    for (size_t i = 0; i < slots; ++i) {
      if (i < p.normals.size()) {
        const auto& n = p.normals[i];
        w << n.part << n.normal_hand.x() << n.normal_hand.y() << n.normal_hand.z();
      } else {
        w << ""
          << ""
          << ""
          << "";
      }
    }
    w.End();
  }
  return out.str();
}

}  // namespace pbdvr::grasp

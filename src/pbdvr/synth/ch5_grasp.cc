// `ch5-grasp` (thesis section 5.3.2): the grasp-recognition data set; model in ch5_grasp.h and
// datasets/README.md ("Synthetic grasp model").

#include "pbdvr/synth/ch5_grasp.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/core/random.h"
#include "pbdvr/session/session.h"
#include "pbdvr/synth/device_noise.h"
#include "pbdvr/synth/motion.h"
#include "pbdvr/synth/registry.h"

namespace pbdvr::synth {
namespace {

using grasp::kNumGrasps;
using grasp::kNumHandParts;
using grasp::kNumJoints;
using Joints = std::array<double, kNumJoints>;
constexpr double kDeg = std::numbers::pi / 180.0;

// Hand frame (hand model's palm frame): x toward the middle finger, y toward the thumb, z out of
// the back of the hand; objects sit at -z. Normals point from the object to the hand part.
// Wrap normals lie in the x-z plane at angle theta from +z (palm = 0, wrapping past +x to -z).
Eigen::Vector3d Wrap(double theta_deg, double spread_deg = 0.0) {
  const Eigen::Vector3d n(std::sin(theta_deg * kDeg), 0.0, std::cos(theta_deg * kDeg));
  return Eigen::AngleAxisd(spread_deg * kDeg, Eigen::Vector3d::UnitZ()) * n;
}
// A fingertip pad around an object held in front of the palm: direction at `deg` in the palm
// plane, slightly toward the back of the hand.
Eigen::Vector3d Pad(double deg) {
  return Eigen::Vector3d(std::cos(deg * kDeg), std::sin(deg * kDeg), 0.15).normalized();
}

using ContactPattern = std::array<std::optional<Eigen::Vector3d>, kNumHandParts>;

int Part(std::string_view name) { return grasp::HandPartIndex(name); }

const std::array<ContactPattern, kNumGrasps>& Patterns() {
  static const std::array<ContactPattern, kNumGrasps> patterns = [] {
    std::array<ContactPattern, kNumGrasps> p{};
    const char* fingers[4] = {"index", "middle", "ring", "pinky"};
    auto set = [&](int label, const std::string& part, const Eigen::Vector3d& n) {
      p[static_cast<size_t>(label - 1)][static_cast<size_t>(Part(part))] = n.normalized();
    };
    // 1 hook: middle and distal phalanges of the four fingers around a handle; no thumb, no palm.
    for (auto f : fingers) {
      set(1, std::string(f) + "_middle", Wrap(110));
      set(1, std::string(f) + "_distal", Wrap(170));
    }
    // 2 lateral pinch: side opposition, thumb pad against the radial side of the index.
    set(2, "thumb_middle", {0.2, 0.98, 0.0});
    set(2, "thumb_distal", {0.0, 1.0, 0.1});
    set(2, "index_middle", {0.0, -1.0, 0.0});
    set(2, "index_distal", {0.3, -0.95, 0.0});
    // 3 power sphere: palm plus the spread fingers wrapped around a ball (not the pinky base).
    const double spread3[4] = {15, 0, -15, -30};
    set(3, "palm", {0, 0, 1});
    set(3, "thumb_middle", {-0.5, 0.6, -0.6});
    set(3, "thumb_distal", {-0.4, 0.3, -0.87});
    for (int f = 0; f < 4; ++f) {
      if (f < 3) set(3, std::string(fingers[f]) + "_proximal", Wrap(70, spread3[f]));
      set(3, std::string(fingers[f]) + "_middle", Wrap(120, spread3[f]));
      set(3, std::string(fingers[f]) + "_distal", Wrap(165, spread3[f]));
    }
    // 4 large diameter: palm opposition around a large cylinder, fingers less closed.
    set(4, "palm", {0, 0, 1});
    set(4, "thumb_middle", {-0.4, 0.6, -0.7});
    set(4, "thumb_distal", {-0.3, 0.4, -0.87});
    for (auto f : fingers) {
      set(4, std::string(f) + "_proximal", Wrap(60));
      set(4, std::string(f) + "_middle", Wrap(100));
      set(4, std::string(f) + "_distal", Wrap(140));
    }
    // 5 medium wrap: palm opposition, fingers wrapped around a cylinder across the palm.
    set(5, "palm", {0, 0, 1});
    set(5, "thumb_middle", {-0.6, 0.4, -0.7});
    set(5, "thumb_distal", {-0.5, 0.1, -0.86});
    for (int f = 0; f < 4; ++f) {
      set(5, std::string(fingers[f]) + "_proximal", Wrap(80));
      set(5, std::string(fingers[f]) + "_middle", Wrap(140));
      if (f < 3) set(5, std::string(fingers[f]) + "_distal", Wrap(200));
    }
    // 6 precision sphere: five pads around a ball, plus the middle phalanges of index and middle.
    const double pad6[5] = {120, 30, 345, 300, 255};
    set(6, "thumb_distal", Pad(pad6[0]));
    for (int f = 0; f < 4; ++f) set(6, std::string(fingers[f]) + "_distal", Pad(pad6[f + 1]));
    set(6, "index_middle", (Pad(30) + Eigen::Vector3d(0, 0, 0.8)).normalized());
    set(6, "middle_middle", (Pad(345) + Eigen::Vector3d(0, 0, 0.8)).normalized());
    // 7 tripod: pad opposition with three virtual fingers at 120 degrees.
    set(7, "thumb_distal", Pad(120));
    set(7, "index_distal", Pad(0));
    set(7, "middle_distal", Pad(240));
    // 8..11 prismatic precision: the thumb against 4, 3, 2 or 1 fingers (two virtual fingers).
    const double pads[4][4] = {
        {320, 300, 280, 265}, {315, 300, 285, 0}, {305, 295, 0, 0}, {300, 0, 0, 0}};
    for (int g = 0; g < 4; ++g) {
      set(8 + g, "thumb_distal", Pad(120));
      for (int f = 0; f < 4 - g; ++f)
        set(8 + g, std::string(fingers[f]) + "_distal", Pad(pads[g][f]));
    }
    return p;
  }();
  return patterns;
}

double Distance(const Joints& a, const Joints& b) {
  double d = 0;
  for (int j = 0; j < kNumJoints; ++j) d += std::pow(a[j] - b[j], 2);
  return std::sqrt(d);
}

// Direction used when a part collides that has no nominal normal in either grasp.
Eigen::Vector3d FallbackNormal(int part) {
  for (int label : {3, 4, 5, 6}) {
    const auto& n = Patterns()[static_cast<size_t>(label - 1)][static_cast<size_t>(part)];
    if (n) return *n;
  }
  return Eigen::Vector3d::UnitZ();
}

struct SubjectStyle {
  Joints offset{};
  std::array<int, kNumGrasps> neighbour{};  // label of the habitual neighbour per grasp
  std::array<double, kNumGrasps> habit{};   // habitual drift (rad)
};

SubjectStyle DrawStyle(const Ch5GraspModel& m, const GraspSkill& skill, Rng& rng) {
  SubjectStyle s;
  for (double& o : s.offset) o = rng.Normal(0.0, skill.offset_sd_rad);
  const auto& P = GraspPrototypes();
  for (int c = 0; c < kNumGrasps; ++c) {
    double total = 0;
    std::array<double, kNumGrasps> w{};
    for (int n = 0; n < kNumGrasps; ++n) {
      if (n == c) continue;
      w[n] = std::exp(-Distance(P[c], P[n]) / m.similarity_scale_rad);
      total += w[n];
    }
    double u = rng.Uniform() * total;
    int pick = c == 0 ? 1 : 0;
    for (int n = 0; n < kNumGrasps; ++n) {
      if (n == c) continue;
      pick = n;
      if ((u -= w[n]) <= 0) break;
    }
    s.neighbour[c] = pick + 1;
    s.habit[c] = std::abs(rng.Normal(0.0, skill.habit_sd_rad));
  }
  return s;
}

grasp::Posture DrawTrial(const Ch5GraspModel& m, const GraspSkill& skill, const SubjectStyle& style,
                         const std::string& subject, int trial, int label, Rng& rng) {
  const auto& P = GraspPrototypes();
  const int c = label - 1, n = style.neighbour[c] - 1;
  const double d = Distance(P[c], P[n]);
  const double drift = std::max(0.0, style.habit[c] + rng.Normal(0.0, skill.trial_sd_rad));
  const double lambda = std::min(0.95, drift / d);
  grasp::Posture p;
  p.subject = subject;
  p.trial = trial;
  p.label = label;
  for (int j = 0; j < kNumJoints; ++j) {
    p.angles_rad[j] = (1 - lambda) * P[c][j] + lambda * P[n][j] + style.offset[j] +
                      rng.Normal(0.0, skill.noise_sd_rad);
  }
  const double mu = std::clamp(
      (lambda - m.contact_lambda_on) / (m.contact_lambda_full - m.contact_lambda_on), 0.0, 1.0);
  const auto& pc = Patterns()[c];
  const auto& pn = Patterns()[n];
  p.contacts = 0;
  for (int part = 0; part < kNumHandParts; ++part) {
    const double touch = (1 - mu) * (pc[part] ? 1.0 : 0.0) + mu * (pn[part] ? 1.0 : 0.0);
    bool touching = rng.Uniform() < touch;
    touching =
        touching ? !rng.Bernoulli(skill.miss_probability) : rng.Bernoulli(skill.extra_probability);
    if (!touching) continue;
    ++p.contacts;
    Eigen::Vector3d a = pc[part] ? *pc[part] : (pn[part] ? *pn[part] : FallbackNormal(part));
    Eigen::Vector3d b = pn[part] ? *pn[part] : a;
    Eigen::Vector3d normal = ((1 - mu) * a + mu * b);
    if (normal.norm() < 1e-6) normal = a;
    normal.normalize();
    const double s = skill.normal_noise_deg * kDeg;
    normal = (normal + rng.NormalVector3(s)).normalized();
    p.normals.push_back({std::string(grasp::HandParts()[part]), normal});
  }
  return p;
}

std::string SubjectsCsv(const std::vector<GraspSubject>& subjects) {
  std::ostringstream out;
  CsvWriter w(out);
  w.Row({"subject", "experienced", "sex"});
  for (const auto& s : subjects) w.Row({s.id, s.experienced ? "1" : "0", s.sex});
  return out.str();
}

std::string RunCh5Grasp(const GeneratorRequest& request) {
  if (request.out.empty()) throw Error("ch5-grasp writes a folder: give -o DIR");
  if (std::filesystem::exists(request.out) && !request.overwrite) {
    Fail("{}: exists (use --overwrite to replace it)", request.out);
  }
  const Ch5GraspModel model;
  const Ch5GraspData data = MakeCh5GraspData(model, request.random_seed);
  AtomicDir dir(request.out);
  WriteFileAtomic(dir.Path("training.csv"), grasp::PosturesToCsv(data.training.postures));
  WriteFileAtomic(dir.Path("postures.csv"), grasp::PosturesToCsv(data.test.postures));
  WriteFileAtomic(dir.Path("subjects.csv"), SubjectsCsv(data.subjects));
  Json prototypes = Json::object();
  for (int c = 0; c < kNumGrasps; ++c) {
    Json joints = Json::object();
    for (int j = 0; j < kNumJoints; ++j)
      joints[std::string(grasp::JointNames()[j])] = GraspPrototypes()[c][j];
    prototypes[std::to_string(c + 1)] = joints;
  }
  WriteJsonFile(dir.Path("model.json"),
                Json{{"generator", "ch5-grasp"},
                     {"seed", request.random_seed},
                     {"documentation", "datasets/README.md, Synthetic grasp model"},
                     {"prototypes_rad", prototypes}});
  WriteCh5GraspDemoSession(dir.Path("demo.db"), request.random_seed);
  dir.Commit();
  return fmt::format(
      "wrote {}: {} subjects, {} test trials (postures.csv), {} training postures "
      "(training.csv), demo.db with 2 grasp demonstrations",
      request.out, data.subjects.size(), data.test.postures.size(), data.training.postures.size());
}

}  // namespace

const std::array<Joints, kNumGrasps>& GraspPrototypes() {
  // Joints: thumb rotation, MCP, IP, abduction | index MCP PIP DIP | middle MCP PIP DIP,
  // middle-index abduction | ring MCP PIP DIP, ring-middle abduction | pinky MCP PIP DIP,
  // pinky-ring abduction | palm arch, wrist pitch, wrist yaw. The middle, ring and pinky MCP
  // sensors read almost the same in every grasp (figure 5.3: the joints the variance analysis
  // drops).
  static const std::array<Joints, kNumGrasps> p = {{
      {0.15, 0.10, 0.10, 0.10, 0.20, 1.45, 0.95, 0.42, 1.50, 1.00,  0.00,
       0.41, 1.50, 1.00, 0.00, 0.40, 1.45, 0.95, 0.00, 0.10, -0.60, 0.30},
      {0.70, 0.50, 0.60, 0.40, 0.90, 1.10, 0.55, 0.46, 1.30, 0.80, 0.10,
       0.46, 1.35, 0.85, 0.10, 0.45, 1.35, 0.85, 0.10, 0.40, 0.10, 0.35},
      {0.90, 0.50, 0.60, 0.65, 0.85, 1.00, 0.55, 0.47, 1.05, 0.60, 0.30,
       0.46, 1.05, 0.60, 0.30, 0.45, 1.00, 0.55, 0.35, 0.55, 0.05, 0.05},
      {0.85, 0.30, 0.30, 0.65, 0.45, 0.55, 0.25, 0.43, 0.60, 0.30, 0.20,
       0.43, 0.60, 0.30, 0.20, 0.42, 0.55, 0.30, 0.25, 0.40, 0.45, 0.55},
      {0.80, 0.50, 0.65, 0.50, 0.85, 1.15, 0.60, 0.47, 1.20, 0.65, 0.10,
       0.47, 1.20, 0.65, 0.10, 0.46, 1.15, 0.60, 0.10, 0.50, 0.15, 0.30},
      {1.05, 0.48, 0.50, 0.85, 0.80, 0.85, 0.45, 0.45, 0.90, 0.50,  0.45,
       0.45, 0.85, 0.45, 0.45, 0.44, 0.80, 0.45, 0.50, 0.65, -0.15, -0.10},
      {1.10, 0.50, 0.50, 0.80, 0.70, 0.80, 0.40, 0.45, 0.85, 0.45,  0.45,
       0.46, 1.35, 0.85, 0.20, 0.45, 1.40, 0.85, 0.20, 0.45, -0.45, -0.35},
      {0.95, 0.45, 0.45, 0.70, 0.80, 0.85, 0.45, 0.46, 0.90, 0.50, 0.22,
       0.45, 0.90, 0.50, 0.22, 0.44, 0.85, 0.45, 0.25, 0.50, 0.05, -0.05},
      {1.00, 0.45, 0.35, 0.65, 0.80, 0.75, 0.40, 0.46, 0.80, 0.40,  0.12,
       0.45, 0.80, 0.45, 0.12, 0.45, 1.40, 0.85, 0.20, 0.35, -0.30, -0.55},
      {1.05, 0.50, 0.45, 0.75, 0.72, 0.85, 0.45, 0.46, 0.90, 0.45,  0.15,
       0.46, 1.35, 0.85, 0.15, 0.45, 1.40, 0.85, 0.20, 0.42, -0.45, -0.35},
      {0.95, 0.60, 0.65, 0.60, 1.00, 0.95, 0.55, 0.47, 1.50, 1.00,  0.05,
       0.47, 1.55, 1.05, 0.05, 0.46, 1.55, 1.05, 0.05, 0.25, -0.60, -0.10},
  }};
  return p;
}

Ch5GraspData MakeCh5GraspData(const Ch5GraspModel& model, uint64_t seed) {
  Ch5GraspData data;
  data.training.source = "ch5-grasp training";
  data.test.source = "ch5-grasp postures";
  data.subjects = {{"e1", true, "male"}, {"e2", true, "female"}};
  for (int i = 1; i <= 10; ++i)
    data.subjects.push_back({fmt::format("s{:02d}", i), false, i <= 5 ? "male" : "female"});
  for (size_t k = 0; k < data.subjects.size(); ++k) {
    const GraspSubject& s = data.subjects[k];
    const GraspSkill& skill = s.experienced ? model.experienced : model.inexperienced;
    Rng rng = Rng::Derive(seed, 1000 + k);
    const SubjectStyle style = DrawStyle(model, skill, rng);
    if (s.experienced) {
      int trial = 0;
      for (int c = 1; c <= kNumGrasps; ++c) {
        for (int r = 0; r < model.training_repetitions; ++r) {
          data.training.postures.push_back(DrawTrial(model, skill, style, s.id, ++trial, c, rng));
        }
      }
    }
    std::vector<int> order;
    for (int c = 1; c <= kNumGrasps; ++c) {
      for (int r = 0; r < model.trials_per_grasp; ++r) order.push_back(c);
    }
    rng.Shuffle(order);
    for (size_t t = 0; t < order.size(); ++t) {
      data.test.postures.push_back(
          DrawTrial(model, skill, style, s.id, static_cast<int>(t + 1), order[t], rng));
    }
  }
  return data;
}

void WriteCh5GraspDemoSession(const std::string& path, uint64_t seed) {
  Rng rng = Rng::Derive(seed, 77);
  const Ch5GraspModel model;
  const SubjectStyle style = DrawStyle(model, model.experienced, rng);
  auto writer = session::SessionWriter::Create(path);
  writer->SetMeta("subject", "e1");
  writer->SetMeta("generator", "ch5-grasp");
  writer->SetMeta("notes",
                  "two grasp demonstrations (thumb-2 finger on a cylinder, tripod on a sphere)");
  const Eigen::Isometry3d world_from_transmitter(Eigen::Translation3d(0.0, 0.0, -0.02));
  writer->AddFrame({"transmitter", "world", world_from_transmitter});
  session::DeviceInfo glove_dev{0, "glove", "CyberGlove 22", "synth", 50.0, R"({"sensors":22})"};
  session::DeviceInfo tracker_dev{0, "tracker", "FASTRAK", "synth", 60.0, R"({"stations":[1]})"};
  const int64_t glove_id = writer->AddDevice(glove_dev);
  const int64_t tracker_id = writer->AddDevice(tracker_dev);
  const auto calib = DefaultGloveCalibration(glove_id, kNumJoints);
  for (const auto& c : calib) writer->AddCalibration(c);
  FastrakModel fastrak;
  fastrak.rate_hz = 60.0;
  CyberGloveModel cyber;
  cyber.rate_hz = 50.0;
  struct Demo {
    int label;
    std::string object, shape, size;
    Eigen::Vector3d object_m;
  };
  const std::vector<Demo> demos = {
      {10, "cylinder", "cylinder", R"({"radius":0.02,"height":0.12})", {0.45, 0.10, 0.16}},
      {7, "sphere", "sphere", R"({"radius":0.03})", {0.40, -0.15, 0.05}}};
  for (const auto& d : demos) {
    session::ObjectInfo o{d.object, "graspable", d.shape, d.size,
                          Eigen::Isometry3d(Eigen::Translation3d(d.object_m))};
    writer->AddObject(o);
  }
  // The hand's palm frame at the grasp: x forward (+x world), z up (back of the hand up), so the
  // object is below the palm; the receiver is aligned with it 6 cm above the object.
  int64_t t0_ns = 0;
  for (size_t k = 0; k < demos.size(); ++k) {
    const Demo& d = demos[k];
    const Eigen::Vector3d grasp_pos = d.object_m + Eigen::Vector3d(-0.02, 0.0, 0.06);
    const Eigen::Vector3d start = grasp_pos + Eigen::Vector3d(-0.25, 0.15 * (k ? -1 : 1), 0.15);
    const Eigen::Vector3d via = 0.5 * (start + grasp_pos) + Eigen::Vector3d(0.0, 0.0, 0.08);
    const Eigen::Quaterniond q_start(Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitY()));
    const Eigen::Quaterniond q_end(Eigen::AngleAxisd(k ? -0.3 : 0.3, Eigen::Vector3d::UnitZ()));
    MotionOptions motion;
    motion.dwell_s = 0.2;
    const auto samples =
        HumanMotion({start, via, grasp_pos}, fastrak.rate_hz, motion, rng, q_start, q_end);
    writer->AddEvent({t0_ns, "trial_start", "", Json{{"trial", k + 1}}.dump()});
    const grasp::Posture target =
        DrawTrial(model, model.experienced, style, "e1", static_cast<int>(k + 1), d.label, rng);
    const double duration = samples.back().t_s;
    for (const auto& s : samples) {
      const Eigen::Isometry3d world_from_receiver =
          Eigen::Translation3d(s.position_m) * s.orientation;
      session::TrackerSample m =
          MeasureTracker(world_from_transmitter.inverse() * world_from_receiver,
                         t0_ns + static_cast<int64_t>(std::llround(s.t_s * 1e9)), 1, fastrak, rng);
      m.device_id = tracker_id;
      writer->AddTrackerSample(m);
    }
    // Preshape: the hand closes from open toward the grasp posture during the approach.
    for (double t = 0; t <= duration + 1e-9; t += 1.0 / cyber.rate_hz) {
      const double f = std::clamp(t / duration, 0.0, 1.0);
      const double closure = f * f * (3 - 2 * f);
      std::vector<double> angles(kNumJoints);
      for (int j = 0; j < kNumJoints; ++j) angles[j] = closure * target.angles_rad[j];
      writer->AddGloveSample(MeasureGlove(angles,
                                          t0_ns + static_cast<int64_t>(std::llround(t * 1e9)),
                                          glove_id, calib, cyber, rng));
    }
    const int64_t grasp_ns = t0_ns + static_cast<int64_t>(std::llround(duration * 1e9)) + 1'000'000;
    const Eigen::Matrix3d world_from_hand = samples.back().orientation.toRotationMatrix();
    for (const auto& n : target.normals) {
      session::Contact c;
      c.t_ns = grasp_ns;
      c.object = d.object;
      c.hand_part = n.part;
      c.point_world = d.object_m;
      c.normal_world = world_from_hand * n.normal_hand;
      writer->AddContact(c);
    }
    writer->AddEvent(
        {grasp_ns, "grasp", d.object, Json{{"label", d.label}, {"trial", k + 1}}.dump()});
    writer->AddEvent({grasp_ns + 500'000'000, "release", d.object, "{}"});
    writer->AddEvent({grasp_ns + 600'000'000, "trial_end", "", "{}"});
    t0_ns = grasp_ns + 2'000'000'000;
  }
  writer->Close();
}

std::vector<Generator> Ch5GraspGenerators() {
  return {{"ch5-grasp", "folder",
           "thesis 5.3.2 grasp recognition: 2 experienced + 10 inexperienced subjects x 44 trials, "
           "training repetitions, a demo session",
           RunCh5Grasp}};
}

}  // namespace pbdvr::synth

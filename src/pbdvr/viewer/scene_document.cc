#include "pbdvr/viewer/scene_document.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/viewer/document_builder.h"

namespace pbdvr::viewer {
namespace fs = std::filesystem;

std::string ViewOptions::Check() const {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) return "view.rate_hz must be positive";
  if (base64_min_values < 1) return "view.base64_min_values must be at least 1";
  if (curve_samples < 2) return "view.curve_samples must be at least 2";
  for (const std::string& why :
       {hand.Check(), grasp.Check(), recognition.Check(), simulate.Check()}) {
    if (!why.empty()) return why;
  }
  return {};
}

void ViewOptions::Describe(OptionRegistry& r, std::string_view s) {
  r.Add(s, "rate_hz", &rate_hz, "display rate of tracks (Hz; decimation for display only)");
  r.Alias(fmt::format("{}.rate_hz", s), fmt::format("{}.rate", s));
  r.Add(s, "base64_min_values", &base64_min_values,
        "arrays with at least this many numbers are sent as base64 float32");
  r.Add(s, "curve_samples", &curve_samples, "points sampled on each NURBS for drawing");
  hand.Describe(r, "hand");
  grasp.Describe(r, "grasp");
  recognition.Describe(r, "recognition");
  simulate.Describe(r, "simulate");
}

std::string_view InputKindName(InputKind kind) {
  switch (kind) {
    case InputKind::kSession:
      return "session";
    case InputKind::kLearn:
      return "learn folder";
    case InputKind::kCurve:
      return "curve";
    case InputKind::kTrajectory:
      return "trajectory";
    case InputKind::kSimulation:
      return "simulation folder";
    case InputKind::kMobilePlan:
      return "mobile plan";
    case InputKind::kScene:
      return "scene";
    case InputKind::kDemos:
      return "demonstrations CSV";
  }
  return "?";
}

namespace {

InputKind FolderKind(const std::string& path) {
  const fs::path p(path);
  if (fs::is_regular_file(p / "summary.json") && fs::is_regular_file(p / "clusters.csv")) {
    return InputKind::kLearn;
  }
  if (fs::is_regular_file(p / "joints.json") && fs::is_regular_file(p / "verdict.json")) {
    return InputKind::kSimulation;
  }
  Fail(
      "{}: a folder that is neither a `pbdvr learn` output (summary.json, clusters.csv) nor a "
      "`pbdvr simulate` output (joints.json, verdict.json)",
      path);
}

InputKind JsonKind(const std::string& path) {
  Json j;
  try {
    j = Json::parse(ReadFile(path));
  } catch (const Json::exception& e) {
    Fail("{}: not valid JSON ({})", path, e.what());
  }
  if (!j.is_object()) Fail("{}: not a viewer input (a JSON object was expected)", path);
  const std::string format = j.value("format", "");
  if (format.rfind("pbdvr-mobile-plan", 0) == 0) return InputKind::kMobilePlan;
  if (j.contains("waypoints") && j.contains("curve")) return InputKind::kTrajectory;
  if (j.contains("knots") && j.contains("control_points")) return InputKind::kCurve;
  if (j.contains("objects") && j["objects"].is_array()) return InputKind::kScene;
  Fail("{}: unknown JSON input (expected a curve, trajectory, mobile plan or scene)", path);
}

}  // namespace

InputKind DetectInputKind(const std::string& path) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (ec || !fs::exists(status)) Fail("{}: no such file or folder", path);
  if (fs::is_directory(status)) return FolderKind(path);
  RequireRegularFile(path, "a session, JSON or CSV file, or an output folder");
  if (session::IsSessionFile(path)) return InputKind::kSession;
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".json") return JsonKind(path);
  if (ext == ".csv") return InputKind::kDemos;
  Fail(
      "{}: unknown input (expected a .db session, a .json curve/trajectory/plan/scene, a "
      "demonstrations .csv, or a learn or simulate output folder)",
      path);
}

Json BuildSceneDocument(const ViewOptions& options, const std::vector<std::string>& paths) {
  if (paths.empty()) Fail("no input to view");
  if (const auto why = options.Check(); !why.empty()) throw Error(why);
  std::vector<std::pair<std::string, InputKind>> inputs;
  std::vector<std::string> demo_csvs;
  bool has_learn = false;
  for (const auto& p : paths) {
    inputs.emplace_back(p, DetectInputKind(p));
    if (inputs.back().second == InputKind::kDemos) demo_csvs.push_back(p);
    has_learn |= inputs.back().second == InputKind::kLearn;
  }
  DocumentBuilder b(options);
  for (const auto& [path, kind] : inputs) {
    b.AddSource(path);
    switch (kind) {
      case InputKind::kSession:
        AddSession(b, path);
        break;
      case InputKind::kLearn:
        AddLearnFolder(b, path, demo_csvs);
        break;
      case InputKind::kCurve:
        AddCurveFile(b, path);
        break;
      case InputKind::kTrajectory:
        AddTrajectoryFile(b, path);
        break;
      case InputKind::kSimulation:
        AddSimulationFolder(b, path);
        break;
      case InputKind::kMobilePlan:
        AddMobilePlan(b, path);
        break;
      case InputKind::kScene:
        AddSceneFile(b, path);
        break;
      case InputKind::kDemos:
        // With a learn folder the demonstrations are drawn by it, coloured by cluster.
        if (!has_learn) AddDemosCsv(b, path);
        break;
    }
  }
  std::string title;
  for (const auto& p : paths)
    title += (title.empty() ? "" : " + ") + fs::path(p).filename().string();
  return b.Finish(title);
}

// ---- numeric arrays

namespace {
constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

int Base64Value(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}
}  // namespace

std::string Base64Encode(std::string_view bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t v =
        (uint8_t(bytes[i]) << 16) | (uint8_t(bytes[i + 1]) << 8) | uint8_t(bytes[i + 2]);
    for (int k = 3; k >= 0; --k) out.push_back(kAlphabet[(v >> (6 * k)) & 63]);
  }
  const size_t rest = bytes.size() - i;
  if (rest > 0) {
    uint32_t v = uint8_t(bytes[i]) << 16;
    if (rest == 2) v |= uint8_t(bytes[i + 1]) << 8;
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(rest == 2 ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

std::string Base64Decode(std::string_view text) {
  if (text.size() % 4 != 0) Fail("base64: length {} is not a multiple of 4", text.size());
  std::string out;
  out.reserve(text.size() / 4 * 3);
  for (size_t i = 0; i < text.size(); i += 4) {
    uint32_t v = 0;
    int pad = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = text[i + k];
      int d = 0;
      if (c == '=' && i + 4 == text.size() && k >= 2) {
        ++pad;
      } else if (pad > 0 || (d = Base64Value(c)) < 0) {
        Fail("base64: bad character at offset {}", i + k);
      }
      v = (v << 6) | uint32_t(d);
    }
    out.push_back(char((v >> 16) & 255));
    if (pad < 2) out.push_back(char((v >> 8) & 255));
    if (pad < 1) out.push_back(char(v & 255));
  }
  return out;
}

Json EncodeNumbers(const std::vector<double>& values, int base64_min_values, bool float64) {
  if (static_cast<int>(values.size()) < base64_min_values) {
    Json a = Json::array();
    for (double v : values) a.push_back(v);
    return a;
  }
  // Little-endian on every host (the page reads Float32Array/Float64Array, little-endian on
  // every browser platform; the bytes are composed explicitly so a big-endian build agrees).
  const size_t width = float64 ? 8 : 4;
  std::string bytes(values.size() * width, '\0');
  for (size_t i = 0; i < values.size(); ++i) {
    uint64_t u = 0;
    if (float64) {
      std::memcpy(&u, &values[i], 8);
    } else {
      const float f = static_cast<float>(values[i]);
      uint32_t u32;
      std::memcpy(&u32, &f, 4);
      u = u32;
    }
    for (size_t k = 0; k < width; ++k) bytes[width * i + k] = char((u >> (8 * k)) & 255);
  }
  return (float64 ? "f64:" : "f32:") + Base64Encode(bytes);
}

std::vector<double> DecodeNumbers(const Json& j) {
  std::vector<double> out;
  if (j.is_array()) {
    for (const auto& v : j) {
      if (!v.is_number()) Fail("numeric array: an element is not a number");
      out.push_back(v.get<double>());
    }
    return out;
  }
  if (!j.is_string()) Fail("numeric array: expected an array or an \"f32:\"/\"f64:\" string");
  const std::string s = j.get<std::string>();
  const bool f32 = s.rfind("f32:", 0) == 0, f64 = s.rfind("f64:", 0) == 0;
  if (!f32 && !f64) Fail("numeric array: string without an \"f32:\" or \"f64:\" prefix");
  const std::string bytes = Base64Decode(std::string_view(s).substr(4));
  const size_t width = f32 ? 4 : 8;
  if (bytes.size() % width != 0)
    Fail("numeric array: {} bytes is not a whole number of values", bytes.size());
  for (size_t i = 0; i < bytes.size(); i += width) {
    uint64_t u = 0;
    for (size_t k = 0; k < width; ++k) u |= uint64_t(uint8_t(bytes[i + k])) << (8 * k);
    if (f32) {
      const uint32_t u32 = static_cast<uint32_t>(u);
      float f;
      std::memcpy(&f, &u32, 4);
      out.push_back(f);
    } else {
      double d;
      std::memcpy(&d, &u, 8);
      out.push_back(d);
    }
  }
  return out;
}

std::vector<size_t> DecimateIndices(const std::vector<double>& t_s, double rate_hz) {
  std::vector<size_t> kept;
  if (t_s.empty()) return kept;
  if (!(rate_hz > 0.0)) {
    for (size_t i = 0; i < t_s.size(); ++i) kept.push_back(i);
    return kept;
  }
  // One sample per display slot [k / rate, (k + 1) / rate) from the first sample: a minimum
  // spacing of 1 / rate instead would halve a 120 Hz tracker shown at 60 Hz whenever jitter
  // puts every other sample a hair short of the period.
  auto slot = [&](size_t i) {
    return static_cast<int64_t>(std::floor((t_s[i] - t_s[0]) * rate_hz));
  };
  kept.push_back(0);
  for (size_t i = 1; i < t_s.size(); ++i) {
    if (slot(i) > slot(kept.back())) kept.push_back(i);
  }
  const size_t last = t_s.size() - 1;
  if (kept.back() != last) {
    // The last sample must be shown: it takes its slot's place (the first sample keeps its own).
    if (kept.size() > 1 && slot(kept.back()) == slot(last)) kept.pop_back();
    kept.push_back(last);
  }
  return kept;
}

std::vector<double> PoseVector(const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d p = pose.translation();
  Eigen::Quaterniond q(pose.rotation());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;  // one sign per rotation: deterministic output
  return {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
}

Eigen::Isometry3d PhalanxNodePose(const hand::HandSegment& segment) {
  Eigen::Isometry3d segment_from_node = Eigen::Isometry3d::Identity();
  segment_from_node.translate(Eigen::Vector3d(segment.length_m / 2.0, 0.0, 0.0));
  segment_from_node.rotate(Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitY()));
  return segment.world_from_segment * segment_from_node;
}

Eigen::Isometry3d SegmentNodePose(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = (a + b) / 2.0;
  const Eigen::Vector3d d = b - a;
  if (d.norm() > 1e-12) {
    pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d.normalized())
                        .toRotationMatrix();
  }
  return pose;
}

std::string InlinePage(const std::string& index_html, const std::string& viewer_js,
                       const Json& document) {
  static const std::string kScript = "<script src=\"viewer.js\"></script>";
  static const std::string kMarker = "<!--PBDVR_SCENE-->";
  const size_t script = index_html.find(kScript);
  const size_t marker = index_html.find(kMarker);
  if (script == std::string::npos) Fail("viewer page: index.html has no {}", kScript);
  if (marker == std::string::npos) Fail("viewer page: index.html has no {}", kMarker);
  // "</" would end the inline <script> element early (and "<!--" changes how HTML parses
  // it): every "<" is written as the JSON escape \u003c, which only occurs inside strings and
  // reads back as the same string.
  const std::string json = document.dump();
  std::string escaped;
  escaped.reserve(json.size());
  for (char c : json) {
    if (c == '<') {
      escaped += "\\u003c";
    } else {
      escaped.push_back(c);
    }
  }
  // The bundle may contain "</script" inside strings: escape it the same way for the inline copy.
  std::string js;
  js.reserve(viewer_js.size());
  for (size_t i = 0; i < viewer_js.size(); ++i) {
    if (viewer_js.compare(i, 8, "</script") == 0) {
      js += "<\\/script";
      i += 7;
    } else {
      js.push_back(viewer_js[i]);
    }
  }
  const std::string scene_tag =
      "<script id=\"pbdvr-scene\" type=\"application/json\">" + escaped + "</script>";
  const std::string script_tag = "<script>" + js + "</script>";
  // Replace the later one first so the earlier offset stays valid.
  std::string page = index_html;
  if (marker > script) {
    page.replace(marker, kMarker.size(), scene_tag);
    page.replace(script, kScript.size(), script_tag);
  } else {
    page.replace(script, kScript.size(), script_tag);
    page.replace(marker, kMarker.size(), scene_tag);
  }
  return page;
}

}  // namespace pbdvr::viewer

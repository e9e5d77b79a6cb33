#include "pbdvr/capture/glove_calibration.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "pbdvr/core/random.h"
#include "pbdvr/devices/emulator.h"
#include "testing/temp_dir.h"

namespace pbdvr::capture {
namespace {
namespace cg = devices::cyberglove;

cg::Calibration TrueCalibration(int sensors, uint64_t seed) {
  Rng rng(seed);
  cg::Calibration c;
  for (int i = 0; i < sensors; ++i) {
    // Raw values of every posture stay inside 1..255 (no saturation).
    const bool negative = rng.Bernoulli(0.3);
    c.offset.push_back(negative ? rng.Uniform(190, 220) : rng.Uniform(30, 60));
    c.gain.push_back((negative ? -1 : 1) * rng.Uniform(0.012, 0.02));
  }
  return c;
}

// Raw records an ideal glove with calibration `c` gives while each posture is held, with
// Gaussian sensor noise (raw units) before quantisation.
std::vector<std::vector<std::vector<uint8_t>>> Simulate(const cg::Calibration& c,
                                                        const std::vector<Posture>& postures,
                                                        double noise_raw, int per_posture,
                                                        Rng& rng) {
  const int sensors = static_cast<int>(c.gain.size());
  std::vector<std::vector<std::vector<uint8_t>>> out(postures.size());
  for (size_t k = 0; k < postures.size(); ++k) {
    for (int n = 0; n < per_posture; ++n) {
      std::vector<uint8_t> raw(static_cast<size_t>(sensors));
      for (int i = 0; i < sensors; ++i) {
        double angle = postures[k].angles_rad[cg::SensorToAngleIndex(sensors, i)];
        if (!c.right_handed) {
          const int j = cg::SensorToAngleIndex(sensors, i);
          if (j == 3 || j == 10 || j == 14 || j == 18 || j == 21) angle = -angle;
        }
        const double v = c.offset[i] + angle / c.gain[i] + rng.Normal(0, noise_raw);
        raw[i] = static_cast<uint8_t>(std::clamp(std::lround(v), 1L, 255L));
      }
      out[k].push_back(raw);
    }
  }
  return out;
}

TEST(GloveCalibration, RecoversKnownOffsetsAndGains) {
  for (int sensors : {18, 22}) {
    for (bool right : {true, false}) {
      cg::Calibration truth = TrueCalibration(sensors, 3);
      truth.right_handed = right;
      Rng rng(4);
      const auto samples = Simulate(truth, StandardPostures(), 0.8, 200, rng);
      const CalibrationFit fit = FitGloveCalibration(sensors, right, StandardPostures(), samples);
      for (int i = 0; i < sensors; ++i) {
        EXPECT_NEAR(fit.calibration.offset[i], truth.offset[i], 0.6) << i;
        EXPECT_NEAR(fit.calibration.gain[i] / truth.gain[i], 1.0, 0.03) << i;
      }
      // Noise 0.8 raw + quantisation ~ 0.85 raw units: about that times |gain| in rad.
      EXPECT_LT(fit.rms_residual_rad_all, 0.015);
    }
  }
}

TEST(GloveCalibration, TwoPosturesWithoutNoiseGiveTheTwoPointFormula) {
  const std::vector<Posture> two = {StandardPostures()[0], StandardPostures()[1]};
  const int sensors = 22;
  std::vector<std::vector<std::vector<uint8_t>>> samples(2);
  samples[0].push_back(std::vector<uint8_t>(22, 50));
  samples[1].push_back(std::vector<uint8_t>(22, 50));
  // Sensors that the fist moves: raw 50 flat, 50 + 100 * angle in the fist.
  for (int i = 0; i < sensors; ++i) {
    samples[1][0][i] = static_cast<uint8_t>(50 + std::lround(100 * two[1].angles_rad[i]));
  }
  std::vector<Posture> moved = two;
  // Keep only sensors that move (others would be reported): give them a fist angle too.
  for (int i = 0; i < sensors; ++i) {
    if (moved[1].angles_rad[i] == 0) {
      moved[1].angles_rad[i] = 0.5;
      samples[1][0][i] = 100;
    }
  }
  const CalibrationFit fit = FitGloveCalibration(sensors, true, moved, samples);
  for (int i = 0; i < sensors; ++i) {
    // Two-point formula: gain = (a1 - a0) / (r1 - r0), offset = r0 - a0 / gain.
    const double r0 = samples[0][0][i], r1 = samples[1][0][i];
    const double a0 = moved[0].angles_rad[i], a1 = moved[1].angles_rad[i];
    const double gain = (a1 - a0) / (r1 - r0);
    EXPECT_NEAR(fit.calibration.gain[i], gain, 1e-12) << i;
    EXPECT_NEAR(fit.calibration.offset[i], r0 - a0 / gain, 1e-9) << i;
  }
}

TEST(GloveCalibration, ASensorThatDoesNotMoveIsNamed) {
  const cg::Calibration truth = TrueCalibration(22, 5);
  Rng rng(6);
  auto samples = Simulate(truth, StandardPostures(), 0.0, 5, rng);
  for (auto& posture : samples) {
    for (auto& raw : posture) raw[7] = 77;  // middle MCP stuck
  }
  try {
    FitGloveCalibration(22, true, StandardPostures(), samples);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sensor 7 barely changed"), std::string::npos) << e.what();
  }
  EXPECT_THROW(FitGloveCalibration(22, true, StandardPostures(), {}), Error);
}

TEST(GloveCalibration, GuidedSessionOverTheEmulator) {
  const cg::Calibration truth = TrueCalibration(22, 8);
  std::atomic<size_t> current{0};
  const auto& postures = StandardPostures();
  devices::CyberGloveEmulator emu(
      pbdvr::testing::SuiteTempPath("calibration", "glove"), {}, {},
      [&](int64_t) { return cg::AnglesToRaw(postures[current].angles_rad, truth); });
  emu.Start();
  devices::CyberGloveDriver driver(emu.port(), {});
  driver.Open();
  GloveCalibrationOptions o;
  o.settle_s = 0.05;
  o.hold_s = 0.1;
  size_t prompts = 0;
  const CalibrationFit fit = CalibrateGlove(driver, o, postures, [&](const Posture&, size_t k) {
    current = k;
    ++prompts;
  });
  EXPECT_EQ(prompts, postures.size());
  for (int i = 0; i < 22; ++i) {
    // Only quantisation of the raw byte separates the fit from the truth.
    EXPECT_NEAR(fit.calibration.gain[i] / truth.gain[i], 1.0, 0.05) << i;
    EXPECT_NEAR(fit.calibration.offset[i], truth.offset[i], 1.0) << i;
  }
}

TEST(GloveCalibration, FileRoundTripAndBadFiles) {
  const pbdvr::testing::TempDir tmp;
  const std::string dir = tmp.dir();
  const cg::Calibration c = TrueCalibration(18, 2);
  WriteGloveCalibration(dir + "/c.json", c);
  const cg::Calibration back = ReadGloveCalibration(dir + "/c.json");
  EXPECT_EQ(back.offset, c.offset);
  EXPECT_EQ(back.gain, c.gain);
  const auto bad = [&](const std::string& text) {
    std::ofstream(dir + "/bad.json") << text;
    try {
      ReadGloveCalibration(dir + "/bad.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string head = R"({"format":"pbdvr-glove-calibration","version":1,)";
  EXPECT_NE(bad("{").find("bad.json"), std::string::npos);
  EXPECT_NE(bad(R"({"format":"x"})").find("format"), std::string::npos);
  EXPECT_NE(bad(head + R"("sensors":20,"offset":[],"gain":[]})").find("sensors"),
            std::string::npos);
  EXPECT_NE(bad(head + R"("sensors":18,"offset":[1],"gain":[]})").find("offset"),
            std::string::npos);
  std::string zeros = "[";
  for (int i = 0; i < 18; ++i) zeros += i ? ",0" : "0";
  zeros += "]";
  EXPECT_NE(
      bad(head + R"("sensors":18,"offset":)" + zeros + R"(,"gain":)" + zeros + "}").find("gain[0]"),
      std::string::npos);
}

}  // namespace
}  // namespace pbdvr::capture

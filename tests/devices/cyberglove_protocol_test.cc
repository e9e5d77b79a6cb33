#include "pbdvr/devices/cyberglove_protocol.h"

#include <gtest/gtest.h>

#include <cmath>

#include <fmt/format.h>

#include "pbdvr/core/random.h"

namespace pbdvr::devices::cyberglove {
namespace {

Record MakeRecord(int sensors, Rng& rng) {
  Record r;
  for (int i = 0; i < sensors; ++i) r.raw.push_back(static_cast<uint8_t>(rng.UniformInt(1, 255)));
  r.device_time = static_cast<uint32_t>(rng.NextU64());
  r.status = 0x83;
  return r;
}

// The sensor bytes of an encoded plain record (header, bytes, 0x00).
std::vector<uint8_t> MakeRaw(const std::string& encoded) {
  return {encoded.begin() + 1, encoded.end() - 1};
}

std::vector<Record> DecodeAll(const std::string& bytes, const RecordFormat& f, bool bytewise,
                              Decoder* decoder = nullptr) {
  Decoder local(f);
  Decoder& d = decoder ? *decoder : local;
  std::vector<Record> out;
  const auto* p = reinterpret_cast<const uint8_t*>(bytes.data());
  if (bytewise) {
    for (size_t i = 0; i < bytes.size(); ++i) d.Feed(p + i, 1, static_cast<int64_t>(i), &out);
  } else {
    d.Feed(p, bytes.size(), 0, &out);
  }
  return out;
}

TEST(CyberGloveProtocol, StandardMasksCountTheirSensors) {
  EXPECT_EQ(MaskCount(kMask18), 18);
  EXPECT_EQ(MaskCount(kMask22), 22);
  EXPECT_EQ(StandardMask(18), kMask18);
}

TEST(CyberGloveProtocol, PlainRecordSizesMatchTheDocumentation) {
  Rng rng(1);
  EXPECT_EQ(EncodeRecord(MakeRecord(22, rng), RecordFormat{22, false, false}).size(), 24u);
  EXPECT_EQ(EncodeRecord(MakeRecord(18, rng), RecordFormat{18, false, false}).size(), 20u);
}

TEST(CyberGloveProtocol, RoundTripEveryFormat) {
  Rng rng(7);
  for (int sensors : {18, 22}) {
    for (int ts = 0; ts < 2; ++ts) {
      for (int st = 0; st < 2; ++st) {
        const RecordFormat f{sensors, ts == 1, st == 1};
        std::string stream;
        std::vector<Record> sent;
        for (int k = 0; k < 50; ++k) {
          sent.push_back(MakeRecord(sensors, rng));
          stream += EncodeRecord(sent.back(), f);
        }
        for (bool bytewise : {false, true}) {
          const auto got = DecodeAll(stream, f, bytewise);
          ASSERT_EQ(got.size(), sent.size());
          for (size_t k = 0; k < got.size(); ++k) {
            EXPECT_EQ(got[k].raw, sent[k].raw);
            EXPECT_EQ(got[k].header, 'S');
            if (ts) {
              EXPECT_EQ(*got[k].device_time, *sent[k].device_time);
            }
            if (st) {
              EXPECT_EQ(*got[k].status, 0x83);
            }
          }
        }
      }
    }
  }
}

TEST(CyberGloveProtocol, TimestampZeroBytesAreFlaggedNotSent) {
  Record r;
  r.raw.assign(22, 9);
  r.device_time = 0x00120000;  // bytes 00 00 12 00 (little-endian)
  const RecordFormat f{22, true, false};
  const std::string bytes = EncodeRecord(r, f);
  // Only the terminator may be zero.
  EXPECT_EQ(bytes.find('\0'), bytes.size() - 1);
  const auto got = DecodeAll(bytes, f, false);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(*got[0].device_time, 0x00120000u);
}

TEST(CyberGloveProtocol, ResynchronisesAfterGarbageAndCountsIt) {
  Rng rng(3);
  const RecordFormat f{22, false, false};
  std::string stream;
  int valid = 0;
  for (int k = 0; k < 40; ++k) {
    if (k % 3 == 0) stream += std::string("e1S") + '\0' + "\x7f\x53xx";  // stray fragments
    if (k % 5 == 0) {
      std::string cut = EncodeRecord(MakeRecord(22, rng), f);
      cut.erase(5, 2);  // a record that lost two bytes
      stream += cut;
    }
    stream += EncodeRecord(MakeRecord(22, rng), f);
    ++valid;
  }
  Decoder d(f);
  const auto got = DecodeAll(stream, f, false, &d);
  EXPECT_EQ(static_cast<int>(got.size()), valid);
  // The cut records only: a short stray frame such as "e1S" is garbage, not a lost record.
  EXPECT_EQ(d.counters().dropped_records, 8);
  EXPECT_EQ(d.counters().garbage_runs, 14 + 8 - 3);  // k = 0, 15, 30 have both in one run
  EXPECT_GT(d.counters().garbage_bytes, 0);
}

// The FASTRAK decoder once let a stray byte take the next record with it; the glove's frames
// end at 0x00, which no sensor byte can be, so no stray byte (or pair) between two records may
// cost a record here either.
TEST(CyberGloveProtocol, StrayBytesNeverSwallowTheNextRecord) {
  Rng rng(31);
  const RecordFormat f{22, false, false};
  std::string recs[3];
  for (auto& r : recs) r = EncodeRecord(MakeRecord(22, rng), f);
  for (int a = -1; a < 256; ++a) {
    for (int b = 0; b < 256; ++b) {
      std::string stray(1, static_cast<char>(b));
      if (a >= 0) stray.insert(stray.begin(), static_cast<char>(a));
      Decoder d(f);
      const auto got = DecodeAll(recs[0] + stray + recs[1] + recs[2], f, false, &d);
      ASSERT_EQ(got.size(), 3u) << "stray bytes " << a << " " << b;
      ASSERT_EQ(got[1].raw, MakeRaw(recs[1])) << "stray bytes " << a << " " << b;
      ASSERT_EQ(d.counters().dropped_records, 0) << "stray bytes " << a << " " << b;
      ASSERT_LE(d.counters().garbage_runs, 1);
    }
  }
}

// A record that lost 1 to 3 bytes is one dropped record, whatever stray bytes come before it,
// with one exception the protocol cannot detect (no checksum): stray bytes starting with a
// header letter can complete a damaged plain record into a record-shaped frame, which is then
// taken as a record. So: with stray bytes free of header letters the count is exact; with
// them, every damaged record is dropped or misread, and misreads only follow stray bytes.
TEST(CyberGloveProtocol, EachDamagedRecordCountsAsOneLostRecord) {
  for (const RecordFormat f : {RecordFormat{22, false, false}, RecordFormat{18, true, true}}) {
    for (const bool header_letters : {false, true}) {
      SCOPED_TRACE(fmt::format("{} sensors, stray header letters {}", f.values, header_letters));
      Rng rng(32);
      std::string stream;
      int64_t damaged = 0, damaged_after_junk = 0, kept = 0;
      const std::string junk = header_letters ? std::string("e1SG") + '\0' + "02\r\n.-\x7f"
                                              : std::string("e1xy") + '\0' + "02\r\n.-\x7f";
      for (int k = 0; k < 400; ++k) {
        std::string rec = EncodeRecord(MakeRecord(f.values, rng), f);
        const bool stray = rng.Bernoulli(0.3);
        if (stray) {
          // The length before the start: GCC's order of the old call arguments.
          const auto length = static_cast<size_t>(rng.UniformInt(1, 6));
          stream += junk.substr(static_cast<size_t>(rng.UniformInt(0, 5)), length);
        }
        if (rng.Bernoulli(0.25)) {
          const int64_t lose = rng.UniformInt(1, 3);
          for (int64_t i = 0; i < lose; ++i) {
            rec.erase(static_cast<size_t>(rng.UniformInt(1, static_cast<int64_t>(rec.size()) - 2)),
                      1);
          }
          ++damaged;
          damaged_after_junk += stray ? 1 : 0;
        } else {
          ++kept;
        }
        stream += rec;
      }
      for (bool bytewise : {false, true}) {
        Decoder d(f);
        const int64_t misread =
            static_cast<int64_t>(DecodeAll(stream, f, bytewise, &d).size()) - kept;
        EXPECT_EQ(d.counters().dropped_records + misread, damaged);
        EXPECT_GE(misread, 0);
        EXPECT_LE(misread, damaged_after_junk);
        if (!header_letters) {
          EXPECT_EQ(misread, 0);
        }
      }
    }
  }
}

TEST(CyberGloveProtocol, ErrorPairsBeforeTheTerminatorAreReported) {
  Rng rng(4);
  const RecordFormat f{18, false, false};
  Record r = MakeRecord(18, rng);
  r.errors = "s";
  Decoder d(f);
  const auto got = DecodeAll(EncodeRecord(r, f), f, false, &d);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].errors, "s");
  EXPECT_EQ(d.counters().error_reports, 1);
  EXPECT_EQ(DescribeError('s'), "sample rate cannot be sustained");
}

TEST(CyberGloveProtocol, GloveNotConnectedIsCounted) {
  const RecordFormat f{22, false, false};
  Decoder d(f);
  const std::string bytes = std::string("Seg") + '\0' + "S" + '\0';
  EXPECT_TRUE(DecodeAll(bytes, f, false, &d).empty());
  EXPECT_EQ(d.counters().glove_unplugged, 2);
}

TEST(CyberGloveProtocol, AcknowledgementsInTheStreamAreNotGarbage) {
  Rng rng(5);
  const RecordFormat f{22, false, false};
  Decoder d(f);
  const std::string bytes =
      std::string("A") + '\0' + EncodeRecord(MakeRecord(22, rng), f) + "AA" + '\0';
  EXPECT_EQ(DecodeAll(bytes, f, false, &d).size(), 1u);
  EXPECT_EQ(d.counters().acks, 2);
  EXPECT_EQ(d.counters().garbage_bytes, 0);
}

TEST(CyberGloveProtocol, CalibrationIsAffinePerSensor) {
  Calibration c = Calibration::Default(22);
  c.offset[4] = 30;
  c.gain[4] = -0.02;
  std::vector<uint8_t> raw(22, 40);
  raw[4] = 80;
  const auto a = RawToAngles(raw, c);
  ASSERT_EQ(a.size(), 22u);
  EXPECT_DOUBLE_EQ(a[4], (80 - 30) * -0.02);
  EXPECT_DOUBLE_EQ(a[0], 0.0);
}

TEST(CyberGloveProtocol, EighteenSensorGlovesCoupleTheDistalJoints) {
  const Calibration c = Calibration::Default(18);
  std::vector<uint8_t> raw(18, 40);
  raw[5] = 140;  // index PIP = 1.0 rad
  const auto a = RawToAngles(raw, c);
  ASSERT_EQ(a.size(), 22u);
  EXPECT_DOUBLE_EQ(a[5], 1.0);          // index PIP in 22 order
  EXPECT_DOUBLE_EQ(a[6], 0.32 + 0.17);  // index DIP coupled
  EXPECT_DOUBLE_EQ(a[9], 0.0);          // middle DIP from a zero PIP
  EXPECT_DOUBLE_EQ(CoupledDistal(-0.5), -(0.32 * 0.25 + 0.17 * 0.5));
}

TEST(CyberGloveProtocol, LeftHandsMirrorAbductionsAndWristYaw) {
  Calibration c = Calibration::Default(22);
  c.right_handed = false;
  std::vector<uint8_t> raw(22, 60);  // every angle 0.2 rad before mirroring
  const auto a = RawToAngles(raw, c);
  for (int j : {3, 10, 14, 18, 21}) EXPECT_DOUBLE_EQ(a[j], -0.2) << j;
  EXPECT_DOUBLE_EQ(a[4], 0.2);
}

TEST(CyberGloveProtocol, AnglesToRawInvertsRawToAngles) {
  for (int sensors : {18, 22}) {
    Calibration c = Calibration::Default(sensors);
    for (int i = 0; i < sensors; ++i) c.gain[i] = (i % 2 ? -1 : 1) * (0.008 + 0.0005 * i);
    Rng rng(9);
    std::vector<uint8_t> raw(static_cast<size_t>(sensors));
    for (auto& b : raw) b = static_cast<uint8_t>(rng.UniformInt(1, 255));
    EXPECT_EQ(AnglesToRaw(RawToAngles(raw, c), c), raw);
  }
}

TEST(CyberGloveProtocol, CalibrationCheckNamesTheProblem) {
  Calibration c = Calibration::Default(22);
  EXPECT_EQ(c.Check(22), "");
  EXPECT_NE(c.Check(18), "");
  c.gain[3] = std::nan("");
  EXPECT_NE(c.Check(22).find("sensor 3"), std::string::npos);
}

}  // namespace
}  // namespace pbdvr::devices::cyberglove

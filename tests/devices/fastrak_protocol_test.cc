#include "pbdvr/devices/fastrak_protocol.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pbdvr/core/random.h"

namespace pbdvr::devices::fastrak {
namespace {

constexpr double kPi = 3.141592653589793;

std::vector<Record> Decode(const std::string& bytes, const std::vector<int>& items, Format f,
                           Decoder* decoder = nullptr, bool bytewise = false) {
  Decoder local(items, f);
  Decoder& d = decoder ? *decoder : local;
  std::vector<Record> out;
  const auto* p = reinterpret_cast<const uint8_t*>(bytes.data());
  if (bytewise) {
    for (size_t i = 0; i < bytes.size(); ++i) d.Feed(p + i, 1, 0, &out);
  } else {
    d.Feed(p, bytes.size(), 0, &out);
  }
  return out;
}

Record RandomRecord(Rng& rng, int station) {
  Record r;
  r.station = station;
  r.position = rng.UniformVector3(-150, 150);
  // z, y, x, w: GCC's order of the old constructor arguments.
  const double qz = rng.Normal(), qy = rng.Normal(), qx = rng.Normal(), qw = rng.Normal();
  Eigen::Quaterniond q(qw, qx, qy, qz);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;
  r.quaternion = q;
  return r;
}

TEST(FastrakProtocol, DefaultListGives47ByteAsciiLines) {
  EXPECT_EQ(RecordSize({2, 4, 1}, Format::kAscii), 47);
  Record r;
  r.position = Eigen::Vector3d(1, 2, 3);
  EXPECT_EQ(EncodeRecord(r, {2, 4, 1}, Format::kAscii).size(), 47u);
  EXPECT_EQ(RecordSize({2, 11}, Format::kBinary), 3 + 28);
}

TEST(FastrakProtocol, FieldsThatTouchAreParsedByWidth) {
  // "30.01-150.70": two 7-character fields with no blank between them.
  const std::string line =
      std::string("01 ") + "  30.01-150.70-100.00" + " -90.00  45.25-179.99" + "\r\n";
  const auto got = Decode(line, {2, 4, 1}, Format::kAscii);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_DOUBLE_EQ(got[0].position.x(), 30.01);
  EXPECT_DOUBLE_EQ(got[0].position.y(), -150.70);
  EXPECT_DOUBLE_EQ(got[0].position.z(), -100.00);
  EXPECT_DOUBLE_EQ(got[0].euler_deg->x(), -90.00);
  EXPECT_DOUBLE_EQ(got[0].euler_deg->z(), -179.99);
}

TEST(FastrakProtocol, AsciiAndBinaryRoundTrips) {
  Rng rng(11);
  for (Format f : {Format::kAscii, Format::kBinary}) {
    for (const std::vector<int>& items :
         {std::vector<int>{2, 11, 1}, std::vector<int>{2, 4, 1}, std::vector<int>{2, 0, 11, 1}}) {
      std::string stream;
      std::vector<Record> sent;
      for (int k = 0; k < 40; ++k) {
        sent.push_back(RandomRecord(rng, 1 + k % 4));
        stream += EncodeRecord(sent.back(), items, f);
      }
      for (bool bytewise : {false, true}) {
        const auto got = Decode(stream, items, f, nullptr, bytewise);
        ASSERT_EQ(got.size(), sent.size());
        const double pos_tol = f == Format::kAscii ? 0.005 + 1e-9 : 1e-4;
        const double ang_tol = f == Format::kAscii ? 2e-3 : 1e-5;
        for (size_t k = 0; k < got.size(); ++k) {
          EXPECT_EQ(got[k].station, sent[k].station);
          EXPECT_LE((got[k].position - sent[k].position).cwiseAbs().maxCoeff(), pos_tol);
          EXPECT_LE(Orientation(got[k]).angularDistance(*sent[k].quaternion), ang_tol);
        }
      }
    }
  }
}

TEST(FastrakProtocol, EulerMatchesExplicitRotationMatrices) {
  // Independent reference: R = Rz(az) Ry(el) Rx(roll) written out by hand.
  const double az = 30, el = -20, roll = 75;
  const double a = az * kPi / 180, e = el * kPi / 180, r = roll * kPi / 180;
  Eigen::Matrix3d rz, ry, rx;
  rz << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  ry << std::cos(e), 0, std::sin(e), 0, 1, 0, -std::sin(e), 0, std::cos(e);
  rx << 1, 0, 0, 0, std::cos(r), -std::sin(r), 0, std::sin(r), std::cos(r);
  const Eigen::Matrix3d expected = rz * ry * rx;
  const Eigen::Quaterniond q = EulerToQuaternion({az, el, roll});
  EXPECT_LE((q.toRotationMatrix() - expected).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::Vector3d back = QuaternionToEuler(q);
  EXPECT_NEAR(back.x(), az, 1e-9);
  EXPECT_NEAR(back.y(), el, 1e-9);
  EXPECT_NEAR(back.z(), roll, 1e-9);
}

TEST(FastrakProtocol, ResynchronisesOnTheHeader) {
  Rng rng(12);
  std::string stream;
  int valid = 0;
  for (int k = 0; k < 30; ++k) {
    if (k % 4 == 1) stream += "0x7 ..-12\r";  // garbage that starts like a header
    if (k % 6 == 2) stream += "2 E error\r\n";
    std::string rec = EncodeRecord(RandomRecord(rng, 1), {2, 11, 1}, Format::kAscii);
    if (k % 7 == 3) {
      rec.erase(10, 3);  // damaged: must be skipped, not misread
      stream += rec;
      continue;
    }
    stream += rec;
    ++valid;
  }
  Decoder d({2, 11, 1}, Format::kAscii);
  EXPECT_EQ(static_cast<int>(Decode(stream, {2, 11, 1}, Format::kAscii, &d).size()), valid);
  EXPECT_EQ(d.counters().error_records, 5);
  EXPECT_GT(d.counters().garbage_bytes, 0);
}

TEST(FastrakProtocol, BinaryResynchronisesAfterGarbage) {
  Rng rng(13);
  std::string stream;
  for (int k = 0; k < 20; ++k) {
    if (k % 3 == 0) stream += "\x01\xff\x30\x35";
    stream += EncodeRecord(RandomRecord(rng, 2), {2, 11, 1}, Format::kBinary);
  }
  EXPECT_EQ(Decode(stream, {2, 11, 1}, Format::kBinary).size(), 20u);
}

// Every stray byte, and every pair of stray bytes, between two records: the next record is
// always kept and the stray bytes are one counted run with no record lost. Before the fix a
// stray '2' followed by a station digit or a blank was read as the start of a reply line and
// took the next record with it up to its CR LF.
TEST(FastrakProtocol, StrayBytesNeverSwallowTheNextRecord) {
  Rng rng(21);
  for (Format f : {Format::kAscii, Format::kBinary}) {
    const std::vector<int> items = {2, 11, 1};
    std::string recs[3];
    for (auto& r : recs) r = EncodeRecord(RandomRecord(rng, 1), items, f);
    int cases = 0;
    for (int a = -1; a < 256; ++a) {
      for (int b = 0; b < 256; ++b) {
        std::string stray(1, static_cast<char>(b));
        if (a >= 0) stray.insert(stray.begin(), static_cast<char>(a));
        Decoder d(items, f);
        const auto got = Decode(recs[0] + stray + recs[1] + recs[2], items, f, &d);
        ASSERT_EQ(got.size(), 3u) << "stray bytes " << a << " " << b;
        ASSERT_EQ(d.counters().garbage_bytes, static_cast<int64_t>(stray.size()));
        ASSERT_EQ(d.counters().garbage_runs, 1);
        ASSERT_EQ(d.counters().dropped_records, 0);
        ++cases;
      }
    }
    EXPECT_EQ(cases, 257 * 256);
  }
}

// A record that lost 1 to 3 bytes anywhere after its header byte is one lost record, whatever
// stray bytes surround it, and the records on both sides are kept.
TEST(FastrakProtocol, EachDamagedRecordCountsAsOneLostRecord) {
  Rng rng(22);
  const std::vector<int> items = {2, 11, 1};
  int64_t damaged = 0, kept = 0;
  Decoder d(items, Format::kAscii);
  std::string stream;
  for (int k = 0; k < 400; ++k) {
    std::string rec = EncodeRecord(RandomRecord(rng, 1 + k % 2), items, Format::kAscii);
    if (rng.Bernoulli(0.3)) {
      stream += std::string("21S\r\n-.").substr(0, static_cast<size_t>(rng.UniformInt(0, 7)));
    }
    if (rng.Bernoulli(0.25)) {
      const int64_t lose = rng.UniformInt(1, 3);
      for (int64_t i = 0; i < lose; ++i) {
        rec.erase(static_cast<size_t>(rng.UniformInt(1, static_cast<int64_t>(rec.size()) - 2)), 1);
      }
      ++damaged;
    } else {
      ++kept;
    }
    stream += rec;
  }
  stream += EncodeRecord(RandomRecord(rng, 1), items, Format::kAscii);  // closes the last run
  ++kept;
  for (bool bytewise : {false, true}) {
    Decoder dd(items, Format::kAscii);
    EXPECT_EQ(static_cast<int64_t>(Decode(stream, items, Format::kAscii, &dd, bytewise).size()),
              kept);
    EXPECT_EQ(dd.counters().dropped_records, damaged);
  }
}

TEST(FastrakProtocol, RepliesAmidRecordsAreNotGarbage) {
  Rng rng(23);
  const std::vector<int> items = {2, 11, 1};
  const std::string rec = EncodeRecord(RandomRecord(rng, 1), items, Format::kAscii);
  Status st;
  st.firmware = "3.0emu";
  st.system_id = "POLHEMUS FASTRAK";
  Decoder d(items, Format::kAscii);
  const auto got = Decode(rec + "21l1000\r\n" + rec + EncodeStatus(st) + rec + "2 E bad\r\n" + rec,
                          items, Format::kAscii, &d);
  EXPECT_EQ(got.size(), 4u);
  EXPECT_EQ(d.counters().replies, 2);
  EXPECT_EQ(d.counters().error_records, 1);
  EXPECT_EQ(d.counters().garbage_bytes, 0);
  EXPECT_EQ(d.counters().garbage_runs, 0);
}

TEST(FastrakProtocol, TimesNeverPrecedeTheFloor) {
  Rng rng(24);
  const std::vector<int> items = {2, 11, 1};
  const std::string rec = EncodeRecord(RandomRecord(rng, 1), items, Format::kAscii);
  Decoder d(items, Format::kAscii);
  d.set_time_floor_ns(1'000'000);
  std::vector<Record> out;
  const std::string two = rec + rec;
  // Two records read 5 ms after the floor: dated backwards at 86.8 us per byte, the first
  // header would come before the stream could have started.
  d.Feed(reinterpret_cast<const uint8_t*>(two.data()), two.size(), 6'000'000, &out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].t_ns, 1'000'000);  // 6 ms - 107 bytes would be 3.3 ms before the floor
  EXPECT_EQ(out[1].t_ns, 6'000'000 - static_cast<int64_t>(rec.size() - 1) * 86'806);
}

TEST(FastrakProtocol, StatusRecordIs55BytesAndParses) {
  Status s;
  s.station = 1;
  s.flags = 2 | 8;
  s.firmware = "3.0emu";
  s.system_id = "POLHEMUS FASTRAK";
  const std::string bytes = EncodeStatus(s);
  EXPECT_EQ(bytes.size(), 55u);
  const auto back = ParseStatus(bytes);
  ASSERT_TRUE(back);
  EXPECT_TRUE(back->centimetres());
  EXPECT_TRUE(back->continuous());
  EXPECT_FALSE(back->binary());
  EXPECT_EQ(back->firmware, "3.0emu");
  EXPECT_FALSE(ParseStatus(bytes.substr(1)));
}

TEST(FastrakProtocol, UnsupportedItemsAreNamed) {
  EXPECT_EQ(CheckItems({2, 11, 1}), "");
  EXPECT_NE(CheckItems({2, 18}).find("18"), std::string::npos);
  EXPECT_NE(CheckItems({1}), "");
}

}  // namespace
}  // namespace pbdvr::devices::fastrak

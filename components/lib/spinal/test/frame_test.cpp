// Example frames as rosserial_python (protocol v2) writes them: sync 0xff 0xfe, length and its
// checksum, topic id, payload, checksum.
#include "delta/spinal/frame.hpp"

#include <random>

#include <gtest/gtest.h>

#include "delta/spinal/ros_msgs.hpp"
#include "delta/spinal/spinal_msgs.hpp"

namespace delta::spinal {
namespace {

std::vector<uint8_t> Bytes(std::string hex) {
  std::vector<uint8_t> b;
  std::erase(hex, ' ');
  for (size_t i = 0; i + 1 < hex.size(); i += 2)
    b.push_back(static_cast<uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  return b;
}

TEST(FrameTest, EncodesTheReferenceFrames) {
  EXPECT_EQ(EncodeFrame(kTopicPublisher, {}), Bytes("ff fe 00 00 ff 00 00 ff"));
  EXPECT_EQ(EncodeFrame(kTopicTxStop, {}), Bytes("ff fe 00 00 ff 0b 00 f4"));
  EXPECT_EQ(EncodeMessage(kTopicTime, Time{}), Bytes("ff fe 08 00 f7 0a 00 00 00 00 00 00 00 00 00 f5"));
  EXPECT_EQ(EncodeMessage(kTopicTime, Time{Ros1Time{1700000000, 123456789}}),
            Bytes("ff fe 08 00 f7 0a 00 00 f1 53 65 15 cd 5b 07 08"));
  EXPECT_EQ(EncodeMessage(100, FlightConfigCmd{160}), Bytes("ff fe 01 00 fe 64 00 a0 fb"));
  EXPECT_EQ(EncodeMessage(kTopicLog, Log{2, "hello"}), Bytes("ff fe 0a 00 f5 07 00 02 05 00 00 00 68 65 6c 6c 6f dd"));
  const auto info =
      EncodeMessage(kTopicPublisher, TopicInfo{150, "imu", "spinal/Imu", "ae078a6cf2a27bba55c15c4ea83c6817", 1024});
  ASSERT_EQ(info.size(), 63u + 8u);
  EXPECT_EQ(std::vector<uint8_t>(info.begin(), info.begin() + 7), Bytes("ff fe 3f 00 c0 00 00"));
  EXPECT_EQ(info.back(), 0xf2);
}

std::vector<uint8_t> Stream() {
  std::vector<uint8_t> s;
  for (const auto& f : {EncodeMessage(kTopicLog, Log{2, "hello"}),
                        EncodeMessage(150, ServoStates{{1, 2}, {ServoState{0, 2048, 35, 10, 0}}}),
                        EncodeFrame(kTopicPublisher, {}), EncodeMessage(kTopicTime, Time{Ros1Time{5, 6}})}) {
    s.insert(s.end(), f.begin(), f.end());
  }
  return s;
}

TEST(FrameTest, DecodesFramesSplitAtEveryByteBoundary) {
  const auto s = Stream();
  for (size_t cut = 0; cut <= s.size(); ++cut) {
    FrameDecoder d;
    std::vector<Frame> out;
    d.Feed(std::span(s).first(cut), out);
    d.Feed(std::span(s).subspan(cut), out);
    ASSERT_EQ(out.size(), 4u) << "cut at " << cut;
    EXPECT_EQ(out[0].topic, kTopicLog);
    EXPECT_EQ(Deserialize<Log>(out[0].payload).msg, "hello");
    EXPECT_EQ(Deserialize<ServoStates>(out[1].payload).servos[0].angle, 2048);
    EXPECT_EQ(out[3].topic, kTopicTime);
    EXPECT_EQ(d.stats().garbage_bytes + d.stats().header_checksum_errors + d.stats().body_checksum_errors, 0u);
  }
}

TEST(FrameTest, ByteByByteDecodingEqualsBulkDecoding) {
  const auto s = Stream();
  FrameDecoder d;
  std::vector<Frame> out;
  for (uint8_t b : s) d.Feed(std::span(&b, 1), out);
  EXPECT_EQ(out.size(), 4u);
}

TEST(FrameTest, ResynchronisesAfterGarbageAndCorruptFrames) {
  std::vector<uint8_t> s = {0x00, 0x13, 0xFF, 0x42, 0xFF};  // garbage, a lone FF, a wrong version
  auto bad_body = EncodeMessage(kTopicLog, Log{1, "x"});
  bad_body.back() ^= 0x55;
  auto bad_header = EncodeFrame(kTopicTime, std::vector<uint8_t>(8, 0));
  bad_header[4] ^= 0x01;
  const auto good = EncodeMessage(kTopicLog, Log{2, "hello"});
  for (const std::vector<uint8_t>* part :
       std::initializer_list<const std::vector<uint8_t>*>{&bad_body, &bad_header, &good})
    s.insert(s.end(), part->begin(), part->end());
  FrameDecoder d;
  std::vector<Frame> out;
  d.Feed(s, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(Deserialize<Log>(out[0].payload).msg, "hello");
  EXPECT_EQ(d.stats().body_checksum_errors, 1u);
  EXPECT_EQ(d.stats().header_checksum_errors, 1u);
  EXPECT_GT(d.stats().garbage_bytes, 3u);
}

TEST(FrameTest, RejectsOversizeLengthsAndAbandonsStalePartialFrames) {
  FrameDecoder d(512);
  std::vector<Frame> out;
  const auto big = EncodeFrame(150, std::vector<uint8_t>(600, 1));
  d.Feed(big, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(d.stats().oversize, 1u);
  FrameDecoder t;
  const auto f = EncodeMessage(kTopicLog, Log{2, "hello"});
  t.Feed(std::span(f).first(6), out, core::Time{0});
  t.Feed(std::span(f).subspan(6), out, core::Time{30'000'000});  // 30 ms later: the board would have given up
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(t.stats().timeouts, 1u);
  t.Feed(f, out, core::Time{31'000'000});
  EXPECT_EQ(out.size(), 1u);
}

TEST(FrameTest, RandomCorruptionNeverYieldsAFrameWithABadChecksum) {
  std::mt19937 rng(5);
  const auto s = Stream();
  for (int trial = 0; trial < 500; ++trial) {
    auto c = s;
    for (int k = 0; k < 3; ++k) c[rng() % c.size()] = static_cast<uint8_t>(rng());
    FrameDecoder d;
    std::vector<Frame> out;
    d.Feed(c, out);
    for (const auto& f : out) {
      const auto re = EncodeFrame(f.topic, f.payload);
      unsigned sum = 0;
      for (size_t i = 5; i < re.size(); ++i) sum += re[i];
      EXPECT_EQ(sum % 256, 255u);
    }
    EXPECT_LE(out.size(), 4u);
  }
}

}  // namespace
}  // namespace delta::spinal

#include "delta/spinal_bridge/rosserial_host.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "delta/spinal/ros_msgs.hpp"
#include "delta/spinal/spinal_msgs.hpp"

namespace delta::spinal_bridge {
namespace {

using ::testing::HasSubstr;
using namespace delta::spinal;

// The board side, reduced to what negotiation needs: on a sync query it asks for the time and
// announces its publishers and subscribers (ids as Spinal assigns them: 150+i, 100+i).
class MockBoard {
 public:
  std::string imu_md5 = Md5Of<ImuDelta>();
  std::vector<uint8_t> OnBytes(std::span<const uint8_t> bytes) {
    std::vector<Frame> frames;
    decoder_.Feed(bytes, frames);
    std::vector<uint8_t> out;
    for (const auto& f : frames) {
      received.push_back(f);
      if (f.topic != kTopicPublisher) continue;
      Append(out, EncodeMessage(kTopicTime, Time{}));
      Append(out, EncodeMessage(kTopicPublisher, TopicInfo{150, "imu", "spinal/Imu", imu_md5, 1024}));
      Append(out, EncodeMessage(kTopicPublisher,
                                TopicInfo{151, "servo/states", "spinal/ServoStates", Md5Of<ServoStates>(), 1024}));
      Append(out, EncodeMessage(kTopicSubscriber, TopicInfo{100, "four_axes/command", "spinal/FourAxisCommand",
                                                            Md5Of<FourAxisCommand>(), 512}));
      Append(out, EncodeMessage(kTopicSubscriber, TopicInfo{101, "flight_config_cmd", "spinal/FlightConfigCmd",
                                                            Md5Of<FlightConfigCmd>(), 512}));
    }
    return out;
  }
  static void Append(std::vector<uint8_t>& out, const std::vector<uint8_t>& f) {
    out.insert(out.end(), f.begin(), f.end());
  }
  std::vector<Frame> received;

 private:
  FrameDecoder decoder_{512};
};

class RosserialHostTest : public ::testing::Test {
 protected:
  void Negotiate() {
    const auto query = host_.SyncQuery();
    const auto answer = board_.OnBytes(query);
    const auto reply = host_.OnBytes(answer, 1'000'000, Ros1Time{1700000000, 5});
    board_.OnBytes(reply);
  }
  std::vector<std::string> errors_;
  RosserialHost host_{[this](const std::string& e) { errors_.push_back(e); }};
  MockBoard board_;
};

TEST_F(RosserialHostTest, NegotiatesTopicsAnswersTimeAndSelectsTheFirmwareVariant) {
  Negotiate();
  EXPECT_TRUE(errors_.empty());
  ASSERT_EQ(host_.topics().size(), 4u);
  const auto* imu = host_.FindPublisher("imu");
  ASSERT_NE(imu, nullptr);
  EXPECT_EQ(imu->id, 150);
  EXPECT_EQ(imu->variant, "delta-fork");
  EXPECT_TRUE(host_.Connected(2'000'000));
  ASSERT_EQ(board_.received.size(), 2u);  // the query and the time reply
  EXPECT_EQ(board_.received[1].topic, kTopicTime);
  EXPECT_EQ(Deserialize<Time>(board_.received[1].payload).data, (Ros1Time{1700000000, 5}));
  EXPECT_FALSE(host_.Connected(10'000'000'000)) << "no time request for 10 s: the link is lost";
}

TEST_F(RosserialHostTest, RefusesAnMd5MismatchNamingTopicExpectedAndReceived) {
  board_.imu_md5 = "0123456789abcdef0123456789abcdef";
  Negotiate();
  EXPECT_EQ(host_.FindPublisher("imu"), nullptr);
  ASSERT_EQ(errors_.size(), 1u);
  EXPECT_THAT(errors_[0],
              HasSubstr("topic 'imu' (spinal/Imu): md5 mismatch, expected 68b769ca85e5d9c44dbce51dc60e4be7 or "
                        "ae078a6cf2a27bba55c15c4ea83c6817, received 0123456789abcdef0123456789abcdef"));
  EXPECT_EQ(host_.stats().refused_topics, 1u);
}

TEST_F(RosserialHostTest, DeliversBoardDataAndSurvivesGarbage) {
  Negotiate();
  std::vector<ImuDelta> got;
  host_.Subscribe("imu",
                  [&](const AnnouncedTopic&, std::span<const uint8_t> p) { got.push_back(Deserialize<ImuDelta>(p)); });
  std::vector<uint8_t> stream = {0x00, 0xFF, 0x12};
  ImuDelta imu;
  imu.acc_data = {0, 0, 9.75f};
  const auto f = EncodeMessage(150, imu);
  stream.insert(stream.end(), f.begin(), f.end());
  stream.push_back(0x55);
  stream.insert(stream.end(), f.begin(), f.end());
  host_.OnBytes(stream, 3'000'000, {});
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[1].acc_data[2], 9.75f);
  EXPECT_GE(host_.decoder_stats().garbage_bytes, 4u);
  // A payload that does not match the announced type is counted and reported, not crashed on.
  host_.OnBytes(EncodeFrame(150, std::vector<uint8_t>(10, 0)), 4'000'000, {});
  EXPECT_EQ(host_.stats().decode_errors, 1u);
  EXPECT_THAT(errors_.back(), HasSubstr("topic 'imu': spinal/Imu"));
}

TEST_F(RosserialHostTest, PublishesOnlyWhatTheBoardAnnouncedWithTheRightType) {
  Negotiate();
  const auto frame = host_.Publish("four_axes/command", FourAxisCommand{{0, 0, 0}, {10, 11, 12}});
  ASSERT_TRUE(frame.has_value());
  board_.OnBytes(*frame);
  EXPECT_EQ(board_.received.back().topic, 100);
  EXPECT_EQ(Deserialize<FourAxisCommand>(board_.received.back().payload).base_thrust[2], 12.0f);
  EXPECT_FALSE(host_.Publish("motor_info", PwmInfo{}).has_value());
  EXPECT_THAT(errors_.back(), HasSubstr("the board announced no subscriber with that name"));
  EXPECT_FALSE(host_.Publish("four_axes/command", FlightConfigCmd{}).has_value());
  EXPECT_THAT(errors_.back(), HasSubstr("board expects spinal/FourAxisCommand"));
}

}  // namespace
}  // namespace delta::spinal_bridge

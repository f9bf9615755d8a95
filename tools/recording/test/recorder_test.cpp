// Recording and replay over real DDS on loopback: what a writer published is in the file as the
// CDR Cyclone delivered, and comes back out of a replay in another partition; command topics stay
// out of a replay unless asked for; a corrupt recording publishes nothing.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>
#include <unistd.h>

#include "cdr_sample.hpp"
#include "dds_recorder.hpp"
#include "delta/msg/messages.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/topic.hpp"
#include "mcap_replay.hpp"
#include "test_domain.hpp"

namespace delta::recording {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

template <class Pred>
bool WaitFor(Pred p, std::chrono::milliseconds limit = 3000ms) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (!p()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

uint64_t NowNs() {
  return static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
          .count());
}

class RecorderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (fs::temp_directory_path() / ("delta_rec_" + std::to_string(getpid()) + ".mcap")).string();
  }
  void TearDown() override { fs::remove(path_); }

  // Publishes `n` RobotStates and one ModeCommand while recording both; returns when all are in.
  void RecordRobotStates(int n) {
    runtime::Participant pub(testing::TestDds(), {"rec-test-pub", ""});
    runtime::Participant rec(testing::TestDds(), {"rec-test-rec", ""});
    McapWriter w(path_);
    DdsRecorder r(rec,
                  {{std::string(msg::topic::kRobotState), "delta::msg::RobotState", msg::QosClass::kStream},
                   {std::string(msg::topic::kModeCommand), "delta::msg::ModeCommand", msg::QosClass::kRequest}},
                  w);
    runtime::Writer<msg::RobotState> states(pub, msg::topic::kRobotState, msg::QosClass::kStream);
    runtime::Writer<msg::ModeCommand> modes(pub, msg::topic::kModeCommand, msg::QosClass::kRequest);
    ASSERT_TRUE(WaitFor([&] { return states.matched() > 0 && modes.matched() > 0; }));
    for (int i = 0; i < n; ++i) {
      msg::RobotState s{};
      s.header.seq = static_cast<uint32_t>(i + 1);
      s.p_WC_m[0] = 0.01 * i;
      states.Write(s);
      r.Poll(NowNs());
      std::this_thread::sleep_for(1ms);
    }
    msg::ModeCommand c{};
    c.kind = delta_msg_CMD_ARM;
    c.request_id = 77;
    modes.Write(c);
    ASSERT_TRUE(WaitFor([&] {
      r.Poll(NowNs());
      return r.topics()[0].count == static_cast<uint64_t>(n) && r.topics()[1].count == 1;
    })) << "recorded "
        << r.topics()[0].count << " of " << n;
    w.Close();
  }

  std::string path_;
};

TEST_F(RecorderTest, EveryPublishedSampleIsRecordedAsCdrWithTheIdlAsItsSchema) {
  RecordRobotStates(50);
  const McapContents c = ReadMcap(path_);
  ASSERT_TRUE(c.complete) << c.truncation;
  ASSERT_EQ(c.messages.size(), 51u);
  ASSERT_EQ(c.channels.size(), 2u);
  const auto& schema = c.schemas.at(c.channels.at(0).schema_id);
  EXPECT_EQ(schema.name, "delta::msg::RobotState");
  EXPECT_EQ(schema.encoding, "omgidl");
  EXPECT_NE(schema.data.find("struct RobotState"), std::string::npos);
  EXPECT_EQ(schema.data.find("#include"), std::string::npos);
  EXPECT_EQ(c.channels.at(0).message_encoding, "cdr");
  const auto& first = c.messages.front();
  ASSERT_GE(first.data.size(), 4u);
  EXPECT_EQ(first.data[0], 0x00);
  EXPECT_EQ(first.data[1], 0x01);  // XCDR1 little-endian: the types are @final
  EXPECT_GT(first.publish_time_ns, 0u);
}

TEST_F(RecorderTest, AReplayRepublishesIntoAnotherPartitionAndLeavesCommandsOutUnlessAsked) {
  RecordRobotStates(30);
  const McapContents c = ReadMcap(path_);
  McapReplay replay(c, {.rate = 20.0});
  ASSERT_EQ(replay.published().size(), 1u);
  EXPECT_EQ(replay.published()[0].name, msg::topic::kRobotState);
  ASSERT_EQ(replay.skipped_commands().size(), 1u);
  EXPECT_EQ(replay.skipped_commands()[0].name, msg::topic::kModeCommand);
  EXPECT_EQ(replay.message_count(), 30u);

  auto dds = testing::TestDds();
  dds.partition += "-replay";
  runtime::Participant out(dds, {"rec-test-replay", ""});
  runtime::Participant listen(dds, {"rec-test-listen", ""});
  runtime::Reader<msg::RobotState> states(listen, msg::topic::kRobotState, msg::QosClass::kStream, {.depth = 100});
  runtime::Reader<msg::ModeCommand> modes(listen, msg::topic::kModeCommand, msg::QosClass::kRequest);
  // Run waits start_delay_s after creating its writers, so that the reader above is matched
  // before the first best-effort sample goes out. From the file, as `delta replay` does: the
  // messages are published from the mapping.
  McapReplay slow(path_, {.rate = 1.0, .start_delay_s = 0.5});
  EXPECT_EQ(slow.message_count(), 30u);
  EXPECT_TRUE(slow.complete());
  EXPECT_EQ(slow.Run(out, [] { return false; }), 30u);
  std::vector<runtime::Received<msg::RobotState>> got;
  WaitFor([&] {
    states.Take(got, 100);
    return got.size() >= 30;
  });
  ASSERT_EQ(got.size(), 30u);
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].value.header.seq, i + 1);
    EXPECT_DOUBLE_EQ(got[i].value.p_WC_m[0], 0.01 * static_cast<double>(i));
  }
  std::vector<runtime::Received<msg::ModeCommand>> cmds;
  EXPECT_EQ(modes.Take(cmds, 10), 0u) << "a mode request was replayed without being asked for";

  McapReplay with_commands(c, {.rate = 50.0, .include_commands = true});
  EXPECT_EQ(with_commands.published().size(), 2u);
  EXPECT_TRUE(with_commands.skipped_commands().empty());
}

TEST_F(RecorderTest, ACorruptMessageRefusesTheWholeReplayNamingTheMessage) {
  RecordRobotStates(5);
  McapContents c = ReadMcap(path_);
  c.messages[3].data.resize(20);  // cut the body short
  try {
    McapReplay replay(c, {});
    ADD_FAILURE() << "a cut message was accepted for replay";
  } catch (const runtime::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("message 3"), std::string::npos) << what;
    EXPECT_NE(what.find("nothing was published"), std::string::npos) << what;
  }
  EXPECT_THROW(McapReplay(c, {.topics = {"delta/no_such_topic"}}), runtime::ConfigError);
  EXPECT_THROW(McapReplay(c, {.rate = 0.0}), runtime::ConfigError);
}

// One sample of every DELTA type through Cyclone into a recording, decoded back; the file is kept
// at $DELTA_EVERY_TYPE_MCAP when set (the independent reader's test decodes it with Foxglove's).
TEST(RecorderTypesTest, OneSampleOfEveryDeltaTypeIsRecordedAndDecodesBack) {
  const char* keep = std::getenv("DELTA_EVERY_TYPE_MCAP");
  const auto path =
      keep ? std::string(keep)
           : (fs::temp_directory_path() / ("delta_rec_all_" + std::to_string(getpid()) + ".mcap")).string();
  auto topic_of = [](std::string_view type) { return "test/" + std::string(type.substr(type.rfind(':') + 1)); };
  std::vector<TopicSpec> topics;
  msg::ForEachType([&]<class T>() {
    topics.push_back(
        {topic_of(msg::MsgTraits<T>::kName), std::string(msg::MsgTraits<T>::kName), msg::QosClass::kRequest});
  });
  {
    runtime::Participant p(testing::TestDds(), {"rec-test-all", ""});
    McapWriter w(path);
    DdsRecorder r(p, topics, w);
    uint32_t seq = 100;
    msg::ForEachType([&]<class T>() {
      runtime::Writer<T> writer(p, topic_of(msg::MsgTraits<T>::kName), msg::QosClass::kRequest);
      T sample{};
      if constexpr (requires { sample.header.seq; }) sample.header.seq = ++seq;
      writer.Write(sample);
    });
    ASSERT_TRUE(WaitFor([&] {
      r.Poll(NowNs());
      return std::all_of(r.topics().begin(), r.topics().end(), [](const RecordedTopic& t) { return t.count == 1; });
    }));
    w.Close();
  }
  const McapContents c = ReadMcap(path);
  ASSERT_EQ(c.messages.size(), topics.size());
  for (const auto& m : c.messages) {
    const auto& type = topics[m.channel_id].type;
    const auto* desc = DescriptorOf(type);
    std::vector<std::max_align_t> sample(desc->m_size / sizeof(std::max_align_t) + 1);
    std::string why;
    EXPECT_TRUE(DecodeCdr(*desc, m.data, sample.data(), &why)) << type << ": " << why;
  }
  if (!keep) fs::remove(path);
}

TEST(RecorderTypesTest, ATopicOfAForeignTypeIsRefusedByName) {
  runtime::Participant p(testing::TestDds(), {"rec-test-types", ""});
  const auto path = (fs::temp_directory_path() / ("delta_rec_types_" + std::to_string(getpid()) + ".mcap")).string();
  McapWriter w(path);
  try {
    DdsRecorder r(p, {{"lab/thing", "lab::Thing", msg::QosClass::kStream}}, w);
    ADD_FAILURE() << "recorded a type that is not a DELTA type";
  } catch (const runtime::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'lab::Thing'"), std::string::npos) << e.what();
  }
  w.Close();
  fs::remove(path);
}

}  // namespace
}  // namespace delta::recording

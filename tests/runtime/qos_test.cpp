#include <thread>

#include <gtest/gtest.h>

#include "delta/runtime/topic.hpp"
#include "test_domain.hpp"

namespace delta::runtime {
namespace {

using namespace std::chrono_literals;

bool EventuallyMatched(const auto& reader, uint32_t n = 1) {
  for (int i = 0; i < 200; ++i) {
    if (reader.matched() >= n) return true;
    std::this_thread::sleep_for(5ms);
  }
  return false;
}

TEST(QosTest, StreamReaderWithDepthMatchesStreamWriter) {
  Participant p(testing::TestDds(), {"qos", ""});
  Writer<msg::MocapPose> w(p, "delta/test/qos1", QosClass::kStream);
  Reader<msg::MocapPose> r(p, "delta/test/qos1", QosClass::kStream, ReaderOptions{64});
  EXPECT_TRUE(EventuallyMatched(r));
}

TEST(QosTest, ReliableReaderDoesNotMatchBestEffortWriter) {
  Participant p(testing::TestDds(), {"qos", ""});
  Writer<msg::MocapPose> w(p, "delta/test/qos2", QosClass::kStream);
  Reader<msg::MocapPose> r(p, "delta/test/qos2", QosClass::kRequest);
  Reader<msg::MocapPose> control(p, "delta/test/qos2", QosClass::kStream);
  ASSERT_TRUE(EventuallyMatched(control));
  EXPECT_EQ(r.matched(), 0u);
}

TEST(QosTest, LatchedReaderGetsValueWrittenBeforeItJoined) {
  Participant p(testing::TestDds(), {"qos", ""});
  Writer<msg::ModeState> w(p, "delta/test/qos3", QosClass::kLatched);
  msg::ModeState s{};
  s.flight_state = delta_msg_FS_HOVER;
  w.Write(s);
  Reader<msg::ModeState> late(p, "delta/test/qos3", QosClass::kLatched);
  msg::ModeState got{};
  bool ok = false;
  for (int i = 0; i < 200 && !ok; ++i) {
    ok = late.TakeLatest(got);
    if (!ok) std::this_thread::sleep_for(5ms);
  }
  ASSERT_TRUE(ok);
  EXPECT_EQ(got.flight_state, delta_msg_FS_HOVER);
}

TEST(QosTest, SlowStreamWriterArmsNoDeadlineTimer) {
  // A deadline offered by a writer fires at every missed period; at 5 ms it woke each process's
  // timed-event thread ~400 times a second. Streams therefore offer none.
  Participant p(testing::TestDds(), {"qos", ""});
  Writer<msg::MocapPose> w(p, "delta/test/qos4", QosClass::kStream);
  Reader<msg::MocapPose> r(p, "delta/test/qos4", QosClass::kStream);
  ASSERT_TRUE(EventuallyMatched(r));
  for (int i = 0; i < 5; ++i) {
    w.Write(msg::MocapPose{});
    std::this_thread::sleep_for(30ms);
  }
  dds_offered_deadline_missed_status_t st{};
  ASSERT_EQ(dds_get_offered_deadline_missed_status(w.handle(), &st), DDS_RETCODE_OK);
  EXPECT_EQ(st.total_count, 0u);
}

TEST(QosTest, DifferentPartitionsDoNotMatch) {
  auto a = testing::TestDds();
  auto b = a;
  b.partition += "-other";
  Participant pa(a, {"qa", ""});
  Participant pb(b, {"qb", ""});
  Writer<msg::MocapPose> w(pa, "delta/test/qos5", QosClass::kStream);
  Reader<msg::MocapPose> same(pa, "delta/test/qos5", QosClass::kStream);
  Reader<msg::MocapPose> other(pb, "delta/test/qos5", QosClass::kStream);
  ASSERT_TRUE(EventuallyMatched(same));
  EXPECT_EQ(other.matched(), 0u);
}

TEST(QosTest, DefaultConfigurationIsLoopbackOnly) {
  const auto& xml = DefaultCycloneXml();
  EXPECT_NE(xml.find("<NetworkInterface name=\"lo\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(xml.find("<Peer address=\"127.0.0.1\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<ParticipantIndex>auto</ParticipantIndex>"), std::string::npos);
  EXPECT_NE(xml.find("<MaxAutoParticipantIndex>"), std::string::npos);
}

}  // namespace
}  // namespace delta::runtime

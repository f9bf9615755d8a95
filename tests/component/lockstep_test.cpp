#include "delta/runtime/lockstep.hpp"

#include <gtest/gtest.h>

#include "delta/components/register_all.hpp"
#include "delta/runtime/host.hpp"
#include "host_fixture.hpp"

namespace delta::testing {
namespace {

using namespace std::chrono_literals;

struct Trace {
  std::vector<double> x;
  std::vector<int64_t> stamps;
  runtime::LockstepStats stats;
};

// Drives source and relay in two simulated-time processes for 300 steps of 1 ms.
Trace RunLockstep(const std::string& tag, runtime::LockstepOptions options = {}) {
  runtime::Participant p(TestDds(), {"master", ""});
  runtime::Reader<msg::MocapPose> echo(p, msg::topic::kDemoEcho, runtime::QosClass::kStream, {64});
  runtime::LockstepMaster master(p, 2, options);
  auto src = SpawnHost({"--sim-time", "--component", "demo_pose_source:src", "-p", "src.angular_rate_radps:=3.0"},
                       tag + "_src");
  auto relay = SpawnHost({"--sim-time", "--component", "demo_pose_echo:relay"}, tag + "_relay");
  EXPECT_TRUE(master.WaitForExecutors(10s)) << src->Log() << relay->Log();
  std::this_thread::sleep_for(200ms);  // let the relay's input reader match the source's writer
  Trace t;
  std::vector<runtime::Received<msg::MocapPose>> buf;
  for (int k = 1; k <= 300; ++k) master.Step(runtime::Time{k * 1'000'000LL});
  // The observer is not a lockstep participant: collect after the run (history depth 64).
  std::this_thread::sleep_for(200ms);
  echo.Take(buf, 64);
  for (const auto& r : buf) {
    t.x.push_back(r.value.p_WB_m[0]);
    t.stamps.push_back(r.value.header.stamp_ns);
  }
  t.stats = master.stats();
  return t;
}

TEST(LockstepTest, TwoProcessRunIsReproducibleAndFollowsSimulatedTime) {
  const Trace a = RunLockstep("a");
  const Trace b = RunLockstep("b");
  ASSERT_GE(a.x.size(), 25u);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.stamps, b.stamps);
  // Stamps are simulated times: the relay answers each 10 ms source tick one 1 ms step later.
  EXPECT_EQ(a.stamps.front(), 11'000'000);
  for (size_t i = 1; i < a.stamps.size(); ++i) EXPECT_EQ(a.stamps[i] - a.stamps[i - 1], 10'000'000) << i;
}

// The same with the relay hosted in the master's process and stepped on its thread (how the
// simulator runs bringup/sim_container.yaml): the source stays a separate process.
Trace RunLockstepWithLocalRelay(const std::string& tag) {
  runtime::Participant p(TestDds(), {"master", ""});
  runtime::Reader<msg::MocapPose> echo(p, msg::topic::kDemoEcho, runtime::QosClass::kStream, {64});
  runtime::LockstepMaster master(p, 1);
  auto src = SpawnHost({"--sim-time", "--component", "demo_pose_source:src", "-p", "src.angular_rate_radps:=3.0"},
                       tag + "_src");
  runtime::ComponentRegistry registry;
  components::RegisterAll(registry);
  runtime::HostOptions o;
  o.process = "local";
  o.components = {{"demo_pose_echo", "relay"}};
  o.sim_time = true;
  o.external_stepping = true;
  runtime::Host relay(o, registry, TestDds());
  for (size_t i = 0; i < relay.executors().size(); ++i) master.AddLocal(*relay.executors()[i], relay.sim_clock(i));
  relay.Start();
  EXPECT_TRUE(master.WaitForExecutors(10s)) << src->Log();
  std::this_thread::sleep_for(200ms);  // let the relay's input reader match the source's writer
  for (int k = 1; k <= 300; ++k) master.Step(runtime::Time{k * 1'000'000LL});
  std::this_thread::sleep_for(200ms);
  std::vector<runtime::Received<msg::MocapPose>> buf;
  echo.Take(buf, 64);
  Trace t;
  for (const auto& r : buf) {
    t.x.push_back(r.value.p_WB_m[0]);
    t.stamps.push_back(r.value.header.stamp_ns);
  }
  t.stats = master.stats();
  relay.RequestStop();
  relay.Join();
  return t;
}

TEST(LockstepTest, ExecutorSteppedInTheMastersProcessGivesTheSameOutputs) {
  const Trace reference = RunLockstep("ref", {.targeted = false});
  const Trace local = RunLockstepWithLocalRelay("local");
  ASSERT_GE(reference.x.size(), 25u);
  EXPECT_EQ(local.x, reference.x);
  EXPECT_EQ(local.stamps, reference.stamps);
  EXPECT_LT(local.stats.executor_steps, reference.stats.executor_steps / 3)
      << "the local relay is stepped only when it has work";
}

// Sending each step only to the executors with work in it must not change a single output.
TEST(LockstepTest, TargetedStepsGiveTheOutputsOfTheReferenceProtocol) {
  const Trace all = RunLockstep("all", {.targeted = false});
  const Trace targeted = RunLockstep("targeted", {.targeted = true});
  ASSERT_GE(all.x.size(), 25u);
  EXPECT_EQ(targeted.x, all.x);
  EXPECT_EQ(targeted.stamps, all.stamps);
  EXPECT_EQ(all.stats.executor_steps, 2u * all.stats.steps);
  // The source ticks every 10th step and the relay one step after it; with targeting most steps
  // reach nobody (a few go to all while the own clock topics are being matched).
  EXPECT_EQ(targeted.stats.steps, 300u);
  EXPECT_LT(targeted.stats.steps_with_work, 150u);
  EXPECT_LT(targeted.stats.executor_steps, all.stats.executor_steps / 3);
}

// A step sent to nobody is pure physics for the master: it must not wait for anyone.
TEST(LockstepTest, WakeIsDueOnItsPeriodOrOnceTheTriggerTopicHasTheCount) {
  runtime::LockstepWake w;
  runtime::TopicCounts written;
  written.Set("a", 4);
  EXPECT_FALSE(w.Due(runtime::Time{1'000'000'000}, written));
  w.next_due = runtime::Time{5'000'000};
  EXPECT_FALSE(w.Due(runtime::Time{4'000'000}, written));
  EXPECT_TRUE(w.Due(runtime::Time{5'000'000}, written));
  w.topic = "a";
  w.at_count = 5;
  EXPECT_FALSE(w.Due(runtime::Time{4'000'000}, written));
  written.Set("a", 5);
  EXPECT_TRUE(w.Due(runtime::Time{4'000'000}, written));
  EXPECT_EQ(runtime::LockstepClockTopic("bridge/serial.x-1"), "delta/sim/clock/bridge_serial_x_1");
}

}  // namespace
}  // namespace delta::testing

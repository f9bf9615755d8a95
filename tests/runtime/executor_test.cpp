#include "delta/runtime/executor.hpp"

#include <atomic>
#include <functional>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_rig.hpp"

namespace delta::runtime {
namespace {

using namespace std::chrono_literals;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::TestRig;

constexpr std::string_view kA = msg::topic::kDemoPose;  // registered topics: a port takes its QoS from the registry
constexpr std::string_view kB = msg::topic::kDemoEcho;

// Publishes its tick count as position x on topic a.
class Counter final : public Component {
 public:
  explicit Counter(std::vector<std::string>* log) : log_(log) {}
  void Declare(Declarations& d) override {
    out_ = &d.Output<msg::MocapPose>("a", kA);
    d.Step("count",
           [this](const TickContext& c) {
             log_->push_back("counter@" + std::to_string(c.now.ns));
             msg::MocapPose p{};
             p.p_WB_m[0] = static_cast<double>(c.tick);
             p.tracking_valid = true;
             out_->Publish(p);
             return StepStatus::Ok();
           },
           {.period = 10ms});
  }
  OutputPort<msg::MocapPose>* out_ = nullptr;
  std::vector<std::string>* log_;
};

// Copies topic a to topic b and records what it saw.
class Relay final : public Component {
 public:
  Relay(std::vector<std::string>* log, bool required, std::optional<Duration> max_age = std::nullopt, bool fail = false)
      : log_(log), required_(required), max_age_(max_age), fail_(fail) {}
  void Declare(Declarations& d) override {
    in_ = &d.Input<msg::MocapPose>("a", kA, {.required = required_, .max_age = max_age_});
    out_ = &d.Output<msg::MocapPose>("b", kB);
    msg::MocapPose safe{};
    safe.p_WB_m[0] = -1.0;
    out_->SetSafeValue(safe);
    d.Step("relay",
           [this](const TickContext& c) {
             const double seen = in_->has_value() ? in_->value().p_WB_m[0] : 0.0;
             log_->push_back("relay@" + std::to_string(c.now.ns) + " saw " + std::to_string(static_cast<int>(seen)));
             if (fail_) return StepStatus::Error("injected failure");
             if (in_->has_value()) out_->Publish(in_->value());
             return StepStatus::Ok();
           },
           {.period = 10ms});
  }
  InputPort<msg::MocapPose>* in_ = nullptr;
  OutputPort<msg::MocapPose>* out_ = nullptr;
  std::vector<std::string>* log_;
  bool required_;
  std::optional<Duration> max_age_;
  bool fail_;
};

// An executor running `c` on every `every`-th sample of its first input.
ExecutorSpec TriggeredBy(testing::RigComponent& c, const std::string& name, uint32_t every = 1) {
  ExecutorSpec spec;
  spec.name = name;
  spec.trigger = c.record.inputs.front().get();
  spec.trigger_every = every;
  for (auto& st : c.record.steps) spec.members.push_back({&c.record, &st, &c.health});
  return spec;
}

double TakeB(Reader<msg::MocapPose>& r, bool* got) {
  msg::MocapPose p{};
  *got = r.TakeLatest(p);
  return p.p_WB_m[0];
}

TEST(ExecutorTest, ChainRunsMembersInOrderAndDownstreamSeesSameTickOutput) {
  TestRig rig;
  std::vector<std::string> log;
  auto& relay = rig.Add("relay", std::make_unique<Relay>(&log, false));
  auto& counter = rig.Add("counter", std::make_unique<Counter>(&log));
  Reader<msg::MocapPose> b(rig.participant(), kB, QosClass::kStream);
  // Order is the member order given, not the order of creation.
  auto ex = rig.MakeExecutor({&counter, &relay}, OutputMode::kChain, 10ms);
  ex->RunOnce(Time{10'000'000});
  ex->RunOnce(Time{20'000'000});
  EXPECT_THAT(log, ElementsAre("counter@10000000", "relay@10000000 saw 1", "counter@20000000", "relay@20000000 saw 2"));
  bool got = false;
  EXPECT_EQ(TakeB(b, &got), 2.0);
  EXPECT_TRUE(got);
}

TEST(ExecutorTest, LetSamplesAtPeriodStartAndPublishesAtPeriodEnd) {
  TestRig rig;
  std::vector<std::string> log;
  auto& counter = rig.Add("counter", std::make_unique<Counter>(&log));
  auto& relay = rig.Add("relay", std::make_unique<Relay>(&log, false));
  Reader<msg::MocapPose> a(rig.participant(), kA, QosClass::kStream);
  auto ex = rig.MakeExecutor({&counter, &relay}, OutputMode::kLet, 10ms);
  ex->RunOnce(Time{10'000'000});
  msg::MocapPose p{};
  EXPECT_FALSE(a.TakeLatest(p)) << "LET must hold outputs until the end of the period";
  ex->RunOnce(Time{20'000'000});
  ASSERT_TRUE(a.TakeLatest(p));
  EXPECT_EQ(p.p_WB_m[0], 1.0);
  EXPECT_EQ(p.header.stamp_ns, 20'000'000) << "stamped at publication (end of period)";
  // The relay saw nothing in period 1 and the counter's period-1 value in period 2.
  EXPECT_THAT(log, ElementsAre("counter@10000000", "relay@10000000 saw 0", "counter@20000000", "relay@20000000 saw 1"));
}

TEST(ExecutorTest, OverrunSkipsMissedActivationsInsteadOfBursting) {
  TestRig rig;
  std::vector<std::string> log;
  auto& counter = rig.Add("counter", std::make_unique<Counter>(&log));
  auto ex = rig.MakeExecutor({&counter}, OutputMode::kChain, 10ms);
  // A tick scheduled at 0 that ended at 35 ms missed the activations at 10, 20 and 30 ms.
  EXPECT_EQ(ex->NextActivation(Time{0}, Time{35'000'000}), Time{40'000'000});
  // A tick that ends in time does not count as an overrun.
  EXPECT_EQ(ex->NextActivation(Time{40'000'000}, Time{41'000'000}), Time{50'000'000});
  const auto s = ex->Stats();
  EXPECT_EQ(s.overruns, 1u);
  EXPECT_EQ(s.skipped, 3u);
}

TEST(ExecutorTest, MissingRequiredInputSkipsStepPublishesSafeValueAndSaysWhy) {
  TestRig rig;
  std::vector<std::string> log;
  auto& relay = rig.Add("relay", std::make_unique<Relay>(&log, true, 50ms));
  Reader<msg::MocapPose> b(rig.participant(), kB, QosClass::kStream);
  auto ex = rig.MakeExecutor({&relay}, OutputMode::kChain, 10ms);
  ex->RunOnce(Time{10'000'000});
  EXPECT_TRUE(log.empty());
  bool got = false;
  EXPECT_EQ(TakeB(b, &got), -1.0);
  EXPECT_TRUE(got);
  EXPECT_EQ(relay.health.Get().state, delta_msg_COMP_STARTING);
  EXPECT_THAT(relay.health.Get().message, HasSubstr("waiting for required input 'a' on 'delta/demo/pose'"));
}

TEST(ExecutorTest, StaleRequiredInputDegradesWithAgeInMessage) {
  TestRig rig;
  std::vector<std::string> log;
  auto& relay = rig.Add("relay", std::make_unique<Relay>(&log, true, 50ms));
  Writer<msg::MocapPose> a(rig.participant(), kA, QosClass::kStream);
  auto ex = rig.MakeExecutor({&relay}, OutputMode::kChain, 10ms);
  msg::MocapPose p{};
  p.p_WB_m[0] = 7;
  a.Write(p);
  ex->RunOnce(Time{10'000'000});
  EXPECT_EQ(relay.health.Get().state, delta_msg_COMP_ACTIVE);
  ex->RunOnce(Time{70'000'000});  // 60 ms later, nothing new
  EXPECT_EQ(relay.health.Get().state, delta_msg_COMP_DEGRADED);
  EXPECT_THAT(relay.health.Get().message, HasSubstr("is stale: age 0.060 s > max_age 0.050 s"));
  EXPECT_EQ(log.size(), 1u);
}

TEST(ExecutorTest, FailingStepPublishesSafeValueInsteadOfItsOutput) {
  TestRig rig;
  std::vector<std::string> log;
  auto& counter = rig.Add("counter", std::make_unique<Counter>(&log));
  auto& relay = rig.Add("relay", std::make_unique<Relay>(&log, false, std::nullopt, true));
  Reader<msg::MocapPose> b(rig.participant(), kB, QosClass::kStream);
  auto ex = rig.MakeExecutor({&counter, &relay}, OutputMode::kChain, 10ms);
  ex->RunOnce(Time{10'000'000});
  bool got = false;
  EXPECT_EQ(TakeB(b, &got), -1.0);
  EXPECT_EQ(relay.health.Get().state, delta_msg_COMP_ERROR);
  EXPECT_THAT(relay.health.Get().message, HasSubstr("step 'relay': injected failure"));
  EXPECT_EQ(relay.health.Get().errors, 1u);
}

TEST(ExecutorTest, SimTimeHidesSamplesStampedAtOrAfterTheTickFromOtherWriters) {
  TestRig rig(/*sim_time=*/true);
  std::vector<std::string> log;
  auto& relay = rig.Add("relay", std::make_unique<Relay>(&log, false));
  Writer<msg::MocapPose> a(rig.participant(), kA, QosClass::kStream);
  auto ex = rig.MakeExecutor({&relay}, OutputMode::kChain, 10ms);
  msg::MocapPose p{};
  p.p_WB_m[0] = 5;
  p.header.stamp_ns = 10'000'000;  // published by another process during step t = 10 ms
  a.Write(p);
  ex->RunOnce(Time{10'000'000});
  ex->RunOnce(Time{20'000'000});
  EXPECT_THAT(log, ElementsAre("relay@10000000 saw 0", "relay@20000000 saw 5"));
}

TEST(ExecutorTest, PostedWorkRunsBeforeTheNextTick) {
  TestRig rig;
  std::vector<std::string> log;
  auto& counter = rig.Add("counter", std::make_unique<Counter>(&log));
  auto ex = rig.MakeExecutor({&counter}, OutputMode::kChain, 10ms);
  ex->Post([&] { log.push_back("posted"); });
  EXPECT_TRUE(log.empty());
  ex->RunOnce(Time{10'000'000});
  EXPECT_THAT(log, ElementsAre("posted", "counter@10000000"));
}

// 100 Hz control on a 200 Hz sensor chain: every second trigger sample runs the members.
TEST(ExecutorTest, TriggerEveryNRunsOnEveryNthSample) {
  TestRig rig;
  std::vector<std::string> log;
  auto& relay = rig.Add("relay", std::make_unique<Relay>(&log, false));
  Executor ex(TriggeredBy(relay, "rig/decimated", 3), rig.clock());
  Writer<msg::MocapPose> a(rig.participant(), kA, QosClass::kStream);
  for (int k = 0; k < 100 && a.matched() == 0; ++k) std::this_thread::sleep_for(10ms);
  std::thread loop([&] { ex.Run(); });
  for (int k = 1; k <= 7; ++k) {
    msg::MocapPose p{};
    p.p_WB_m[0] = k;
    a.Write(p);
    std::this_thread::sleep_for(30ms);  // one wake-up per sample
  }
  ex.Stop();
  loop.join();
  ASSERT_EQ(log.size(), 2u) << "7 samples, every 3rd";
  EXPECT_THAT(log[0], HasSubstr("saw 3"));
  EXPECT_THAT(log[1], HasSubstr("saw 6"));
}

// Counts its ticks (read from another thread).
// I/O outside DDS that only asks for runs (no lockstep channels).
class WakingIo final : public ExternalIo {
 public:
  void LockstepWait(const std::map<std::string, uint64_t>&) override {}
  void AddLockstepCounts(std::map<std::string, uint64_t>&) const override {}
};

class TickCounter final : public Component {
 public:
  void Declare(Declarations& d) override {
    d.ExternalIo(io);
    d.Step("count",
           [this](const TickContext&) {
             ticks.fetch_add(1);
             return StepStatus::Ok();
           },
           {.period = 10ms});
  }
  std::atomic<int> ticks{0};
  WakingIo io;
};

bool WaitFor(const std::function<bool()>& done) {
  for (int k = 0; k < 400 && !done(); ++k) std::this_thread::sleep_for(5ms);
  return done();
}

// The serial bridge's reader thread asks for a run when an IMU frame arrives, instead of waiting
// for the executor's next period.
TEST(ExecutorTest, RequestedRunHappensOutOfScheduleAndLeavesThePeriodAlone) {
  TestRig rig;
  auto& c = rig.Add("counter", std::make_unique<TickCounter>());
  auto* counter = static_cast<TickCounter*>(c.record.component.get());
  ExecutorSpec spec;
  spec.name = "rig/slow";
  spec.period = Duration{std::chrono::seconds(30)};
  for (auto& st : c.record.steps) spec.members.push_back({&c.record, &st, &c.health});
  SteadyClock clock;
  Executor ex(std::move(spec), clock);
  ASSERT_EQ(c.record.external_io.size(), 1u) << "the declared I/O is in the component's record";
  c.record.external_io[0]->SetRunRequester(&ex);
  std::thread loop([&] { ex.Run(); });
  ASSERT_TRUE(WaitFor([&] { return counter->ticks.load() == 1; })) << "the first activation is at start";
  counter->io.RequestRun();
  EXPECT_TRUE(WaitFor([&] { return counter->ticks.load() == 2; })) << "a requested run, 30 s before the next period";
  counter->io.RequestRun();
  EXPECT_TRUE(WaitFor([&] { return counter->ticks.load() == 3; }));
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(counter->ticks.load(), 3) << "requests do not repeat, and the period is still 30 s away";
  c.record.external_io[0]->SetRunRequester(nullptr);
  counter->io.RequestRun();  // unhosted: nothing happens
  ex.Stop();
  loop.join();
  EXPECT_EQ(counter->ticks.load(), 3);
}

TEST(ExecutorTest, RequestedRunWakesATriggeredExecutorWithoutTriggerData) {
  TestRig rig;
  std::vector<std::string> log;
  auto& relay = rig.Add("relay", std::make_unique<Relay>(&log, false));
  SteadyClock clock;
  Executor ex(TriggeredBy(relay, "rig/triggered"), clock);
  std::thread loop([&] { ex.Run(); });
  ex.RequestRun();
  EXPECT_TRUE(WaitFor([&] { return ex.Stats().ticks == 1; }));
  ex.Stop();
  loop.join();
  ASSERT_EQ(log.size(), 1u);
  EXPECT_THAT(log[0], HasSubstr("saw 0"));
}

// A control law's interval: the measured one, and on the first tick (none yet) the declared period.
TEST(TickContextTest, IntervalIsTheMeasuredOneAndThePeriodOnTheFirstTick) {
  TickContext first;
  first.dt = Duration{0};
  EXPECT_DOUBLE_EQ(first.IntervalS(std::chrono::milliseconds(10)), 0.010);
  TickContext late;
  late.dt = std::chrono::milliseconds(37);
  EXPECT_DOUBLE_EQ(late.IntervalS(std::chrono::milliseconds(10)), 0.037) << "a late tick is not shortened";
}

// A port takes its QoS from the topic registry; a topic the registry does not know is an error
// that names the component, the port and the topic (there is no QoS to guess).
TEST(PortDeclarationTest, QosComesFromTheRegistryAndAnUnknownTopicIsRefused) {
  ComponentRecord r;
  r.name = "probe";
  Declarations d(r);
  auto& in = d.Input<msg::ModeState>("mode", msg::topic::kModeState);
  EXPECT_EQ(in.qos(), QosClass::kLatched);
  auto& out = d.Output<msg::ActuatorCommand>("cmd", msg::topic::kBoardCommand);
  EXPECT_EQ(out.qos(), QosClass::kCommand);
  try {
    d.Input<msg::MocapPose>("x", "delta/not/registered");
    FAIL() << "an unregistered topic was accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("component 'probe': input 'x': topic 'delta/not/registered' is not in the topic registry"));
  }
}

}  // namespace
}  // namespace delta::runtime

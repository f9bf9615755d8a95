// An executor's activation is declared once, by its members; the bringup's executor entry may
// override it by name, and mistakes are named.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "delta/runtime/host.hpp"
#include "delta/runtime/topic.hpp"
#include "test_domain.hpp"

namespace delta::runtime {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;

// Triggered by its input on every second sample, with a 50 ms watchdog (as the allocators).
class Chained final : public Component {
 public:
  void Declare(Declarations& d) override {
    d.Input<msg::RobotState>("state", msg::topic::kRobotState);
    d.Step("run", [](const TickContext&) { return StepStatus::Ok(); },
           {.period = 50ms, .trigger_input = "state", .trigger_every = 2});
  }
};

// Periodic at 100 Hz.
class Periodic final : public Component {
 public:
  void Declare(Declarations& d) override {
    d.Input<msg::ModeState>("mode", msg::topic::kModeState);
    d.Step("run", [](const TickContext&) { return StepStatus::Ok(); }, {.period = 10ms});
  }
};

class ActivationTest : public ::testing::Test {
 protected:
  ActivationTest() {
    registry_.Register<Chained>("chained", "test");
    registry_.Register<Periodic>("periodic", "test");
  }
  // What the one executor of a process hosting `components` with executor `cfg` runs on.
  struct Resolved {
    std::string trigger;  // the trigger input's name, "" when periodic
    uint32_t trigger_every = 0;
    std::optional<Duration> period;
  };
  Resolved Spec(std::vector<ComponentInstance> components, std::optional<ExecutorConfig> cfg) {
    HostOptions o;
    o.process = "p";
    o.components = std::move(components);
    if (cfg) o.executors = {*cfg};
    o.sim_time = o.external_stepping = true;  // no threads: only the specs are looked at
    Host host(o, registry_, testing::TestDds());
    EXPECT_EQ(host.executors().size(), 1u);
    const ExecutorSpec& s = host.executors().at(0)->spec();
    return {s.trigger ? s.trigger->name() : "", s.trigger_every, s.period};
  }
  std::string Error(std::vector<ComponentInstance> components, ExecutorConfig cfg) {
    try {
      Spec(std::move(components), cfg);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }
  static ExecutorConfig Members(std::vector<std::string> members) {
    ExecutorConfig c;
    c.name = "e";
    c.members = std::move(members);
    return c;
  }
  ComponentRegistry registry_;
};

TEST_F(ActivationTest, AnExecutorOfMembersOnlyRunsAsTheyDeclare) {
  const Resolved s = Spec({{"chained", "a"}}, Members({"a"}));
  EXPECT_EQ(s.trigger, "state");
  EXPECT_EQ(s.trigger_every, 2u);
  EXPECT_EQ(s.period, Duration(50ms)) << "the declared watchdog";
  const Resolved d = Spec({{"chained", "a"}}, std::nullopt);
  EXPECT_EQ(d.trigger, "state");
  EXPECT_EQ(d.trigger_every, 2u);
  EXPECT_EQ(d.period, s.period) << "the default executor is the same";
}

TEST_F(ActivationTest, TheBringupOverridesByName) {
  ExecutorConfig c = Members({"a"});
  c.watchdog = Duration(20ms);
  c.trigger_every = 4;
  Resolved s = Spec({{"chained", "a"}}, c);
  EXPECT_EQ(s.period, Duration(20ms));
  EXPECT_EQ(s.trigger_every, 4u);
  EXPECT_EQ(s.trigger, "state");
  c = Members({"a"});
  c.period = Duration(5ms);
  s = Spec({{"chained", "a"}}, c);
  EXPECT_EQ(s.trigger, "") << "period_ms makes it periodic";
  EXPECT_EQ(s.period, Duration(5ms));
  c = Members({"b"});
  c.trigger = "b.mode";
  s = Spec({{"periodic", "b"}}, c);
  EXPECT_EQ(s.trigger, "mode");
  EXPECT_FALSE(s.period.has_value()) << "a declared period is not a watchdog";
}

TEST_F(ActivationTest, MistakesAreNamed) {
  EXPECT_THAT(Error({{"chained", "a"}, {"periodic", "b"}}, Members({"a", "b"})),
              HasSubstr("executor 'e': its members declare different activations ('a.run': trigger 'state' every 2, "
                        "watchdog 50000 us; 'b.run': period 10000 us)"));
  ExecutorConfig c = Members({"b"});
  c.watchdog = Duration(20ms);
  EXPECT_THAT(Error({{"periodic", "b"}}, c), HasSubstr("executor 'e': watchdog_ms needs a trigger"));
  c = Members({"b"});
  c.trigger_every = 2;
  EXPECT_THAT(Error({{"periodic", "b"}}, c), HasSubstr("executor 'e': every needs a trigger"));
  c = Members({"b"});
  c.trigger = "b.nothing";
  EXPECT_THAT(Error({{"periodic", "b"}}, c), HasSubstr("component 'b' has no input 'nothing'"));
  c = Members({"b"});
  c.trigger = "a.state";
  EXPECT_THAT(Error({{"periodic", "b"}, {"chained", "a"}}, c),
              HasSubstr("trigger 'a.state': component 'a' is not a member of this executor"));
}

}  // namespace
}  // namespace delta::runtime

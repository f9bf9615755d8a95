#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <unistd.h>

#include "delta/runtime/liveness_monitor.hpp"
#include "delta/runtime/topic.hpp"
#include "host_fixture.hpp"

namespace delta::testing {
namespace {

using namespace std::chrono_literals;
using runtime::QosClass;
using ::testing::HasSubstr;

class MultiProcessTest : public ::testing::Test {
 protected:
  runtime::Participant p_{TestDds(), {"test", ""}};
};

TEST_F(MultiProcessTest, DeclaredOutputsFlowThroughAComponentInAnotherProcess) {
  runtime::Reader<msg::MocapPose> echo(p_, msg::topic::kDemoEcho, QosClass::kStream, {32});
  auto src = SpawnHost({"--component", "demo_pose_source:src"}, "flow_src");
  auto relay = SpawnHost({"--component", "demo_pose_echo:relay"}, "flow_relay");
  std::vector<runtime::Received<msg::MocapPose>> got;
  ASSERT_TRUE(WaitFor(
      [&] {
        echo.Take(got, 64);
        return got.size() >= 20;
      },
      10s))
      << src->Log() << relay->Log();
  // The relay keeps the source's sample stamp and the source's circle (radius 0.75 m default).
  const auto& m = got.back().value;
  EXPECT_TRUE(m.tracking_valid);
  EXPECT_NEAR(std::hypot(m.p_WB_m[0], m.p_WB_m[1]), 0.75, 1e-9);
  EXPECT_LT(m.header.sample_stamp_ns, m.header.stamp_ns);
}

TEST_F(MultiProcessTest, StoppedProcessIsSeenAsDeadWithinHalfASecondAndAliveAfterContinuing) {
  // A hung loop (alive but silent): its heartbeats stop, so the liveness monitor declares it dead.
  runtime::LivenessMonitor mon(p_);
  auto src = SpawnHost({"--component", "demo_pose_source:stopped"}, "stop_src");
  ASSERT_TRUE(WaitFor(
      [&] {
        mon.Poll();
        return mon.IsAlive("stopped");
      },
      10s))
      << src->Log();
  src->Signal(SIGSTOP);
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(WaitFor(
      [&] {
        mon.Poll();
        return !mon.IsAlive("stopped");
      },
      3s));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 500ms);
  src->Signal(SIGCONT);
  EXPECT_TRUE(WaitFor(
      [&] {
        mon.Poll();
        return mon.IsAlive("stopped");
      },
      3s))
      << "heartbeats resume after SIGCONT";
}

TEST_F(MultiProcessTest, KillNineIsSeenAsDeadComponentWithinHalfASecond) {
  runtime::LivenessMonitor mon(p_);
  auto src = SpawnHost({"--component", "demo_pose_source:victim"}, "kill_src");
  ASSERT_TRUE(WaitFor(
      [&] {
        mon.Poll();
        return mon.IsAlive("victim");
      },
      10s))
      << src->Log();
  const auto t0 = std::chrono::steady_clock::now();
  src->Signal(SIGKILL);
  ASSERT_TRUE(WaitFor(
      [&] {
        mon.Poll();
        return !mon.IsAlive("victim");
      },
      3s));
  const auto dt = std::chrono::steady_clock::now() - t0;
  EXPECT_LT(dt, 500ms) << std::chrono::duration<double>(dt).count() << " s";
  RecordProperty("kill9_detect_ms",
                 static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(dt).count()));
}

TEST_F(MultiProcessTest, SigtermShutsDownCleanlyAndPeersSeeItAtOnce) {
  runtime::LivenessMonitor mon(p_);
  auto src = SpawnHost({"--component", "demo_pose_source:polite"}, "term_src");
  ASSERT_TRUE(WaitFor(
      [&] {
        mon.Poll();
        return mon.IsAlive("polite");
      },
      10s));
  const auto t0 = std::chrono::steady_clock::now();
  src->Signal(SIGTERM);
  auto rc = src->Wait(5s);
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 0) << src->Log();
  ASSERT_TRUE(WaitFor(
      [&] {
        mon.Poll();
        return !mon.IsAlive("polite");
      },
      1s));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 500ms);
}

TEST_F(MultiProcessTest, ParametersAreSetOverDdsAndReadOnlyOnesRefused) {
  auto src = SpawnHost({"--component", "demo_pose_source:src"}, "param_src");
  runtime::LivenessMonitor mon(p_);
  ASSERT_TRUE(WaitFor(
      [&] {
        mon.Poll();
        return mon.IsAlive("src");
      },
      10s));
  auto [rc_set, out_set] = RunCli({"param", "set", "src", "angular_rate_radps", "2.5"});
  EXPECT_EQ(rc_set, 0) << out_set;
  EXPECT_THAT(out_set, HasSubstr("src.angular_rate_radps := 2.5"));
  auto [rc_get, out_get] = RunCli({"param", "get", "src", "angular_rate_radps"});
  EXPECT_EQ(rc_get, 0) << out_get;
  EXPECT_THAT(out_get, HasSubstr("2.5"));
  auto [rc_ro, out_ro] = RunCli({"param", "set", "src", "radius_m", "1.0"});
  EXPECT_EQ(rc_ro, 1);
  EXPECT_THAT(out_ro, HasSubstr("parameter 'radius_m' is read-only"));
  auto [rc_rng, out_rng] = RunCli({"param", "set", "src", "angular_rate_radps", "99"});
  EXPECT_EQ(rc_rng, 1);
  EXPECT_THAT(out_rng, HasSubstr("out of range [-10, 10]"));
  auto [rc_dump, out_dump] = RunCli({"param", "dump", "src"});
  EXPECT_THAT(out_dump, HasSubstr("src:\n  ros__parameters:\n    radius_m: 0.75"));
}

TEST_F(MultiProcessTest, CliEchoPrintsFieldNamesAndComponentListShowsHosts) {
  auto src = SpawnHost({"--component", "demo_pose_source:src"}, "echo_src");
  auto [rc, out] = RunCli({"topic", "echo", msg::topic::kDemoPose.data(), "--count", "1", "--timeout", "10"});
  EXPECT_EQ(rc, 0) << out;
  EXPECT_THAT(out, HasSubstr("header: \n  stamp_ns: "));
  EXPECT_THAT(out, HasSubstr("tracking_valid: true"));
  EXPECT_THAT(out, HasSubstr("p_WB_m: ["));
  auto [rc2, list] = RunCli({"component", "list", "--wait", "1"});
  EXPECT_EQ(rc2, 0);
  EXPECT_THAT(list, HasSubstr("src"));
  EXPECT_THAT(list, HasSubstr("demo_pose_source"));
  EXPECT_THAT(list, HasSubstr("ACTIVE"));
  auto [rc3, topics] = RunCli({"topic", "list"});
  EXPECT_THAT(topics, HasSubstr("delta/demo/pose  [delta::msg::MocapPose]"));
  auto [rc4, hz] = RunCli({"topic", "hz", msg::topic::kDemoPose.data(), "--window", "1", "--count", "1"});
  EXPECT_EQ(rc4, 0) << hz;
  const auto at = hz.find("average rate: ");
  ASSERT_NE(at, std::string::npos) << hz;
  const double rate = std::stod(hz.substr(at + 14));
  EXPECT_NEAR(rate, 100.0, 5.0)
      << "the source publishes at its 10 ms default period; windows start at the first sample";
  EXPECT_THAT(hz, ::testing::Not(HasSubstr("no new messages"))) << "discovery is not reported as a silent window";
}

TEST_F(MultiProcessTest, CliHelpAndUsageErrorsQuoteTheSameSynopsis) {
  auto [rc, help] = RunCli({"help"});
  EXPECT_EQ(rc, 0);
  for (const char* s :
       {"scenario run NAME", "roll-circle", "air-ground", "ee-force", "goto X Y Z", "--emit-systemd", "aliases"})
    EXPECT_THAT(help, HasSubstr(s));
  auto [rc2, scen] = RunCli({"scenario", "run"});
  EXPECT_EQ(rc2, 2);
  EXPECT_THAT(scen, HasSubstr("usage: delta scenario run NAME"));
  EXPECT_THAT(scen, HasSubstr("NAME: hover|circle|aerial-transform"));
  auto [rc3, unknown] = RunCli({"scenario", "run", "loop_the_loop"});
  EXPECT_EQ(rc3, 2);
  EXPECT_THAT(unknown, HasSubstr("unknown scenario 'loop_the_loop' (available: hover|circle"));
  // Typed flags of the CLI11 verbs: the value and the flag are named, with the verb's synopsis.
  auto [rc5, profile] = RunCli({"scenario", "run", "stand_up", "--profile", "cubic"});
  EXPECT_EQ(rc5, 2);
  EXPECT_THAT(profile, HasSubstr("--profile: cubic not in {min-jerk,linear}"));
  EXPECT_THAT(profile, HasSubstr("usage: delta scenario run NAME"));
  auto [rc6, both] = RunCli({"scenario", "run", "hover", "--container", "--bringup", "bringup/sil_flight.yaml"});
  EXPECT_EQ(rc6, 2);
  EXPECT_THAT(both, HasSubstr("--bringup excludes --container"));
  auto [rc7, run_help] = RunCli({"scenario", "run", "--help"});
  EXPECT_EQ(rc7, 0);
  EXPECT_THAT(run_help, HasSubstr("--no-restart"));
  auto [rc4, cmd] = RunCli({"cmd"});
  EXPECT_EQ(rc4, 2);
  EXPECT_THAT(cmd, HasSubstr("usage: delta cmd arm|disarm|takeoff"));
}

// SCHED_FIFO priority (field 40) and policy (field 41) of each thread of `pid`, from /proc.
std::vector<std::pair<int, int>> ThreadSchedules(pid_t pid) {
  std::vector<std::pair<int, int>> out;
  for (const auto& t : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task")) {
    std::ifstream f(t.path() / "stat");
    std::string line;
    std::getline(f, line);
    std::istringstream rest(line.substr(line.rfind(')') + 2));  // fields from 3 on
    std::vector<std::string> fields(std::istream_iterator<std::string>(rest), {});
    if (fields.size() > 38) out.emplace_back(std::stoi(fields[37]), std::stoi(fields[38]));
  }
  return out;
}

TEST_F(MultiProcessTest, BringupRtPriorityRunsTheExecutorThreadSchedFifo) {
  if (geteuid() != 0) GTEST_SKIP() << "SCHED_FIFO needs root here (CI runs as root)";
  const std::string b = TempPath("rt.yaml");
  std::ofstream(b) << "processes:\n  src:\n    components: [{type: demo_pose_source, name: rt_src}]\n"
                      "    executors:\n      pub: {rate_hz: 100, rt_priority: 7, cpus: [0], members: [rt_src]}\n";
  auto host = SpawnHost({"--bringup", b, "--process", "src"}, "rt_src");
  runtime::Reader<msg::MocapPose> pose(p_, msg::topic::kDemoPose, QosClass::kStream);
  msg::MocapPose m{};
  ASSERT_TRUE(WaitFor([&] { return pose.TakeLatest(m); }, 10s)) << host->Log();
  const auto threads = ThreadSchedules(host->pid());
  const auto fifo = std::count(threads.begin(), threads.end(), std::pair<int, int>{7, SCHED_FIFO});
  EXPECT_EQ(fifo, 1) << "exactly the executor's thread; the DDS and housekeeping threads keep the default";
}

TEST_F(MultiProcessTest, BadParameterFileFailsWithFileComponentAndKey) {
  const std::string f = TempPath("bad_params.yaml");
  std::ofstream(f) << "src:\n  ros__parameters:\n    radius: 2.0\n";
  auto host = SpawnHost({"--component", "demo_pose_source:src", "--params", f}, "bad_params");
  auto rc = host->Wait(10s);
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 2);
  EXPECT_THAT(host->Log(), HasSubstr(f + ":3: component 'src': unknown parameter 'radius'"));
}

}  // namespace
}  // namespace delta::testing

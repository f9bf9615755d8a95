#include <fstream>
#include <regex>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "host_fixture.hpp"

namespace delta::testing {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;

std::string WriteBringup(const std::string& name, const std::string& text) {
  const auto p = TempPath(name);
  std::ofstream(p) << text;
  return p;
}

size_t Count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(LauncherTest, ChildrenInheritNoneOfTheLaunchersSockets) {
  // The launcher's own DDS participant has UDP sockets; a child holding copies kept the
  // launcher's ports bound after it died (seen with `ss -ulpn` in a scenario run).
  const auto b = WriteBringup("fds.yaml", R"yaml(processes:
  fds:
    required: true
    command: [sh, -c, "echo sockets=$(ls -l /proc/$$/fd | grep -c socket)"]
)yaml");
  auto [rc, out] = RunCli({"launch", b, "--all-local", "--duration", "20"}, 30s);
  EXPECT_THAT(out, HasSubstr("[fds] sockets=0")) << out;
}

TEST(LauncherTest, RestartsACrashingProcessPerPolicyThenGivesUp) {
  const auto b = WriteBringup("crash.yaml", R"(processes:
  crasher:
    required: true
    restart: {policy: on-failure, delay_s: 0.1, max_restarts: 2, window_s: 30}
    command: [sh, -c, "echo crashing now; exit 3"]
)");
  auto [rc, out] = RunCli({"launch", b, "--all-local", "--duration", "20"}, 30s);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_EQ(Count(out, "[crasher] crashing now"), 3u) << out;
  EXPECT_THAT(out, HasSubstr("'crasher' exited with code 3; restart 1 of 2"));
  EXPECT_THAT(out, HasSubstr("'crasher' exited with code 3; restart 2 of 2"));
  EXPECT_THAT(out, HasSubstr("has used its 2 restarts within 30 s; giving up"));
  EXPECT_THAT(out, HasSubstr("required process 'crasher' failed; shutting down"));
}

TEST(LauncherTest, StartsDependentsAfterReadinessAndStopsInReverseOrder) {
  const auto b = WriteBringup("deps.yaml", R"(processes:
  source:
    components: [{type: demo_pose_source, name: src}]
  relay:
    depends_on: [source]
    components: [{type: demo_pose_echo, name: relay}]
    executors:
      main: {trigger: relay.pose, members: [relay]}
)");
  auto [rc, out] = RunCli({"launch", b, "--all-local", "--duration", "3"}, 30s);
  EXPECT_EQ(rc, 0) << out;
  const auto s_src = out.find("started 'source'");
  const auto ready = out.find("[source]");
  const auto s_relay = out.find("started 'relay'");
  const auto stop_relay = out.find("stopped 'relay'");
  const auto stop_src = out.find("stopped 'source'");
  ASSERT_NE(s_relay, std::string::npos) << out;
  EXPECT_LT(s_src, ready);
  EXPECT_LT(ready, s_relay) << "the relay starts only after the source's heartbeat";
  EXPECT_LT(stop_relay, stop_src) << "shutdown is in reverse start order";
}

TEST(LauncherTest, NeverReadyDependencyStopsWithCode3AndNamesIt) {
  const auto b = WriteBringup("never.yaml", R"(processes:
  broken:
    components: [{type: demo_pose_source, name: src}]
    overrides: ["src.radius_m:=-1"]
  user:
    depends_on: [broken]
    ready_timeout_s: 2
    command: [sh, -c, "sleep 10"]
)");
  auto [rc, out] = RunCli({"launch", b, "--all-local", "--duration", "20"}, 30s);
  EXPECT_EQ(rc, 3) << out;
  EXPECT_THAT(out, HasSubstr("out of range [0, 10]"));
  EXPECT_THAT(out, HasSubstr("'user' waited 2.0 s for broken (not ready: src)"));
}

TEST(LauncherTest, EmitsSystemdUnitsWithRestartPolicy) {
  const auto dir = TempPath("units");
  auto [rc, out] = RunCli({"launch", SourceDir() + "/bringup/demo.yaml", "--host", "ground", "--emit-systemd", dir});
  ASSERT_EQ(rc, 0) << out;
  std::ifstream f(dir + "/delta-echo.service");
  std::stringstream ss;
  ss << f.rdbuf();
  const auto unit = ss.str();
  EXPECT_THAT(unit, HasSubstr("Restart=on-failure"));
  EXPECT_THAT(unit, HasSubstr("RestartSec=0.5"));
  EXPECT_THAT(unit, HasSubstr("StartLimitBurst=4"));
  EXPECT_THAT(unit, HasSubstr("--process echo"));
  EXPECT_THAT(unit, HasSubstr("Requires=delta-source.service"));
}

// The robot's bringup for the onboard host: the units carry the host's generated Cyclone
// configuration (written beside them, for eth0 of that machine), and systemd accepts them.
TEST(LauncherTest, EmitsUnitsForTheRobotNetworkThatSystemdAccepts) {
  const auto dir = TempPath("robot_units");
  auto [rc, out] = RunCli({"launch", SourceDir() + "/bringup/robot.yaml", "--host", "onboard", "--emit-systemd", dir});
  ASSERT_EQ(rc, 0) << out;
  std::stringstream unit, xml;
  unit << std::ifstream(dir + "/delta-supervisor.service").rdbuf();
  xml << std::ifstream(dir + "/delta-dds-onboard.xml").rdbuf();
  EXPECT_THAT(unit.str(), HasSubstr("Environment=DELTA_DDS_CONFIG=" + dir + "/delta-dds-onboard.xml"));
  EXPECT_THAT(xml.str(), HasSubstr("<NetworkInterface name=\"eth0\"/>"));
  EXPECT_THAT(xml.str(), HasSubstr("<Peer address=\"192.168.1.20\"/>"));
  if (std::system("command -v systemd-analyze > /dev/null 2>&1") != 0) {
    std::printf("systemd-analyze not installed: the units' syntax is not checked\n");
    return;
  }
  const std::string verify = "cd '" + dir + "' && systemd-analyze verify *.service delta.target 2>&1";
  EXPECT_EQ(std::system(verify.c_str()), 0) << "systemd-analyze verify of " << dir;
}

}  // namespace
}  // namespace delta::testing

#include "delta/runtime/bringup.hpp"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "delta/components/register_all.hpp"
#include "delta/runtime/command_claims.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/host_dds_config.hpp"
#include "delta/runtime/lockstep_parties.hpp"
#include "delta/runtime/security_config.hpp"
#include "private_bringup.hpp"
#include "test_domain.hpp"

namespace delta::runtime {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::string Error(const std::string& yaml) {
  const auto p = (fs::temp_directory_path() / ("delta_bringup_" + std::to_string(getpid()) + ".yaml")).string();
  std::ofstream(p) << yaml;
  try {
    LoadBringup(p);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(BringupTest, ProjectBringupFilesLoad) {
  for (const auto& e : fs::directory_iterator(testing::SourceDir() + "/bringup")) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW(LoadBringup(e.path().string()));
  }
}

// What is tested in the twin is what flies: each component process of the real-time SIL
// bringups restarts as the robot.yaml process hosting the same component does.
TEST(BringupTest, SilBringupsRestartAsTheRobotDoes) {
  const Bringup robot = LoadBringup(testing::SourceDir() + "/bringup/robot.yaml");
  auto robot_policy = [&](const std::string& type) -> const RestartPolicy* {
    for (const auto& p : robot.processes) {
      for (const auto& c : p.components) {
        if (c.type == type) return &p.restart;
      }
    }
    return nullptr;
  };
  for (const char* file : {"sil_flight.yaml", "sil_flight_colocated.yaml"}) {
    const Bringup sil = LoadBringup(testing::SourceDir() + "/bringup/" + file);
    int checked = 0;
    for (const auto& p : sil.processes) {
      for (const auto& c : p.components) {
        const RestartPolicy* want = robot_policy(c.type);
        ASSERT_NE(want, nullptr) << file << ": component type " << c.type << " is not in robot.yaml";
        EXPECT_EQ(p.restart.policy, want->policy) << file << " process " << p.name;
        EXPECT_EQ(p.restart.delay_s, want->delay_s) << file << " process " << p.name;
        EXPECT_EQ(p.restart.max_restarts, want->max_restarts) << file << " process " << p.name;
        EXPECT_EQ(p.restart.window_s, want->window_s) << file << " process " << p.name;
        ++checked;
      }
    }
    EXPECT_GE(checked, 4) << file;
  }
}

// Each host sees only its own components: two processes commanding one topic are found when the
// file is loaded (delta launch), before anything starts.
TEST(BringupTest, OneWriterPerCommandTopicAcrossAllProcesses) {
  ComponentRegistry registry;
  components::RegisterAll(registry);
  for (const auto& e : fs::directory_iterator(testing::SourceDir() + "/bringup")) {
    if (e.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(CheckCommandWriters(LoadBringup(e.path().string()), registry)) << e.path();
  }
  const auto p = (fs::temp_directory_path() / ("delta_two_writers_" + std::to_string(getpid()) + ".yaml")).string();
  std::ofstream(p) << "processes:\n"
                      "  a:\n    components: [{type: mode_supervisor, name: supervisor}]\n"
                      "  b:\n    components: [{type: ground_allocator, name: ground}, "
                      "{type: mode_supervisor, name: backup}]\n";
  const Bringup b = LoadBringup(p);
  try {
    CheckCommandWriters(b, registry);
    ADD_FAILURE() << "two supervisors commanding the board were accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bringup '" + p +
                                    "': command topic 'delta/spinal/command' written by both "
                                    "'a/supervisor' and 'b/backup' (one writer per command topic)"));
  }
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const auto p = (fs::temp_directory_path() / (name + "_" + std::to_string(getpid()) + ".yaml")).string();
  std::ofstream(p) << text;
  return p;
}

// The ground and container variants are their base plus a difference.
TEST(BringupTest, AnIncludedFileIsTheBaseAndThisFileTheDifference) {
  const std::string base = WriteFile("delta_base",
                                     "deployment: {sim_time: true}\nprocesses:\n"
                                     "  a:\n    overrides: [\"x.k:=1\"]\n    components: [{type: t, name: x}]\n"
                                     "  b:\n    components: [{type: t, name: y}]\n");
  const std::string over = WriteFile("delta_over", "include: " + fs::path(base).filename().string() +
                                                       "\nprocesses:\n  a:\n    overrides: [\"x.k:=2\"]\n  b: ~\n"
                                                       "  c:\n    components: [{type: t, name: z}]\n");
  const Bringup b = LoadBringup(over);
  EXPECT_TRUE(b.sim_time) << "kept from the base";
  ASSERT_EQ(b.processes.size(), 2u) << "b removed, c added";
  EXPECT_EQ(b.Process("a").overrides, (std::vector<std::string>{"x.k:=2"})) << "a list replaces";
  EXPECT_EQ(b.Process("a").components.at(0).name, "x") << "a map merges";
  EXPECT_EQ(b.Process("c").components.at(0).name, "z");
  const std::string cycle = WriteFile("delta_cycle", "include: delta_cycle_" + std::to_string(getpid()) + ".yaml\n");
  EXPECT_THAT(Error("include: " + fs::path(cycle).filename().string() + "\n"), HasSubstr("more than 8 levels"));
  EXPECT_THAT(Error("include: ../elsewhere.yaml\n"), HasSubstr("must be in the same folder"));
  EXPECT_THAT(Error("include: delta_missing.yaml\n"), HasSubstr("delta_missing.yaml"));
}

// A scenario's private copy edits the whole chain: the link path is in the included file.
TEST(BringupTest, APrivateCopyEditsTheFilesItIncludes) {
  const std::string tag = "t" + std::to_string(getpid());
  const fs::path dir = fs::temp_directory_path();
  std::ofstream(dir / (tag + "_base.yaml"))
      << "processes:\n  sim:\n    command: [\"sim\", \"--link\", \"/tmp/link_a\"]\n";
  std::ofstream(dir / (tag + "_over.yaml")) << "# the overlay\ninclude: " << tag << "_base.yaml\nprocesses:\n"
                                            << "  other:\n    command: [\"true\"]\n";
  std::vector<std::string> copies;
  {
    const tools::PrivateBringup copy((dir / (tag + "_over.yaml")).string(), {{"/tmp/link_a", "/tmp/link_b"}}, "p");
    const Bringup b = LoadBringup(copy.path());
    EXPECT_EQ(b.Process("sim").command, (std::vector<std::string>{"sim", "--link", "/tmp/link_b"}));
    EXPECT_EQ(b.processes.size(), 2u);
    EXPECT_TRUE(fs::exists(dir / (".p_" + tag + "_base.yaml"))) << "the included file's copy";
  }
  EXPECT_FALSE(fs::exists(dir / (".p_" + tag + "_base.yaml"))) << "removed with the copy";
  EXPECT_FALSE(fs::exists(dir / (".p_" + tag + "_over.yaml")));
  EXPECT_THROW(tools::PrivateBringup((dir / (tag + "_over.yaml")).string(), {{"/tmp/nowhere", "x"}}, "q"),
               std::runtime_error);
}

// Nobody counts parties by hand: the simulator's --lockstep is computed from the executors.
TEST(BringupTest, LockstepPartiesAreTheExecutorsOfTheFilesOwnProcesses) {
  ComponentRegistry registry;
  components::RegisterAll(registry);
  auto parties = [&](const std::string& f) {
    return LockstepParties(LoadBringup(testing::SourceDir() + "/bringup/" + f), registry);
  };
  EXPECT_EQ(parties("sim.yaml"), 4) << "bridge, estimator, flight allocator, supervisor";
  EXPECT_EQ(parties("sim_ground.yaml"), 5) << "and the ground allocator";
  EXPECT_EQ(parties("sim_container.yaml"), 0) << "all inside the simulator";
  EXPECT_EQ(parties("sim_ground_container.yaml"), 0);
  EXPECT_EQ(ExpandCommandArg("${lockstep_parties}", "/bin", "f.yaml", {{"lockstep_parties", "5"}}), "5");
  try {
    ExpandCommandArg("--n=${lockstep_partys}", "/bin", "f.yaml", {{"lockstep_parties", "5"}});
    ADD_FAILURE() << "a misspelt variable was expanded";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("f.yaml: command argument '--n=${lockstep_partys}': unknown variable "
                                    "'${lockstep_partys}' (known here: bin, bringup, lockstep_parties)"));
  }
}

TEST(BringupTest, UnknownKeyIsNamed) {
  EXPECT_THAT(Error("processes:\n  a:\n    components: [x]\n    restrat: {policy: always}\n"),
              HasSubstr(":4: processes.a.restrat: unknown key"));
}

TEST(BringupTest, BadRestartPolicyIsNamed) {
  EXPECT_THAT(Error("processes:\n  a:\n    components: [x]\n    restart: {policy: sometimes}\n"),
              HasSubstr("processes.a.restart.policy: must be no, on-failure or always, got 'sometimes'"));
}

TEST(BringupTest, DependencyOnUnknownProcessIsRejected) {
  EXPECT_THAT(Error("processes:\n  a:\n    components: [x]\n    depends_on: [b]\n"),
              HasSubstr("processes.a.depends_on: no process named 'b'"));
}

TEST(BringupTest, HostedProcessNeedsACommandProcessToHostIt) {
  EXPECT_THAT(Error("processes:\n  a:\n    components: [x]\n    hosted_by: sim\n"),
              HasSubstr("processes.a.hosted_by: 'sim' is not a command process of this file"));
  EXPECT_THAT(Error("processes:\n  a:\n    components: [x]\n  b:\n    components: [y]\n    hosted_by: a\n"),
              HasSubstr("processes.b.hosted_by: 'a' is not a command process of this file"));
  EXPECT_EQ(Error("processes:\n  sim:\n    command: [true]\n  b:\n    components: [y]\n    hosted_by: sim\n"), "");
}

// The activation comes from the members (activation_test.cpp); here only what the file alone
// can tell is wrong.
TEST(BringupTest, ATriggeredExecutorHasAWatchdogNotARate) {
  EXPECT_THAT(
      Error("processes:\n  a:\n    components: [x]\n    executors:\n      e: {trigger: x.in, rate_hz: 400, members: "
            "[x]}\n"),
      HasSubstr("processes.a.executors.e: period_ms/rate_hz make a periodic executor; with a trigger the period is a "
                "watchdog (watchdog_ms)"));
  EXPECT_THAT(
      Error(
          "processes:\n  a:\n    components: [x]\n    executors:\n      e: {trigger: x.in, every: 0, members: [x]}\n"),
      HasSubstr("processes.a.executors.e.every: must be in 1..1000, got 0"));
  EXPECT_EQ(Error("processes:\n  a:\n    components: [x]\n    executors:\n      e: {members: [x]}\n"), "");
}

TEST(BringupTest, ExecutorThreadPolicyIsParsedAndItsRangesChecked) {
  const std::string head =
      "processes:\n  a:\n    components: [x]\n    executors:\n      e: {rate_hz: 100, members: [x], ";
  EXPECT_THAT(Error(head + "rt_priority: 0}\n"),
              HasSubstr("processes.a.executors.e.rt_priority: must be in 1..99 (SCHED_FIFO), got 0"));
  EXPECT_THAT(Error(head + "rt_priority: 120}\n"), HasSubstr("got 120"));
  EXPECT_THAT(Error(head + "cpus: 1}\n"),
              HasSubstr("processes.a.executors.e.cpus: must be a non-empty list of CPU numbers"));
  EXPECT_THAT(Error(head + "cpus: [0, -1]}\n"),
              HasSubstr("processes.a.executors.e.cpus: CPU numbers are 0..1023, got -1"));
  EXPECT_THAT(Error(head + "priority: 80}\n"), HasSubstr("priority"));
  const auto p = (fs::temp_directory_path() / ("delta_bringup_ok_" + std::to_string(getpid()) + ".yaml")).string();
  std::ofstream(p) << head << "rt_priority: 80, cpus: [1, 0]}\n";
  const Bringup b = LoadBringup(p);
  const auto& t = b.processes.at(0).executors.at(0).thread;
  ASSERT_TRUE(t.rt_priority.has_value());
  EXPECT_EQ(*t.rt_priority, 80);
  EXPECT_EQ(t.cpus, (std::vector<int>{1, 0}));
}

}  // namespace
}  // namespace delta::runtime

namespace delta::runtime {
namespace {

// deployment.hosts with interfaces: each host's configuration on its interface with the others
// as unicast peers and the robot link's discovery timing; what is missing is named.
TEST(HostDdsConfigTest, EachHostOnItsInterfaceWithTheOthersAsPeers) {
  const std::string file =
      WriteFile("delta_hosts",
                "deployment:\n  hosts:\n    onboard: {address: 10.1.0.1, interface: lo}\n"
                "    operator: {address: 10.1.0.2, interface: eth_robot}\n"
                "    nowhere: {address: 10.1.0.3}\n"
                "processes:\n  p: {host: onboard, components: [{type: demo_pose_source, name: s}]}\n");
  const Bringup b = LoadBringup(file);
  EXPECT_EQ(b.hosts.at("operator").interface, "eth_robot");
  const std::string xml = HostCycloneXml(b, "onboard");
  EXPECT_THAT(xml, HasSubstr("<NetworkInterface name=\"lo\"/>"));
  EXPECT_THAT(xml, HasSubstr("<Peer address=\"10.1.0.2\"/>"));
  EXPECT_THAT(xml, HasSubstr("<Peer address=\"10.1.0.3\"/>"));
  EXPECT_THAT(xml, HasSubstr("<Peer address=\"10.1.0.1\"/>")) << "its own processes find each other";
  EXPECT_THAT(xml, HasSubstr("<AllowMulticast>false</AllowMulticast>"));
  EXPECT_THAT(xml, HasSubstr("<ParticipantIndex>auto</ParticipantIndex>"));
  EXPECT_THAT(xml, HasSubstr("<SPDPInterval>1s</SPDPInterval>"));
  EXPECT_THAT(xml, HasSubstr("<LeaseDuration>3s</LeaseDuration>"));
  EXPECT_THAT([&] { HostCycloneXml(b, "operator"); },
              ::testing::ThrowsMessage<ConfigError>(
                  HasSubstr("deployment.hosts.operator.interface: 'eth_robot' does not exist on this machine")));
  EXPECT_NO_THROW(HostCycloneXml(b, "operator", /*check_interface=*/false)) << "another machine's interface";
  EXPECT_THAT([&] { HostCycloneXml(b, "nowhere"); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("deployment.hosts.nowhere.interface: required")));
  EXPECT_THAT([&] { HostCycloneXml(b, "mars"); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("host 'mars' is not in deployment.hosts")));
  EXPECT_THAT(Error("deployment:\n  hosts:\n    onboard: {interface: lo}\nprocesses:\n  p: {host: onboard}\n"),
              HasSubstr("deployment.hosts.onboard.address: required"));
}

// deployment.security: each host's configuration carries its role's identity (a host that runs
// processes is onboard, one that does not the operator, `role` overrides); missing files and
// unknown roles are named.
TEST(HostDdsConfigTest, WithSecurityEachHostPresentsItsRolesIdentity) {
  const fs::path keys = fs::temp_directory_path() / ("delta_keys_" + std::to_string(getpid()));
  const std::string head = "deployment:\n  security: " + keys.string() +
                           "\n  hosts:\n    onboard: {address: 127.0.0.1, interface: lo}\n"
                           "    ground: {address: 127.0.0.1, interface: lo}\n";
  const std::string procs = "processes:\n  p: {host: onboard, components: [{type: demo_pose_source, name: s}]}\n";
  const Bringup b = LoadBringup(WriteFile("delta_secure", head + procs));
  EXPECT_EQ(b.security, keys.string());
  EXPECT_EQ(HostRole(b, "onboard"), "onboard");
  EXPECT_EQ(HostRole(b, "ground"), "operator");
  EXPECT_THAT([&] { HostCycloneXml(b, "ground"); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("ca_cert.pem does not exist (make the directory with "
                                                              "`delta security init")));
  fs::create_directories(keys);
  for (const char* f : {"ca_cert.pem", "onboard_cert.pem", "onboard_key.pem", "launcher_cert.pem", "launcher_key.pem",
                        "operator_cert.pem", "operator_key.pem", "governance.p7s", "permissions.p7s"})
    std::ofstream(keys / f) << "x";
  const std::string ground = HostCycloneXml(b, "ground"), onboard = HostCycloneXml(b, "onboard");
  EXPECT_THAT(ground, HasSubstr("<IdentityCertificate>file:" + (keys / "operator_cert.pem").string()));
  EXPECT_THAT(ground, HasSubstr("<Governance>file:" + (keys / "governance.p7s").string()));
  EXPECT_THAT(onboard, HasSubstr("<PrivateKey>file:" + (keys / "onboard_key.pem").string()));
  EXPECT_THAT(HostCycloneXml(b, "onboard", true, "launcher"), HasSubstr("launcher_cert.pem"));
  EXPECT_THAT([&] { HostCycloneXml(b, "onboard", true, "mallory"); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("'mallory' is not an identity")));
  const std::string with_role =
      "deployment:\n  hosts:\n    onboard: {address: 127.0.0.1, interface: lo, role: operator}\n" + procs;
  EXPECT_EQ(HostRole(LoadBringup(WriteFile("delta_role", with_role)), "onboard"), "operator");
  EXPECT_THAT(Error("deployment:\n  hosts:\n    onboard: {address: 127.0.0.1, role: pilot}\n" + procs),
              HasSubstr("deployment.hosts.onboard.role: 'pilot' is neither onboard nor operator"));
  EXPECT_EQ(HostCycloneXml(LoadBringup(WriteFile("delta_plain",
                                                 head.substr(head.find("  hosts")).insert(0, "deployment:\n") + procs)),
                           "ground")
                .find("<Security>"),
            std::string::npos);
  fs::remove_all(keys);
}

}  // namespace
}  // namespace delta::runtime

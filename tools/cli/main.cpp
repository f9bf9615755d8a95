// delta: the command-line interface of the DELTA stack (ROS-like verbs over DDS).
#include <cstdio>
#include <cstring>
#include <string>

#include "commands.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/host.hpp"

namespace {

constexpr const char* kUsage = R"(usage: delta <verb> ...
  launch BRINGUP.yaml [--host NAME | --all-local] [--duration S] [--emit-systemd DIR]
  topic list | echo TOPIC [--count N] [--timeout S] | hz TOPIC [--window S]
  component list [--wait S]
  param get COMPONENT NAME | set COMPONENT NAME VALUE | dump [COMPONENT] | describe COMPONENT
  bench dds [--samples N]
  demo [--out DIR]
  scenario run hover|failsafe_mocap_loss [--seed N] [--out DIR]
  cmd arm|disarm|takeoff|land|force-land|halt
  spinal messages
  analyze tilt|alloc-bench [--out DIR] [--seed N] [--trials N]
Common flags: --domain N  --dds-config FILE  --partition P  --log-level L
Without --dds-config (or DELTA_DDS_CONFIG) every command uses the loopback-only default
configuration (config/cyclonedds.xml).
)";

}  // namespace

int main(int argc, char** argv) {
  delta::runtime::BlockStopSignals();
  if (argc < 2 || !std::strcmp(argv[1], "help") || !std::strcmp(argv[1], "--help")) {
    std::fputs(kUsage, stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string verb = argv[1];
  try {
    if (verb == "launch") return delta::tools::CmdLaunch(argc, argv);
    if (verb == "topic") return delta::tools::CmdTopic(argc, argv);
    if (verb == "component") return delta::tools::CmdComponent(argc, argv);
    if (verb == "param") return delta::tools::CmdParam(argc, argv);
    if (verb == "bench") return delta::tools::CmdBench(argc, argv);
    if (verb == "demo") return delta::tools::CmdDemo(argc, argv);
    if (verb == "analyze") return delta::tools::CmdAnalyze(argc, argv);
    if (verb == "spinal") return delta::tools::CmdSpinal(argc, argv);
    if (verb == "cmd") return delta::tools::CmdCmd(argc, argv);
    if (verb == "scenario") return delta::tools::CmdScenario(argc, argv);
    std::fprintf(stderr, "delta: unknown verb '%s'\n%s", verb.c_str(), kUsage);
    return 2;
  } catch (const delta::runtime::ConfigError& e) {
    std::fprintf(stderr, "delta %s: %s\n", verb.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "delta %s: %s\n", verb.c_str(), e.what());
    return 1;
  }
}

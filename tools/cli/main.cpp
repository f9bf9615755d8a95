// delta: the command-line interface of the DELTA stack (ROS-like verbs over DDS).
#include <cstdio>
#include <cstring>
#include <string>

#include "commands.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/host.hpp"
#include "usage.hpp"

int main(int argc, char** argv) {
  delta::runtime::BlockStopSignals();
  if (argc < 2 || !std::strcmp(argv[1], "help") || !std::strcmp(argv[1], "--help")) {
    std::fputs(delta::tools::HelpText().c_str(), stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string verb = argv[1];
  try {
    if (verb == "launch") return delta::tools::CmdLaunch(argc, argv);
    if (verb == "dds-config") return delta::tools::CmdDdsConfig(argc, argv);
    if (verb == "topic") return delta::tools::CmdTopic(argc, argv);
    if (verb == "component") return delta::tools::CmdComponent(argc, argv);
    if (verb == "param") return delta::tools::CmdParam(argc, argv);
    if (verb == "bench") return delta::tools::CmdBench(argc, argv);
    if (verb == "demo") return delta::tools::CmdDemo(argc, argv);
    if (verb == "analyze") return delta::tools::CmdAnalyze(argc, argv);
    if (verb == "spinal") return delta::tools::CmdSpinal(argc, argv);
    if (verb == "cmd") return delta::tools::CmdCmd(argc, argv);
    if (verb == "scenario") return delta::tools::CmdScenario(argc, argv);
    if (verb == "teleop") return delta::tools::CmdTeleop(argc, argv);
    if (verb == "ee") return delta::tools::CmdEe(argc, argv);
    if (verb == "record") return delta::tools::CmdRecord(argc, argv);
    if (verb == "replay") return delta::tools::CmdReplay(argc, argv);
    if (verb == "security") return delta::tools::CmdSecurity(argc, argv);
    std::fprintf(stderr, "delta: unknown verb '%s'\n%s", verb.c_str(), delta::tools::HelpText().c_str());
    return 2;
  } catch (const delta::runtime::ConfigError& e) {
    std::fprintf(stderr, "delta %s: %s\n", verb.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "delta %s: %s\n", verb.c_str(), e.what());
    return 1;
  }
}

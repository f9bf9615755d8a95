#pragma once
#include <cmath>
#include <string>
// Verbs of the `delta` CLI. Each takes argv after the verb and returns the exit code.
#include <Eigen/Core>

#include "delta/runtime/dds_config.hpp"
#include "tool_paths.hpp"

namespace delta::tools {

int CmdLaunch(int argc, char** argv);
int CmdDdsConfig(int argc, char** argv);
int CmdTopic(int argc, char** argv);
int CmdComponent(int argc, char** argv);
int CmdParam(int argc, char** argv);
int CmdBench(int argc, char** argv);
int CmdDemo(int argc, char** argv);
int CmdAnalyze(int argc, char** argv);
int CmdSpinal(int argc, char** argv);
int CmdCmd(int argc, char** argv);
int CmdScenario(int argc, char** argv);
int CmdTeleop(int argc, char** argv);
int CmdEe(int argc, char** argv);
int CmdRecord(int argc, char** argv);
int CmdReplay(int argc, char** argv);
int CmdSecurity(int argc, char** argv);
}  // namespace delta::tools

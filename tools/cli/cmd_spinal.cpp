// delta spinal messages: every message type the Spinal bridge speaks, as "<type> <md5>".
#include <cstdio>
#include <string>

#include "commands.hpp"
#include "delta/runtime/error.hpp"
#include "delta/spinal/md5.hpp"
#include "usage.hpp"

namespace delta::tools {

int CmdSpinal(int argc, char** argv) {
  if (argc < 3 || std::string(argv[2]) != "messages") throw runtime::ConfigError(Usage("spinal"));
  for (const auto& t : spinal::AllMessageTypes()) {
    // Exactly "<type> <md5>"; Imu and DesireCoord appear twice, once per firmware generation.
    std::printf("%.*s %s\n", static_cast<int>(t.type.size()), t.type.data(), spinal::Ros1Md5(t.definition).c_str());
  }
  return 0;
}

}  // namespace delta::tools

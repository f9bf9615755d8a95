#pragma once
// Test isolation: each test process reserves a DDS domain id in 1..100 (as ROS's
// domain_coordinator does, by binding 127.0.0.1:32768+id) and a unique partition, so that
// tests running in parallel never see each other's traffic.
#include <string>

#include "delta/runtime/dds_config.hpp"

namespace delta::testing {

// The domain reserved for this test process (reserved on first call, held until exit).
int TestDomainId();
// Loopback default configuration on the reserved domain with a partition unique to the process.
runtime::DdsConfig TestDds();
// Directory with the built binaries (DELTA_BIN_DIR, set by ctest).
std::string BinDir();
std::string SourceDir();

}  // namespace delta::testing

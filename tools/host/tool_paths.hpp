#pragma once
// Where the tools find their siblings and the source tree.
#include <string>

namespace delta::tools {

// Directory of the running executable (the build's bin/), for sibling binaries.
std::string BinDir();
// Source tree (bringup/, config/), baked in at build time; DELTA_SOURCE_DIR overrides.
std::string SourceDir();

}  // namespace delta::tools

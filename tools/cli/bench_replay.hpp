#pragma once
// delta bench replay FILE.mcap: see bench_replay.cpp.
#include "cli_args.hpp"

namespace delta::tools {

int BenchReplay(const Args& a);

}  // namespace delta::tools

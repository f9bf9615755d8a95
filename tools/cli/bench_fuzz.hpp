#pragma once
// delta bench fuzz [--runs N] [--seed S] [--corpus DIR] [--out DIR]: see bench_fuzz.cpp.
#include "cli_args.hpp"

namespace delta::tools {

int BenchFuzz(const Args& a);

}  // namespace delta::tools

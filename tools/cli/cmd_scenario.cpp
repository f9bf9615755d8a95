// delta scenario run <name> [--seed N] [--out DIR] [--lockstep]: one of the paper's experiments in
// the SIL twin (tools/cli/scenario/), writing DIR/metrics.json (default results/<name>/), a CSV and
// plots. --lockstep runs bringup/sim.yaml in simulated time: the same seed gives the same metrics.
#include <cstdio>

#include "cli_args.hpp"
#include "commands.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/logging.hpp"
#include "scenario/scenario_result.hpp"
#include "usage.hpp"

namespace delta::tools {

int CmdScenario(int argc, char** argv) {
  auto flags = kDdsFlags;
  flags.insert(flags.end(), {"--seed", "--out", "--bringup", "--profile"});
  Args a(argc, argv, 2, flags, {"--lockstep", "--container"});
  runtime::ConfigureLogging(a.Get("--log-level", "info"));
  const auto& pos = a.positional();
  if (pos.size() != 2 || pos[0] != "run") throw runtime::ConfigError(Usage("scenario"));
  const std::string out = a.Get("--out", "results/" + pos[1]);
  const double seed = a.GetDouble("--seed", 1);
  if (seed < 0 || seed != static_cast<unsigned>(seed)) throw runtime::ConfigError("--seed must be a non-negative integer");
  const bool lockstep = a.Has("--lockstep") || a.Has("--container");
  if (lockstep && a.Has("--bringup")) throw runtime::ConfigError("--bringup is for real-time runs; lockstep uses bringup/sim.yaml (or sim_container.yaml)");
  const std::string profile = a.Get("--profile", "min_jerk");
  if (profile != "min_jerk" && profile != "linear") throw runtime::ConfigError("--profile must be min_jerk or linear, got '" + profile + "'");
  const ScenarioResult r =
      RunScenario(pos[1], DdsFromArgs(a, 23), out, {static_cast<unsigned>(seed), lockstep, a.Has("--container"), a.Get("--bringup", ""), profile == "linear"});
  std::printf("%s\n", r.summary.c_str());
  if (!r.passed) std::printf("FAILED: %s\n", r.failure.c_str());
  std::printf("wrote %s/metrics.json\n", out.c_str());
  return r.passed ? 0 : 1;
}

}  // namespace delta::tools

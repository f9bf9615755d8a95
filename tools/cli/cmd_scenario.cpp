// delta scenario run <name> [--seed N] [--out DIR] [--lockstep]: one of the paper's experiments in
// the SIL twin (tools/scenario/), writing DIR/metrics.json (default results/<name>/), a CSV and
// plots. --lockstep runs bringup/sim.yaml in simulated time: the same seed gives the same metrics.
// delta scenario campaign <name> --seeds A-B [--jobs J]: the same over many seeds (campaign.hpp).
#include <cstdio>

#include "cli_args.hpp"
#include "commands.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/logging.hpp"
#include "scenario/campaign.hpp"
#include "scenario/drill_matrix.hpp"
#include "scenario/scenario_result.hpp"
#include "usage.hpp"

namespace delta::tools {

namespace {

// delta scenario campaign NAME --seeds A-B [--jobs J] [--out DIR] [run flags]
int Campaign(const Args& a, const std::string& name) {
  if (!a.Has("--seeds"))
    throw runtime::ConfigError("scenario campaign: --seeds A-B (or A,B,C) is required\n" + Usage("scenario"));
  if (a.Has("--seed"))
    throw runtime::ConfigError("scenario campaign: --seed is for 'scenario run'; a campaign takes --seeds A-B");
  CampaignOptions o;
  o.scenario = name;
  o.seeds = ParseSeedList(a.Get("--seeds"), "--seeds");
  o.out = a.Get("--out", "results/campaign/" + name);
  const double jobs = a.GetDouble("--jobs", 1);
  if (jobs != static_cast<int>(jobs)) throw runtime::ConfigError("--jobs must be an integer");
  o.jobs = static_cast<int>(jobs);
  const runtime::DdsConfig dds = DdsFromArgs(a);
  o.first_domain = dds.domain_id;
  if (o.first_domain + o.jobs - 1 > 232)
    throw runtime::ConfigError("--domain " + std::to_string(o.first_domain) + " + --jobs exceeds DDS domain 232");
  o.partition = dds.partition;
  for (const char* f : {"--lockstep", "--container", "--nominal"}) {
    if (a.Has(f)) o.run_flags.push_back(f);
  }
  for (const char* f : {"--bringup", "--profile", "--drill"}) {
    if (a.Has(f)) o.run_flags.insert(o.run_flags.end(), {f, a.Get(f)});
  }
  if (a.Has("--log-level")) o.run_flags.insert(o.run_flags.end(), {"--log-level", a.Get("--log-level")});
  std::printf("campaign %s: %zu seeds, %d at a time, in %s\n", name.c_str(), o.seeds.size(), o.jobs, o.out.c_str());
  const int failed = RunCampaign(o);
  std::printf("campaign %s: %zu of %zu seeds succeeded; summary in %s/summary.md and summary.json\n", name.c_str(),
              o.seeds.size() - failed, o.seeds.size(), o.out.c_str());
  if (failed > 0)
    std::printf("FAILED: %d seed(s) failed; they are listed by reason in %s/summary.md\n", failed, o.out.c_str());
  return failed > 0 ? 1 : 0;
}

}  // namespace

int CmdScenario(int argc, char** argv) {
  auto flags = kDdsFlags;
  flags.insert(flags.end(), {"--seed", "--seeds", "--jobs", "--out", "--bringup", "--profile", "--drill"});
  Args a(argc, argv, 2, flags, {"--lockstep", "--container", "--nominal", "--no-restart"});
  runtime::ConfigureLogging(a.Get("--log-level", "info"));
  const auto& pos = a.positional();
  if (pos.size() == 2 && pos[0] == "campaign") return Campaign(a, pos[1]);
  if (pos.size() == 1 && pos[0] == "drills") {
    DrillMatrixOptions d;
    d.out = a.Get("--out", d.out);
    d.first_seed = static_cast<unsigned>(a.GetDouble("--seed", d.first_seed));
    const auto dds = DdsFromArgs(a);
    d.domain = dds.domain_id;
    d.partition = dds.partition;
    return RunDrillMatrix(d) == 0 ? 0 : 1;
  }
  if (pos.size() != 2 || pos[0] != "run") throw runtime::ConfigError(Usage("scenario"));
  if (a.Has("--seeds") || a.Has("--jobs")) throw runtime::ConfigError("--seeds and --jobs are for 'scenario campaign'");
  const std::string out = a.Get("--out", "results/" + pos[1]);
  const double seed = a.GetDouble("--seed", 1);
  if (seed < 0 || seed != static_cast<unsigned>(seed))
    throw runtime::ConfigError("--seed must be a non-negative integer");
  const bool lockstep = a.Has("--lockstep") || a.Has("--container");
  if (lockstep && a.Has("--bringup"))
    throw runtime::ConfigError(
        "--bringup is for real-time runs; lockstep uses bringup/sim.yaml (or sim_container.yaml)");
  const std::string profile = a.Get("--profile", "min_jerk");
  if (profile != "min_jerk" && profile != "linear")
    throw runtime::ConfigError("--profile must be min_jerk or linear, got '" + profile + "'");
  if (pos[1] == "drill" && !a.Has("--drill"))
    throw runtime::ConfigError("scenario drill: --drill PROCESS:FAULT:PHASE is required (e.g. bridge:kill:hover)");
  if (pos[1] != "drill" && a.Has("--drill")) throw runtime::ConfigError("--drill is for 'scenario run drill'");
  ScenarioOptions so{static_cast<unsigned>(seed), lockstep,          a.Has("--container"), a.Get("--bringup", ""),
                     profile == "linear",         a.Has("--nominal")};
  so.drill = a.Get("--drill", "");
  so.drill_no_restart = a.Has("--no-restart");
  if (so.drill_no_restart && pos[1] != "drill") throw runtime::ConfigError("--no-restart is for 'scenario run drill'");
  const ScenarioResult r = RunScenario(pos[1], DdsFromArgs(a), out, so);
  std::printf("%s\n", r.summary.c_str());
  if (!r.passed) std::printf("FAILED: %s\n", r.failure.c_str());
  std::printf("wrote %s/metrics.json\n", out.c_str());
  return r.passed ? 0 : 1;
}

}  // namespace delta::tools

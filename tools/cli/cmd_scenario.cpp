// delta scenario run <name> [--seed N] [--out DIR] [--lockstep]: one of the paper's experiments in
// the SIL twin (tools/scenario/), writing DIR/metrics.json (default results/<name>/), a CSV and
// plots. --lockstep runs bringup/sim.yaml in simulated time: the same seed gives the same metrics.
// delta scenario campaign <name> --seeds A-B [--jobs J]: the same over many seeds (campaign.hpp).
// delta scenario drills: the fault-drill matrix. Parsed with CLI11 (`delta scenario run --help`).
#include <cstdio>
#include <optional>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "dds_flags.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/logging.hpp"
#include "scenario/campaign.hpp"
#include "scenario/drill_matrix.hpp"
#include "scenario/scenario_result.hpp"
#include "usage.hpp"

namespace delta::tools {

namespace {

// The flags `run` and `campaign` share: how each run of the scenario is made.
struct RunFlags {
  ScenarioOptions options;
  std::string profile = "min-jerk";
};

void AddRunFlags(CLI::App& app, RunFlags& f) {
  auto* bringup =
      app.add_option("--bringup", f.options.bringup, "real time: another bringup file than bringup/sil_flight.yaml");
  app.add_flag("--lockstep", f.options.lockstep, "bringup/sim.yaml in simulated time (reproducible)")
      ->excludes(bringup);
  app.add_flag("--container", f.options.container, "lockstep with every component in one process")->excludes(bringup);
  app.add_option("--profile", f.profile, "stand-up: the roll profile")
      ->transform([](std::string s) { return CliName(s); })
      ->check(CLI::IsMember({"min-jerk", "linear"}));
  app.add_flag("--nominal", f.options.nominal, "the twin as described: no per-seed mass/CoG/motor/pose spread");
  app.add_option("--scene", f.options.scene, "manipulation: the twin's props from this YAML scene (config/scenes/)")
      ->check(CLI::ExistingFile);
  app.add_option("--stream", f.options.stream,
                 "joystick-reach|joystick-button|joystick-door: a recorded joystick stream (tests/data/joystick/)")
      ->check(CLI::ExistingFile);
  app.add_option("--mass", f.options.object_mass_kg, "grasp-flight: the box's mass in kg instead of the scene's")
      ->check(CLI::Range(0.005, 10.0));
  app.add_flag("--record", f.options.record,
               "every registered topic into OUT/NAME.mcap (delta record --info reads it)");
  app.add_option("--drill", f.options.drill, "drill: PROCESS:FAULT:PHASE, e.g. bridge:kill:hover");
  app.add_flag("--no-restart", f.options.drill_no_restart, "drill: the bridge required and never restarted");
}

// What the runs of a campaign are given: the same flags, as `delta scenario run` spells them.
std::vector<std::string> RunFlagArgs(const RunFlags& f) {
  std::vector<std::string> args;
  const ScenarioOptions& o = f.options;
  if (o.lockstep) args.push_back("--lockstep");
  if (o.container) args.push_back("--container");
  if (o.nominal) args.push_back("--nominal");
  if (!o.bringup.empty()) args.insert(args.end(), {"--bringup", o.bringup});
  if (f.profile != "min-jerk") args.insert(args.end(), {"--profile", f.profile});
  if (!o.drill.empty()) args.insert(args.end(), {"--drill", o.drill});
  if (!o.scene.empty()) args.insert(args.end(), {"--scene", o.scene});
  if (!o.stream.empty()) args.insert(args.end(), {"--stream", o.stream});
  if (o.drill_no_restart) args.push_back("--no-restart");
  if (o.record) args.push_back("--record");
  if (o.object_mass_kg > 0.0) args.insert(args.end(), {"--mass", std::to_string(o.object_mass_kg)});
  return args;
}

int Run(const std::string& cli_name, RunFlags f, const runtime::DdsConfig& dds, std::string out) {
  const std::string name = ScenarioId(cli_name);
  if (out.empty()) out = "results/" + name;
  f.options.lockstep = f.options.lockstep || f.options.container;
  f.options.linear_profile = f.profile == "linear";
  if (name == "drill" && f.options.drill.empty())
    throw runtime::ConfigError("scenario drill: --drill PROCESS:FAULT:PHASE is required (e.g. bridge:kill:hover)");
  if (name != "drill" && (!f.options.drill.empty() || f.options.drill_no_restart))
    throw runtime::ConfigError("--drill and --no-restart are for 'scenario run drill'");
  const ScenarioResult r = RunScenario(cli_name, dds, out, f.options);
  std::printf("%s\n", r.summary.c_str());
  if (!r.passed) std::printf("FAILED: %s\n", r.failure.c_str());
  std::printf("wrote %s/metrics.json\n", out.c_str());
  return r.passed ? 0 : 1;
}

int Campaign(CampaignOptions o, const RunFlags& f, const DdsFlags& dds_flags, const std::optional<std::string>& seeds) {
  if (!seeds) throw runtime::ConfigError("scenario campaign: --seeds A-B (or A,B,C) is required\n" + Usage("scenario"));
  o.seeds = ParseSeedList(*seeds, "--seeds");
  o.scenario = ScenarioId(o.scenario);
  if (o.out.empty()) o.out = "results/campaign/" + o.scenario;
  const runtime::DdsConfig dds = ResolveDds(dds_flags);
  o.first_domain = dds.domain_id;
  if (o.first_domain + o.jobs - 1 > 232)
    throw runtime::ConfigError("--domain " + std::to_string(o.first_domain) + " + --jobs exceeds DDS domain 232");
  o.partition = dds.partition;
  o.run_flags = RunFlagArgs(f);
  if (!dds_flags.log_level.empty()) o.run_flags.insert(o.run_flags.end(), {"--log-level", dds_flags.log_level});
  std::printf("campaign %s: %zu seeds, %d at a time, in %s\n", o.scenario.c_str(), o.seeds.size(), o.jobs,
              o.out.c_str());
  const int failed = RunCampaign(o);
  std::printf("campaign %s: %zu of %zu seeds succeeded; summary in %s/summary.md and summary.json\n",
              o.scenario.c_str(), o.seeds.size() - failed, o.seeds.size(), o.out.c_str());
  if (failed > 0)
    std::printf("FAILED: %d seed(s) failed; they are listed by reason in %s/summary.md\n", failed, o.out.c_str());
  return failed > 0 ? 1 : 0;
}

}  // namespace

int CmdScenario(int argc, char** argv) {
  CLI::App app("one of the paper's experiments in the SIL twin, a seed campaign or the fault drills", "delta scenario");
  app.require_subcommand(1);
  app.fallthrough();  // the DDS flags may follow the subcommand, as in every other verb
  DdsFlags dds;
  AddDdsFlags(app, dds);

  auto* run = app.add_subcommand("run", "one scenario: metrics.json, a CSV and plots in --out");
  std::string name, out;
  RunFlags run_flags;
  run->add_option("NAME", name, std::string(kScenarioNames))->required();
  run->add_option("--seed", run_flags.options.seed, "initial pose, mass/CoG/motor spread and noise");
  run->add_option("--out", out, "output folder (default results/NAME)");
  AddRunFlags(*run, run_flags);

  auto* campaign = app.add_subcommand("campaign", "one scenario over many seeds, each its own run");
  CampaignOptions co;
  std::optional<std::string> seeds;
  RunFlags campaign_flags;
  campaign->add_option("NAME", co.scenario, std::string(kScenarioNames))->required();
  campaign->add_option("--seeds", seeds, "A-B (inclusive) or A,B,C");
  campaign->add_option("--jobs", co.jobs, "runs at a time, each on its own DDS domain")->check(CLI::Range(1, 64));
  campaign->add_option("--out", co.out, "output folder (default results/campaign/NAME)");
  AddRunFlags(*campaign, campaign_flags);

  auto* drills = app.add_subcommand("drills", "the whole fault-drill matrix, one cell after the other");
  DrillMatrixOptions d;
  drills->add_option("--seed", d.first_seed, "seed of the first cell");
  drills->add_option("--out", d.out, "output folder");

  try {
    app.parse(argc - 1, argv + 1);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);  // the help of the subcommand asked for
  } catch (const CLI::ParseError& e) {
    throw runtime::ConfigError(std::string(e.what()) + "\n" + Usage("scenario"));
  }
  runtime::ConfigureLogging(dds.log_level);
  if (run->parsed()) return Run(name, run_flags, ResolveDds(dds), out);
  if (campaign->parsed()) return Campaign(co, campaign_flags, dds, seeds);
  const runtime::DdsConfig resolved = ResolveDds(dds);
  d.domain = resolved.domain_id;
  d.partition = resolved.partition;
  return RunDrillMatrix(d) == 0 ? 0 : 1;
}

}  // namespace delta::tools

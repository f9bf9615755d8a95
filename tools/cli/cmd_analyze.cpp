// delta analyze <tilt|joint-torque|payload|ee-force|alloc-bench|ik-bench> [--out DIR] [--seed N] [--trials N] [--robot
// FILE]
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "cli_args.hpp"
#include "commands.hpp"
#include "delta/analysis/analyses.hpp"
#include "delta/runtime/error.hpp"
#include "scenario/scenario_names.hpp"
#include "usage.hpp"

namespace delta::tools {

int CmdAnalyze(int argc, char** argv) {
  Args a(argc, argv, 2, {"--out", "--seed", "--trials", "--robot"}, {});
  if (a.positional().size() != 1) throw runtime::ConfigError(Usage("analyze"));
  const std::string name = CliName(a.positional()[0]);  // joint_torque: an alias of joint-torque
  analysis::AnalysisOptions o;
  o.out_dir = a.Get("--out", "results/analyze/" + name);
  o.seed = static_cast<unsigned>(a.GetDouble("--seed", 1));
  o.trials = static_cast<int>(a.GetDouble("--trials", 1000));
  std::filesystem::create_directories(o.out_dir);
  const auto robot = model::LoadRobotDescription(a.Get("--robot", SourceDir() + "/config/robot_delta.yaml"));
  int rc = 0;
  if (name == "alloc-bench")
    rc = analysis::RunAllocBench(robot, o);
  else if (name == "tilt")
    rc = analysis::RunTiltDesign(robot, o);
  else if (name == "joint-torque")
    rc = analysis::RunJointTorque(robot, o);
  else if (name == "payload")
    rc = analysis::RunPayload(robot, o);
  else if (name == "ee-force")
    rc = analysis::RunEndEffectorForce(robot, o);
  else if (name == "ik-bench")
    rc = analysis::RunIkBench(robot, o);
  else
    throw runtime::ConfigError("unknown analysis '" + name +
                               "' (available: tilt, joint-torque, payload, ee-force, alloc-bench, ik-bench)");
  std::printf("wrote %s/metrics.json\n", o.out_dir.c_str());
  const std::string plot =
      "/usr/bin/python3 " + SourceDir() + "/tools/analysis/plot_analysis.py " + name + " " + o.out_dir;
  if (name != "tilt" && name != "ik-bench" && std::system(plot.c_str()) != 0)
    std::fprintf(stderr, "delta analyze: plotting failed (is python3-matplotlib installed?)\n");
  return rc;
}

}  // namespace delta::tools

#pragma once
// One synopsis per verb of the `delta` CLI: `delta help` lists them and each verb's own usage error
// quotes its line, so the two cannot drift apart (they had: the help listed two of nine scenarios).
#include <array>
#include <string>
#include <string_view>

#include "scenario/scenario_names.hpp"

namespace delta::tools {

struct VerbUsage {
  std::string_view verb, synopsis;
};

inline constexpr std::array kVerbUsages{
    VerbUsage{"launch",
              "launch BRINGUP.yaml [--host NAME | --all-local] [--duration S] [--emit-systemd DIR] "
              "[--extra-lockstep-parties N]"},
    VerbUsage{"dds-config",
              "dds-config BRINGUP.yaml --host NAME [--identity onboard|launcher|operator] [--no-check]   (the host's "
              "Cyclone configuration)"},
    VerbUsage{"topic", "topic list | echo TOPIC [--count N] [--timeout S] | hz TOPIC [--window S]"},
    VerbUsage{"component", "component list [--wait S]"},
    VerbUsage{"param", "param get COMPONENT NAME | set COMPONENT NAME VALUE | dump [COMPONENT] | describe COMPONENT"},
    VerbUsage{
        "bench",
        "bench dds [--samples N] [--seconds S] | bench fuzz [--runs N] [--seed S] [--corpus DIR] [--out DIR] [--fast] "
        "| bench replay FILE.mcap"},
    VerbUsage{"demo", "demo [--out DIR]"},
    VerbUsage{
        "scenario",
        "scenario run NAME [--seed N] [--out DIR] [--lockstep [--container] | --bringup FILE] [--profile "
        "min-jerk|linear] [--nominal] [--scene FILE] [--stream FILE] [--record]\n"
        "         | run drill --drill PROCESS:FAULT:PHASE [--seed N] (kill|hang of "
        "bridge|estimator|flight|ground|supervisor in takeoff|hover|land|standing|rolling)\n"
        "         | drills [--seed FIRST] [--out DIR]   (the whole fault-drill matrix, one cell after the other)\n"
        "         | campaign NAME --seeds A-B|A,B,C [--jobs J] [--out DIR] [the run flags]"},
    VerbUsage{"cmd",
              "cmd arm|disarm|takeoff|land|force-land|halt|goto X Y Z [YAW]|joints Q1 Q2 [...]|joints "
              "standard|open|square|stand|roll PITCH_RATE [YAW_RATE]|down|fly|locomotion|manipulation|grasp WIDTH "
              "[MASS]|grasp joints Q1 Q2 [...] [MASS]|release|magnet on [MASS]|off [handover]"},
    VerbUsage{"teleop",
              "teleop [--device /dev/input/jsN | --name NAME] [--layout ps4_kernel|ps4_ds4drv|auto] [--rate HZ] "
              "[--keyboard] [--duration S] [--grasp-width M [--grasp-mass KG]]"},
    VerbUsage{"ee", "ee X Y Z [--world] [--velocity] [--yaw RAD] [--timeout S]"},
    VerbUsage{"record", "record TOPIC... | --all -o FILE.mcap [--duration S] | record --info FILE.mcap"},
    VerbUsage{"replay",
              "replay FILE.mcap [--rate R] [--topic T]... [--include-commands] [--delay S]   (into partition "
              "'replay' unless --partition)"},
    VerbUsage{"security",
              "security init DIR --bringup FILE [--days N] [--force]   (CA, identities, signed governance and "
              "permissions)"},
    VerbUsage{"spinal", "spinal messages"},
    VerbUsage{"analyze",
              "analyze tilt|joint-torque|payload|ee-force|alloc-bench|ik-bench [--out DIR] [--seed N] [--trials N]"},
};

// "usage: delta <synopsis>" of one verb (the scenario line also names the scenarios).
inline std::string Usage(std::string_view verb) {
  for (const auto& v : kVerbUsages) {
    if (v.verb != verb) continue;
    std::string s = "usage: delta " + std::string(v.synopsis);
    if (verb == "scenario") s += "\n  NAME: " + std::string(kScenarioNames);
    return s;
  }
  return "usage: delta " + std::string(verb);
}

// The help text: every verb's synopsis, the scenario names and the common flags.
inline std::string HelpText() {
  std::string s = "usage: delta <verb> ...\n";
  for (const auto& v : kVerbUsages) s += "  " + std::string(v.synopsis) + "\n";
  s += "Scenarios: " + std::string(kScenarioNames) + "\n";
  s += "Names are kebab-case; their snake_case spellings (aerial_transform, force_land) are aliases.\n";
  s += "Common flags: --domain N  --dds-config FILE  --partition P  --log-level L\n"
       "Without --dds-config (or DELTA_DDS_CONFIG) every command uses the loopback-only default\n"
       "configuration (config/cyclonedds.xml).\n";
  return s;
}

}  // namespace delta::tools

#pragma once
// The bringup file: one YAML describing the processes of the onboard PC and the host PC, which
// components each hosts, their executors, parameter files, restart policy and dependencies.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "delta/runtime/thread_policy.hpp"
#include "delta/runtime/time.hpp"

namespace delta::runtime {

struct ComponentInstance {
  std::string type;
  std::string name;
};

// An executor of the bringup: which steps run together and on which thread. Their activation is
// the one the members declare; each field below, when set, overrides that part of it.
struct ExecutorConfig {
  std::string name;
  std::optional<Duration> period;         // period_ms / rate_hz: periodic, without a trigger
  std::optional<Duration> watchdog;       // watchdog_ms: with a trigger
  std::optional<std::string> trigger;     // "component.input"
  std::optional<uint32_t> trigger_every;  // run on every n-th trigger sample (100 Hz control on a 200 Hz chain)
  std::string mode = "chain";             // chain | let
  std::vector<std::string> members;       // "component" (all its steps) or "component.step"
  ThreadPolicy thread;                    // rt_priority (SCHED_FIFO), cpus
};

struct RestartPolicy {
  std::string policy = "no";  // no | on-failure | always
  double delay_s = 1.0;
  int max_restarts = 3;  // within window_s
  double window_s = 60.0;
};

struct ProcessConfig {
  std::string name;
  std::string host = "onboard";
  bool required = false;
  RestartPolicy restart;
  double sigterm_timeout_s = 3.0;
  std::vector<std::string> depends_on;
  std::vector<std::string> params;  // resolved paths
  std::vector<std::string> overrides;
  std::vector<ComponentInstance> components;
  std::vector<ExecutorConfig> executors;
  std::vector<std::string> command;  // a plain program instead of components
  double ready_timeout_s = 10.0;
  // Its components run inside that (command) process, which loads them from this file
  // (delta_sim --host-bringup ${bringup} --host-process NAME); the launcher starts nothing for it.
  std::string hosted_by;
};

// A command argument of the file with ${bin} (the build's bin folder), ${bringup} (the file
// itself, for a process hosting another's components) and the launcher's `variables` (e.g.
// ${lockstep_parties}) expanded; any other ${...} is a ConfigError naming it.
std::string ExpandCommandArg(std::string arg, const std::string& bin_dir, const std::string& bringup_path,
                             const std::map<std::string, std::string>& variables = {});

// The file's YAML with its `include:` chain merged: the included file first, then this one on
// top (maps merge key by key, anything else replaces, a null value removes the key). Relative
// paths in either resolve against this file's folder. Throws ConfigError naming the file.
YAML::Node LoadBringupYaml(const std::string& path);

// One machine of the deployment (deployment.hosts.NAME): its address on the robot network and
// the interface that network is on ("" when the file gives none: loopback use only).
struct HostEntry {
  std::string address, interface;
  std::string role;  // DDS Security identity: "onboard" or "operator"; "" = derived (security_config.hpp)
};

struct Bringup {
  std::string path;
  std::optional<int> domain_id;
  std::string partition;
  std::string dds_config;  // resolved path or ""
  std::string security;    // DDS Security directory (delta security init), resolved path or "" (off)
  bool sim_time = false;
  std::map<std::string, HostEntry> hosts;
  std::vector<ProcessConfig> processes;  // in file order
  const ProcessConfig& Process(const std::string& name) const;
};

// Parses and validates; relative paths are resolved against the bringup file's directory.
// Throws ConfigError naming file and key.
Bringup LoadBringup(const std::string& path);

}  // namespace delta::runtime

// delta launch BRINGUP.yaml [--host NAME | --all-local] [--duration S] [--emit-systemd DIR], and
// delta dds-config BRINGUP.yaml --host NAME: a host's Cyclone configuration of the robot network.
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "cli_args.hpp"
#include "commands.hpp"
#include "delta/components/register_all.hpp"
#include "delta/runtime/command_claims.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/host_dds_config.hpp"
#include "delta/runtime/lockstep_parties.hpp"
#include "delta/runtime/logging.hpp"
#include "delta/runtime/participant.hpp"
#include "delta/runtime/security_config.hpp"
#include "launcher.hpp"
#include "systemd_units.hpp"
#include "usage.hpp"

namespace delta::tools {

namespace {

// The host's generated configuration in a file the launcher and its children read.
// `identity`: "" for the host's processes, "launcher" for the launcher's own participant.
std::string WriteHostDdsConfig(const runtime::Bringup& b, const std::string& host, const std::string& identity = "") {
  const std::string xml = runtime::HostCycloneXml(b, host, true, identity);
  const char* dir = std::getenv("XDG_RUNTIME_DIR");
  const std::string path = std::string(dir && *dir ? dir : "/tmp") + "/delta-dds-" + host +
                           (identity.empty() ? "" : "-" + identity) + "-" + std::to_string(getpid()) + ".xml";
  std::ofstream f(path);
  if (!(f << xml)) throw runtime::ConfigError("cannot write the DDS configuration of host '" + host + "' to " + path);
  auto log = runtime::MakeLogger("launch");
  log->info("DDS: host '{}' on {} ({}), configuration {}", host, b.hosts.at(host).interface, b.hosts.at(host).address,
            path);
  return path;
}

}  // namespace

// delta dds-config BRINGUP.yaml --host NAME [--no-check]: the host's Cyclone configuration.
int CmdDdsConfig(int argc, char** argv) {
  Args a(argc, argv, 2, {"--host", "--identity"}, {"--no-check"});
  if (a.positional().size() != 1 || !a.Has("--host")) throw runtime::ConfigError(Usage("dds-config"));
  const auto bringup = runtime::LoadBringup(a.positional()[0]);
  if (a.Has("--identity") && bringup.security.empty())
    throw runtime::ConfigError(bringup.path + ": --identity needs deployment.security (delta security init)");
  std::fputs(runtime::HostCycloneXml(bringup, a.Get("--host"), !a.Has("--no-check"), a.Get("--identity")).c_str(),
             stdout);
  return 0;
}

int CmdLaunch(int argc, char** argv) {
  auto flags = kDdsFlags;
  flags.insert(flags.end(), {"--host", "--duration", "--emit-systemd", "--extra-lockstep-parties"});
  Args a(argc, argv, 2, flags, {"--all-local"});
  runtime::ConfigureLogging(a.Get("--log-level"));
  if (a.positional().size() != 1) throw runtime::ConfigError(Usage("launch"));
  const auto bringup = runtime::LoadBringup(a.positional()[0]);
  LaunchOptions o;
  {
    // Each host checks its own processes' writers; only the whole file shows two processes
    // commanding one topic.
    runtime::ComponentRegistry registry;
    components::RegisterAll(registry);
    runtime::CheckCommandWriters(bringup, registry);
    // The simulator waits for the stack's executors and for parties outside the file (the
    // scenario script).
    const int extra = static_cast<int>(a.GetDouble("--extra-lockstep-parties", 0));
    if (extra < 0) throw runtime::ConfigError("--extra-lockstep-parties must be >= 0, got " + std::to_string(extra));
    o.variables["lockstep_parties"] = std::to_string(runtime::LockstepParties(bringup, registry) + extra);
  }
  o.bin_dir = BinDir();
  o.all_local = a.Has("--all-local");
  o.host = a.Get("--host", o.all_local ? "" : runtime::HostName());
  if (a.Has("--emit-systemd")) {
    if (!a.Has("--host")) throw runtime::ConfigError("--emit-systemd needs --host NAME");
    const int n = EmitSystemdUnits(bringup, o.host, a.Get("--emit-systemd"), o.bin_dir);
    std::printf("wrote %d unit(s) and delta.target to %s\n", n, a.Get("--emit-systemd").c_str());
    return 0;
  }
  if (a.Has("--duration")) o.duration_s = a.GetDouble("--duration", 0);
  // A host of the robot network (deployment.hosts with an interface) gets its own configuration,
  // unless the user passes one or asks for loopback.
  std::string dds_file = a.Has("--dds-config") ? a.Get("--dds-config") : bringup.dds_config;
  const auto self = bringup.hosts.find(o.host);
  const bool generated =
      dds_file.empty() && !o.all_local && self != bringup.hosts.end() && !self->second.interface.empty();
  if (generated) dds_file = WriteHostDdsConfig(bringup, o.host);
  // With DDS Security the launcher presents an identity of its own: the onboard processes may not
  // publish mode requests, its safe stop must.
  std::string launcher_file = dds_file;
  if (generated && !bringup.security.empty() && runtime::HostRole(bringup, o.host) == "onboard")
    launcher_file = WriteHostDdsConfig(bringup, o.host, "launcher");
  o.dds = DdsFromArgs(a, bringup.domain_id.value_or(-1), launcher_file, bringup.partition);
  // Children get the resolved domain and configuration explicitly, never Cyclone's defaults.
  o.pass_flags = {"--domain", std::to_string(o.dds.domain_id)};
  if (!dds_file.empty()) o.pass_flags.insert(o.pass_flags.end(), {"--dds-config", dds_file});
  o.dds_config_file = dds_file;
  if (!o.dds.partition.empty()) o.pass_flags.insert(o.pass_flags.end(), {"--partition", o.dds.partition});
  if (a.Has("--log-level")) o.pass_flags.insert(o.pass_flags.end(), {"--log-level", a.Get("--log-level")});
  return Launch(bringup, o);
}

}  // namespace delta::tools

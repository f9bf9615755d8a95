// delta_host: runs a set of registered components in one process.
//   delta_host --bringup FILE --process NAME [common flags]
//   delta_host --component TYPE[:NAME] [--component ...] [--params FILE] [-p comp.key:=v]
// Common flags: --domain N --dds-config FILE --partition P --log-level L --sim-time
#include <cstdio>
#include <iostream>

#include "cli_args.hpp"
#include "delta/components/register_all.hpp"
#include "delta/runtime/bringup.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/host.hpp"
#include "delta/runtime/logging.hpp"

using namespace delta;

int main(int argc, char** argv) {
  runtime::BlockStopSignals();
  try {
    std::vector<std::string> value_flags = tools::kDdsFlags;
    value_flags.insert(value_flags.end(), {"--bringup", "--process", "--component", "--params", "--param"});
    tools::Args args(argc, argv, 1, value_flags, {"--sim-time", "--list", "--help"});
    if (args.Has("--help")) {
      std::cout << "usage: delta_host --bringup FILE --process NAME | --component TYPE[:NAME]... "
                   "[--params FILE]... [-p comp.key:=value]... [--domain N] [--dds-config FILE] "
                   "[--partition P] [--sim-time] [--log-level L] | --list\n";
      return 0;
    }
    runtime::ConfigureLogging(args.Get("--log-level"));
    runtime::ComponentRegistry registry;
    components::RegisterAll(registry);
    if (args.Has("--list")) {
      for (const auto& [type, e] : registry.entries()) std::cout << type << "  " << e.description << "\n";
      return 0;
    }
    runtime::HostOptions opts;
    runtime::DdsConfig dds;
    if (args.Has("--bringup")) {
      const auto bringup = runtime::LoadBringup(args.Get("--bringup"));
      const auto& proc = bringup.Process(args.Get("--process"));
      opts = runtime::HostOptionsFor(bringup, proc);
      // Precedence: command line, then the bringup file, then environment and defaults.
      dds = tools::DdsFromArgs(args, bringup.domain_id.value_or(-1), bringup.dds_config, bringup.partition);
    } else {
      for (const auto& c : args.All("--component")) {
        const auto colon = c.find(':');
        opts.components.push_back({c.substr(0, colon), colon == std::string::npos ? c : c.substr(colon + 1)});
      }
      opts.process = args.Get("--process", opts.components.empty() ? "host" : opts.components.front().name);
      dds = tools::DdsFromArgs(args);
    }
    for (const auto& f : args.All("--params")) opts.param_files.push_back(f);
    for (const auto& o : args.All("--param")) opts.overrides.push_back(o);
    opts.sim_time = opts.sim_time || args.Has("--sim-time");
    runtime::Host host(opts, registry, dds);
    return runtime::RunHostUntilSignal(host);
  } catch (const runtime::ConfigError& e) {
    std::fprintf(stderr, "delta_host: configuration error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "delta_host: %s\n", e.what());
    return 1;
  }
}

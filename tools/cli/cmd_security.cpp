// delta security init DIR --bringup FILE [--days N] [--force]: the DDS Security files of a
// deployment (security_init.hpp); `deployment.security: DIR` in the bringup turns them on.
#include <cstdio>

#include "cli_args.hpp"
#include "commands.hpp"
#include "delta/runtime/bringup.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/security_config.hpp"
#include "security_documents.hpp"
#include "security_init.hpp"
#include "usage.hpp"

namespace delta::tools {

int CmdSecurity(int argc, char** argv) {
  Args a(argc, argv, 2, {"--bringup", "--days"}, {"--force"});
  if (a.positional().size() != 2 || a.positional()[0] != "init" || !a.Has("--bringup"))
    throw runtime::ConfigError(Usage("security"));
  const std::string dir = a.positional()[1];
  const auto bringup = runtime::LoadBringup(a.Get("--bringup"));
  security::InitOptions o;
  o.domain = bringup.domain_id;
  o.days = static_cast<int>(a.GetDouble("--days", 365));
  o.force = a.Has("--force");
  const auto files = security::InitSecurity(dir, o);
  std::printf("wrote %zu files to %s (domain %s, valid %d days):\n", files.size(), dir.c_str(),
              o.domain ? std::to_string(*o.domain).c_str() : "0-230", o.days);
  for (const auto& f : files) std::printf("  %s\n", f.c_str());
  for (const auto& [host, e] : bringup.hosts)
    std::printf("host '%s' presents the %s identity\n", host.c_str(), runtime::HostRole(bringup, host).c_str());
  std::printf(
      "Turn it on with `deployment: {security: %s}` in %s. Each host needs ca_cert.pem, its identity's cert and key, "
      "governance.p7s and permissions.p7s; keep ca_key.pem off the robot.\n",
      dir.c_str(), bringup.path.c_str());
  return 0;
}

}  // namespace delta::tools

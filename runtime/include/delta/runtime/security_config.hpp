#pragma once
// DDS Security in a deployment (deployment.security in the bringup: the directory `delta security
// init` writes): which identity a host's participants present, and the <Security> element of its
// Cyclone configuration. Identities: "onboard" (the robot's processes), "launcher" (the onboard
// launcher, whose safe stop sends the supervisor a land request), "operator" (the host PC's tools).
#include <array>
#include <string>
#include <string_view>

#include "delta/runtime/bringup.hpp"

namespace delta::runtime {

inline constexpr std::array<std::string_view, 3> kSecurityIdentities = {"onboard", "launcher", "operator"};

// deployment.hosts.NAME.role when given; otherwise "onboard" for a host that runs a process of
// the bringup and "operator" for one that does not.
std::string HostRole(const Bringup& b, const std::string& host);

// The files of `identity` in `dir` (absolute paths): CA, certificate, key, governance, permissions.
struct SecurityFiles {
  std::string ca_cert, cert, key, governance, permissions;
};
SecurityFiles IdentityFiles(const std::string& dir, const std::string& identity);

// <Security> for `identity`; ConfigError naming the missing file (and `delta security init`).
std::string CycloneSecurityXml(const std::string& dir, const std::string& identity);

}  // namespace delta::runtime

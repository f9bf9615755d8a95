#include "delta/runtime/security_config.hpp"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "delta/runtime/error.hpp"

namespace delta::runtime {

namespace fs = std::filesystem;

std::string HostRole(const Bringup& b, const std::string& host) {
  const auto h = b.hosts.find(host);
  if (h != b.hosts.end() && !h->second.role.empty()) return h->second.role;
  const bool runs =
      std::any_of(b.processes.begin(), b.processes.end(), [&](const ProcessConfig& p) { return p.host == host; });
  return runs ? "onboard" : "operator";
}

SecurityFiles IdentityFiles(const std::string& dir, const std::string& identity) {
  const fs::path d = fs::absolute(dir);
  return {(d / "ca_cert.pem").string(), (d / (identity + "_cert.pem")).string(), (d / (identity + "_key.pem")).string(),
          (d / "governance.p7s").string(), (d / "permissions.p7s").string()};
}

std::string CycloneSecurityXml(const std::string& dir, const std::string& identity) {
  if (std::find(kSecurityIdentities.begin(), kSecurityIdentities.end(), identity) == kSecurityIdentities.end())
    throw ConfigError("DDS Security: '" + identity + "' is not an identity (onboard, launcher, operator)");
  const SecurityFiles f = IdentityFiles(dir, identity);
  for (const auto* p : {&f.ca_cert, &f.cert, &f.key, &f.governance, &f.permissions}) {
    if (!fs::exists(*p)) {
      throw ConfigError("DDS Security: " + *p + " does not exist (make the directory with `delta security init " + dir +
                        " --bringup FILE`)");
    }
  }
  std::ostringstream x;
  x << "    <Security>\n"
    << "      <Authentication>\n"
    << "        <IdentityCA>file:" << f.ca_cert << "</IdentityCA>\n"
    << "        <IdentityCertificate>file:" << f.cert << "</IdentityCertificate>\n"
    << "        <PrivateKey>file:" << f.key << "</PrivateKey>\n"
    << "      </Authentication>\n"
    << "      <AccessControl>\n"
    << "        <PermissionsCA>file:" << f.ca_cert << "</PermissionsCA>\n"
    << "        <Governance>file:" << f.governance << "</Governance>\n"
    << "        <Permissions>file:" << f.permissions << "</Permissions>\n"
    << "      </AccessControl>\n"
    << "      <Cryptographic/>\n"
    << "    </Security>\n";
  return x.str();
}

}  // namespace delta::runtime

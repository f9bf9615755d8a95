#include "security_init.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "delta/runtime/error.hpp"
#include "delta/runtime/security_config.hpp"
#include "pki.hpp"
#include "security_documents.hpp"

namespace delta::security {

namespace {

namespace fs = std::filesystem;

std::string IsoUtc(std::chrono::system_clock::time_point t) {
  const std::time_t tt = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%S", &tm);
  return b;
}

void Write(const fs::path& p, const std::string& text, bool secret, std::vector<std::string>& written) {
  {
    std::ofstream f(p, std::ios::trunc);
    if (!(f << text)) throw runtime::ConfigError("cannot write " + p.string() + ": " + std::strerror(errno));
  }
  if (secret) fs::permissions(p, fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
  written.push_back(p.string());
}

}  // namespace

std::vector<std::string> InitSecurity(const std::string& dir, const InitOptions& o) {
  if (o.days < 1 || o.days > 3650) throw runtime::ConfigError("--days " + std::to_string(o.days) + ": 1 to 3650");
  const fs::path d(dir);
  if (fs::exists(d / "ca_cert.pem") && !o.force) {
    throw runtime::ConfigError(dir +
                               " already holds a CA (ca_cert.pem); --force replaces it, and every host then "
                               "needs the new files");
  }
  std::error_code ec;
  fs::create_directories(d, ec);
  if (ec) throw runtime::ConfigError("cannot create " + dir + ": " + ec.message());
  std::vector<std::string> written;
  const Credential ca = MakeCa(std::string(kOrganisation), "DELTA deployment CA", o.days);
  Write(d / "ca_cert.pem", CertPem(ca.cert), false, written);
  Write(d / "ca_key.pem", KeyPem(ca.key), true, written);
  long serial = 2;
  for (const auto identity : runtime::kSecurityIdentities) {
    const Credential id = MakeIdentity(ca, std::string(kOrganisation), CommonName(identity), o.days, serial++);
    Write(d / (std::string(identity) + "_cert.pem"), CertPem(id.cert), false, written);
    Write(d / (std::string(identity) + "_key.pem"), KeyPem(id.key), true, written);
  }
  // The grants' validity matches the certificates' (from an hour ago).
  const auto now = std::chrono::system_clock::now();
  const std::string governance = GovernanceXml(o.domain);
  const std::string permissions =
      PermissionsXml(o.domain, IsoUtc(now - std::chrono::hours(1)), IsoUtc(now + std::chrono::hours(24 * o.days)));
  Write(d / "governance.xml", governance, false, written);
  Write(d / "governance.p7s", SignSmime(ca, governance), false, written);
  Write(d / "permissions.xml", permissions, false, written);
  Write(d / "permissions.p7s", SignSmime(ca, permissions), false, written);
  return written;
}

}  // namespace delta::security

#pragma once
// `delta security init DIR --bringup FILE`: the CA, one identity per role, the governance and
// the permissions signed by the CA, written to DIR (keys readable by the owner only).
#include <optional>
#include <string>
#include <vector>

namespace delta::security {

struct InitOptions {
  std::optional<int> domain;  // the bringup's domain id; none: every domain id
  int days = 365;             // validity of the certificates and the grants
  bool force = false;         // replace an existing CA
};

// The files written, in order. Throws runtime::ConfigError (an existing CA without `force`, an
// unwritable directory, days out of range) naming the problem.
std::vector<std::string> InitSecurity(const std::string& dir, const InitOptions& o);

}  // namespace delta::security

#pragma once
// Minimal command-line parsing shared by delta_host and the delta CLI: flags with values,
// repeated flags, positionals. Unknown flags are errors that name the flag.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dds_flags.hpp"
#include "delta/runtime/dds_config.hpp"

namespace delta::tools {

class Args {
 public:
  // `value_flags` take a value ("--domain 3" or "--domain=3"); `bool_flags` do not.
  Args(int argc, char** argv, int first, const std::vector<std::string>& value_flags,
       const std::vector<std::string>& bool_flags);
  bool Has(const std::string& flag) const;
  std::string Get(const std::string& flag, const std::string& def = "") const;
  std::vector<std::string> All(const std::string& flag) const;
  double GetDouble(const std::string& flag, double def) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positional_;
};

// Flags every DDS-using command accepts.
inline const std::vector<std::string> kDdsFlags = {"--domain", "--dds-config", "--partition", "--log-level"};

// DdsFlags from the parsed flags, resolved by the one rule of dds_flags.hpp.
runtime::DdsConfig DdsFromArgs(const Args& a, int fallback_domain = -1, const std::string& fallback_config = "",
                               const std::string& fallback_partition = "");

}  // namespace delta::tools

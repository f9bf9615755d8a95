#include "cli_args.hpp"

#include <algorithm>
#include <cstdlib>

#include "delta/runtime/error.hpp"

namespace delta::tools {

Args::Args(int argc, char** argv, int first, const std::vector<std::string>& value_flags,
           const std::vector<std::string>& bool_flags) {
  auto is = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "-p") a = "--param";   // ROS-style "-p comp.key:=value"
    if (a == "-o") a = "--output";  // as ros2 bag record -o
    if (a.rfind("--", 0) != 0) {
      positional_.push_back(a);
      continue;
    }
    std::string value;
    const auto eq = a.find('=');
    bool inline_value = eq != std::string::npos;
    if (inline_value) {
      value = a.substr(eq + 1);
      a = a.substr(0, eq);
    }
    if (is(bool_flags, a)) {
      if (inline_value) throw runtime::ConfigError("flag " + a + " takes no value");
      values_[a].push_back("true");
    } else if (is(value_flags, a)) {
      if (!inline_value) {
        if (i + 1 >= argc) throw runtime::ConfigError("flag " + a + " needs a value");
        value = argv[++i];
      }
      values_[a].push_back(value);
    } else {
      throw runtime::ConfigError("unknown flag " + a);
    }
  }
}

bool Args::Has(const std::string& f) const { return values_.count(f) > 0; }

std::string Args::Get(const std::string& f, const std::string& def) const {
  auto it = values_.find(f);
  return it == values_.end() ? def : it->second.back();
}

std::vector<std::string> Args::All(const std::string& f) const {
  auto it = values_.find(f);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

double Args::GetDouble(const std::string& f, double def) const {
  if (!Has(f)) return def;
  const std::string v = Get(f);
  char* end = nullptr;
  double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0') throw runtime::ConfigError("flag " + f + ": '" + v + "' is not a number");
  return d;
}

runtime::DdsConfig DdsFromArgs(const Args& a, int fallback_domain, const std::string& fallback_config,
                               const std::string& fallback_partition) {
  DdsFlags f;
  if (a.Has("--domain")) {
    const std::string v = a.Get("--domain");
    char* end = nullptr;
    long d = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end != '\0' || d < 0) throw runtime::ConfigError("--domain: '" + v + "' is not a domain id");
    f.domain = static_cast<int>(d);
  }
  f.config = a.Get("--dds-config");
  f.partition = a.Get("--partition");
  return ResolveDds(f, fallback_domain, fallback_config, fallback_partition);
}

}  // namespace delta::tools

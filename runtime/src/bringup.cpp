#include "delta/runtime/bringup.hpp"

#include <algorithm>
#include <filesystem>
#include <set>

#include <yaml-cpp/yaml.h>

#include "delta/core/yaml_file.hpp"
#include "delta/runtime/error.hpp"

namespace delta::runtime {

namespace fs = std::filesystem;

namespace {

struct Ctx {
  std::string file;
  std::string At(const YAML::Node& n, const std::string& key) const {
    return file + ":" + std::to_string(n.Mark().line + 1) + ": " + key;
  }
};

void CheckKeys(const Ctx& c, const YAML::Node& n, const std::string& where, const std::set<std::string>& allowed) {
  if (!n.IsMap()) throw ConfigError(c.At(n, where) + " must be a map");
  for (auto it = n.begin(); it != n.end(); ++it) {
    const auto k = it->first.as<std::string>();
    if (!allowed.count(k)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw ConfigError(c.At(it->first, where + "." + k) + ": unknown key (allowed: " + list + ")");
    }
  }
}

template <class T>
T Get(const Ctx& c, const YAML::Node& n, const std::string& where, const T& def) {
  if (!n) return def;
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError(c.At(n, where) + ": wrong type");
  }
}

std::vector<std::string> Strings(const Ctx& c, const YAML::Node& n, const std::string& where) {
  if (!n) return {};
  if (!n.IsSequence()) throw ConfigError(c.At(n, where) + " must be a list");
  std::vector<std::string> out;
  for (const auto& e : n) out.push_back(Get<std::string>(c, e, where, ""));
  return out;
}

std::string Resolve(const std::string& base_dir, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(base_dir) / p).lexically_normal().string();
}

ExecutorConfig ParseExecutor(const Ctx& c, const std::string& name, const YAML::Node& n, const std::string& where) {
  CheckKeys(c, n, where,
            {"period_ms", "rate_hz", "watchdog_ms", "trigger", "every", "mode", "members", "rt_priority", "cpus"});
  ExecutorConfig e;
  e.name = name;
  if (n["period_ms"] && n["rate_hz"]) throw ConfigError(c.At(n, where) + ": give period_ms or rate_hz, not both");
  auto positive = [&](const char* key) {
    const double v = Get<double>(c, n[key], where + "." + key, 0);
    if (v <= 0) throw ConfigError(c.At(n[key], where + "." + key) + ": must be > 0");
    return v;
  };
  if (n["period_ms"]) e.period = FromSeconds(positive("period_ms") * 1e-3);
  if (n["rate_hz"]) e.period = FromSeconds(1.0 / positive("rate_hz"));
  if (n["watchdog_ms"]) e.watchdog = FromSeconds(positive("watchdog_ms") * 1e-3);
  if (n["trigger"]) e.trigger = Get<std::string>(c, n["trigger"], where + ".trigger", "");
  if (e.period && (e.trigger || e.watchdog)) {
    throw ConfigError(c.At(n, where) +
                      ": period_ms/rate_hz make a periodic executor; with a trigger the period is a watchdog "
                      "(watchdog_ms)");
  }
  if (n["every"]) {
    const auto every = Get<int64_t>(c, n["every"], where + ".every", 1);
    if (every < 1 || every > 1000)
      throw ConfigError(c.At(n["every"], where + ".every") + ": must be in 1..1000, got " + std::to_string(every));
    e.trigger_every = static_cast<uint32_t>(every);
  }
  e.mode = Get<std::string>(c, n["mode"], where + ".mode", "chain");
  if (e.mode != "chain" && e.mode != "let")
    throw ConfigError(c.At(n["mode"], where + ".mode") + ": must be chain or let, got '" + e.mode + "'");
  if (n["rt_priority"]) {
    const auto prio = Get<int64_t>(c, n["rt_priority"], where + ".rt_priority", 0);
    if (prio < kMinRtPriority || prio > kMaxRtPriority) {
      throw ConfigError(c.At(n["rt_priority"], where + ".rt_priority") + ": must be in " +
                        std::to_string(kMinRtPriority) + ".." + std::to_string(kMaxRtPriority) + " (SCHED_FIFO), got " +
                        std::to_string(prio));
    }
    e.thread.rt_priority = static_cast<int>(prio);
  }
  if (auto cpus = n["cpus"]) {
    if (!cpus.IsSequence() || cpus.size() == 0)
      throw ConfigError(c.At(cpus, where + ".cpus") + ": must be a non-empty list of CPU numbers");
    for (const auto& cpu : cpus) {
      const auto k = Get<int64_t>(c, cpu, where + ".cpus", -1);
      if (k < 0 || k > kMaxCpuIndex) {
        throw ConfigError(c.At(cpu, where + ".cpus") + ": CPU numbers are 0.." + std::to_string(kMaxCpuIndex) +
                          ", got " + std::to_string(k));
      }
      e.thread.cpus.push_back(static_cast<int>(k));
    }
  }
  e.members = Strings(c, n["members"], where + ".members");
  if (e.members.empty())
    throw ConfigError(c.At(n, where) + ": members must list at least one component or component.step");
  return e;
}

ProcessConfig ParseProcess(const Ctx& c, const std::string& base, const std::string& name, const YAML::Node& n) {
  const std::string where = "processes." + name;
  CheckKeys(c, n, where,
            {"host", "required", "restart", "stop", "depends_on", "params", "overrides", "components", "executors",
             "command", "ready_timeout_s", "hosted_by"});
  ProcessConfig p;
  p.name = name;
  p.host = Get<std::string>(c, n["host"], where + ".host", "onboard");
  p.required = Get<bool>(c, n["required"], where + ".required", false);
  if (auto r = n["restart"]) {
    CheckKeys(c, r, where + ".restart", {"policy", "delay_s", "max_restarts", "window_s"});
    p.restart.policy = Get<std::string>(c, r["policy"], where + ".restart.policy", "no");
    if (p.restart.policy != "no" && p.restart.policy != "on-failure" && p.restart.policy != "always") {
      throw ConfigError(c.At(r["policy"], where + ".restart.policy") + ": must be no, on-failure or always, got '" +
                        p.restart.policy + "'");
    }
    p.restart.delay_s = Get<double>(c, r["delay_s"], where + ".restart.delay_s", 1.0);
    p.restart.max_restarts = Get<int>(c, r["max_restarts"], where + ".restart.max_restarts", 3);
    p.restart.window_s = Get<double>(c, r["window_s"], where + ".restart.window_s", 60.0);
    if (p.restart.delay_s < 0 || p.restart.max_restarts < 0 || p.restart.window_s <= 0) {
      throw ConfigError(c.At(r, where + ".restart") + ": delay_s >= 0, max_restarts >= 0 and window_s > 0 required");
    }
  }
  if (auto s = n["stop"]) {
    CheckKeys(c, s, where + ".stop", {"sigterm_timeout_s"});
    p.sigterm_timeout_s = Get<double>(c, s["sigterm_timeout_s"], where + ".stop.sigterm_timeout_s", 3.0);
  }
  p.ready_timeout_s = Get<double>(c, n["ready_timeout_s"], where + ".ready_timeout_s", 10.0);
  p.depends_on = Strings(c, n["depends_on"], where + ".depends_on");
  for (auto& f : Strings(c, n["params"], where + ".params")) p.params.push_back(Resolve(base, f));
  p.overrides = Strings(c, n["overrides"], where + ".overrides");
  p.command = Strings(c, n["command"], where + ".command");
  p.hosted_by = Get<std::string>(c, n["hosted_by"], where + ".hosted_by", "");
  if (auto comps = n["components"]) {
    if (!comps.IsSequence()) throw ConfigError(c.At(comps, where + ".components") + " must be a list of {type, name}");
    std::set<std::string> names;
    for (const auto& e : comps) {
      ComponentInstance ci;
      if (e.IsScalar()) {
        ci.type = ci.name = e.as<std::string>();
      } else {
        CheckKeys(c, e, where + ".components[]", {"type", "name"});
        ci.type = Get<std::string>(c, e["type"], where + ".components[].type", "");
        ci.name = Get<std::string>(c, e["name"], where + ".components[].name", ci.type);
      }
      if (ci.type.empty()) throw ConfigError(c.At(e, where + ".components[]") + ": type missing");
      if (!names.insert(ci.name).second)
        throw ConfigError(c.At(e, where + ".components[]") + ": component name '" + ci.name + "' used twice");
      p.components.push_back(ci);
    }
  }
  if (auto ex = n["executors"]) {
    if (!ex.IsMap()) throw ConfigError(c.At(ex, where + ".executors") + " must be a map");
    for (auto it = ex.begin(); it != ex.end(); ++it) {
      const auto en = it->first.as<std::string>();
      p.executors.push_back(ParseExecutor(c, en, it->second, where + ".executors." + en));
    }
  }
  if (p.command.empty() == p.components.empty()) {
    throw ConfigError(c.At(n, where) + ": give either components or command");
  }
  if (!p.hosted_by.empty() && p.components.empty())
    throw ConfigError(c.At(n, where) + ": hosted_by is for a process of components");
  return p;
}

}  // namespace

std::string ExpandCommandArg(std::string arg, const std::string& bin_dir, const std::string& bringup_path,
                             const std::map<std::string, std::string>& variables) {
  std::map<std::string, std::string> all = variables;
  all["bin"] = bin_dir;
  all["bringup"] = bringup_path;
  std::string out;
  for (size_t from = 0;;) {
    const size_t open = arg.find("${", from);
    if (open == std::string::npos) return out + arg.substr(from);
    const size_t close = arg.find('}', open);
    const std::string name = arg.substr(open + 2, close == std::string::npos ? std::string::npos : close - open - 2);
    const auto it = all.find(name);
    if (close == std::string::npos || it == all.end()) {
      std::string known;
      for (const auto& [k, v] : all) known += (known.empty() ? "" : ", ") + k;
      throw ConfigError(bringup_path + ": command argument '" + arg + "': unknown variable '${" + name +
                        "}' (known here: " + known + ")");
    }
    out += arg.substr(from, open - from) + it->second;
    from = close + 1;
  }
}

namespace {

// `over` on top of `base`: maps merge key by key, anything else replaces, null removes the key.
YAML::Node Merge(const YAML::Node& base, const YAML::Node& over) {
  if (!base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (auto it = over.begin(); it != over.end(); ++it) {
    const auto key = it->first.as<std::string>();
    if (it->second.IsNull())
      out.remove(key);
    else
      out[key] = out[key] ? Merge(out[key], it->second) : YAML::Clone(it->second);
  }
  return out;
}

YAML::Node LoadWithIncludes(const std::string& path, int depth) {
  YAML::Node root = core::LoadYamlFile(path, "bringup file");
  const YAML::Node include = root.IsMap() ? root["include"] : YAML::Node();
  if (!include) return root;
  if (!include.IsScalar())
    throw ConfigError(path + ":" + std::to_string(include.Mark().line + 1) + ": include: must be a file name");
  if (depth >= 8) throw ConfigError(path + ": include: more than 8 levels (a cycle?)");
  const std::string base = Resolve(fs::path(path).parent_path().string(), include.as<std::string>());
  if (fs::path(base).parent_path() != fs::path(path).parent_path()) {
    // Relative paths inside resolve against the including file: a base elsewhere would change them.
    throw ConfigError(path + ": include: '" + include.as<std::string>() + "' must be in the same folder");
  }
  root.remove("include");
  return Merge(LoadWithIncludes(base, depth + 1), root);
}

}  // namespace

YAML::Node LoadBringupYaml(const std::string& path) { return LoadWithIncludes(path, 0); }

const ProcessConfig& Bringup::Process(const std::string& name) const {
  for (const auto& p : processes) {
    if (p.name == name) return p;
  }
  throw ConfigError(path + ": no process named '" + name + "'");
}

Bringup LoadBringup(const std::string& path) {
  const YAML::Node root = LoadBringupYaml(path);
  Ctx c{path};
  CheckKeys(c, root, "(top level)", {"deployment", "processes"});
  const std::string base = fs::path(path).parent_path().string();
  Bringup b;
  b.path = path;
  if (auto d = root["deployment"]) {
    CheckKeys(c, d, "deployment", {"domain_id", "partition", "dds_config", "sim_time", "hosts", "security"});
    if (d["domain_id"]) b.domain_id = Get<int>(c, d["domain_id"], "deployment.domain_id", 0);
    b.partition = Get<std::string>(c, d["partition"], "deployment.partition", "");
    b.dds_config = Resolve(base, Get<std::string>(c, d["dds_config"], "deployment.dds_config", ""));
    b.sim_time = Get<bool>(c, d["sim_time"], "deployment.sim_time", false);
    b.security = Resolve(base, Get<std::string>(c, d["security"], "deployment.security", ""));
    if (auto h = d["hosts"]) {
      for (auto it = h.begin(); it != h.end(); ++it) {
        const auto hn = it->first.as<std::string>();
        CheckKeys(c, it->second, "deployment.hosts." + hn, {"address", "interface", "role"});
        const std::string where = "deployment.hosts." + hn;
        HostEntry& e = b.hosts[hn];
        e.address = Get<std::string>(c, it->second["address"], where + ".address", "");
        e.interface = Get<std::string>(c, it->second["interface"], where + ".interface", "");
        if (e.address.empty()) throw ConfigError(path + ": " + where + ".address: required");
        e.role = Get<std::string>(c, it->second["role"], where + ".role", "");
        if (!e.role.empty() && e.role != "onboard" && e.role != "operator")
          throw ConfigError(path + ": " + where + ".role: '" + e.role + "' is neither onboard nor operator");
      }
    }
  }
  auto procs = root["processes"];
  if (!procs || !procs.IsMap() || procs.size() == 0) throw ConfigError(path + ": 'processes' must be a non-empty map");
  for (auto it = procs.begin(); it != procs.end(); ++it) {
    b.processes.push_back(ParseProcess(c, base, it->first.as<std::string>(), it->second));
  }
  std::set<std::string> names;
  for (const auto& p : b.processes) names.insert(p.name);
  for (const auto& p : b.processes) {
    if (!b.hosts.empty() && !b.hosts.count(p.host)) {
      throw ConfigError(path + ": processes." + p.name + ".host: '" + p.host + "' is not in deployment.hosts");
    }
    for (const auto& d : p.depends_on) {
      if (!names.count(d))
        throw ConfigError(path + ": processes." + p.name + ".depends_on: no process named '" + d + "'");
      if (d == p.name)
        throw ConfigError(path + ": processes." + p.name + ".depends_on: a process cannot depend on itself");
    }
    if (!p.hosted_by.empty()) {
      const auto host = std::find_if(b.processes.begin(), b.processes.end(),
                                     [&](const ProcessConfig& q) { return q.name == p.hosted_by; });
      if (host == b.processes.end() || host->command.empty()) {
        throw ConfigError(path + ": processes." + p.name + ".hosted_by: '" + p.hosted_by +
                          "' is not a command process of this file");
      }
    }
  }
  return b;
}

}  // namespace delta::runtime

#include "scenario/campaign.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include <fcntl.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "child.hpp"
#include "delta/model/robot_description.hpp"
#include "delta/runtime/error.hpp"
#include "tool_paths.hpp"

namespace delta::tools {

namespace {

struct SeedOutcome {
  unsigned seed = 0;
  int exit_code = -1;
  bool ok = false;
  std::string reason;                     // why not ok
  std::map<std::string, double> numbers;  // numeric metrics (vectors as key[i])
};

// The envelope every mission must stay in (the issue's pass criteria), besides completing.
struct EnvelopeCriteria {
  double max_takeoff_overshoot_m = 0.05;
  double max_downward_thrust_N = 0.5;
  double max_vectoring_step_rad = 0.0;  // gimbal rate limit x the allocator's 10 ms period
};

unsigned ParseSeed(const std::string& s, const std::string& flag, const std::string& text) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 9) {
    throw runtime::ConfigError(flag + " '" + text + "': '" + s + "' is not a seed (a non-negative integer)");
  }
  return static_cast<unsigned>(std::stoul(s));
}

std::string ReasonClass(const std::string& reason) {
  // Numbers differ from seed to seed; the kind of failure does not.
  static const std::regex number("[-+]?[0-9]+(\\.[0-9]+)?([eE][-+]?[0-9]+)?");
  return std::regex_replace(reason, number, "#");
}

SeedOutcome ReadOutcome(unsigned seed, int code, const std::string& dir, const EnvelopeCriteria& c) {
  SeedOutcome o;
  o.seed = seed;
  o.exit_code = code;
  const std::string path = dir + "/metrics.json";
  nlohmann::json m;
  try {
    std::ifstream f(path);
    if (!f) throw std::runtime_error("cannot read it");
    m = nlohmann::json::parse(f);
  } catch (const std::exception& e) {
    o.reason = "no metrics (" + path + ": " + e.what() + "), exit code " + std::to_string(code);
    return o;
  }
  for (const auto& [key, v] : m.items()) {
    if (v.is_number()) o.numbers[key] = v.get<double>();
    if (v.is_array() && v.size() == 3) {
      for (size_t i = 0; i < 3; ++i) {
        if (v[i].is_number()) o.numbers[key + "[" + std::to_string(i) + "]"] = v[i].get<double>();
      }
    }
  }
  const bool completed = m.value("completed", false);
  char b[160];
  auto over = [&](const char* key, double limit) {
    const auto it = o.numbers.find(key);
    if (it == o.numbers.end() || !(it->second > limit)) return false;
    std::snprintf(b, sizeof b, "%s %.4g above its limit %.4g", key, it->second, limit);
    return true;
  };
  if (!completed)
    o.reason = m.contains("failure") ? m["failure"].get<std::string>() : "not completed (no failure given)";
  else if (code != 0)
    o.reason = "completed but exit code " + std::to_string(code);
  else if (over("takeoff_overshoot_m", c.max_takeoff_overshoot_m) ||
           over("max_downward_thrust_N", c.max_downward_thrust_N) ||
           over("max_vectoring_step_rad", c.max_vectoring_step_rad))
    o.reason = b;
  o.ok = o.reason.empty();
  return o;
}

double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const size_t k = static_cast<size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
  return v[std::min(k, v.size() - 1)];
}

std::string Seeds(const std::vector<unsigned>& s) {
  std::string out;
  for (unsigned x : s) {
    if (!out.empty()) out += ' ';
    out += std::to_string(x);
  }
  return out;
}

void WriteSummary(const CampaignOptions& opt, const std::vector<SeedOutcome>& outcomes, const EnvelopeCriteria& c) {
  std::map<std::string, std::vector<unsigned>> failures;
  std::map<std::string, std::string> example;
  std::map<std::string, std::vector<double>> values;
  size_t ok = 0;
  for (const auto& o : outcomes) {
    if (o.ok)
      ++ok;
    else {
      const std::string k = ReasonClass(o.reason);
      failures[k].push_back(o.seed);
      example.emplace(k, o.reason);
    }
    for (const auto& [k, v] : o.numbers) {
      if (std::isfinite(v)) values[k].push_back(v);
    }
  }
  const double rate = outcomes.empty() ? 0.0 : static_cast<double>(ok) / static_cast<double>(outcomes.size());
  nlohmann::ordered_json j;
  j["scenario"] = opt.scenario;
  j["flags"] = opt.run_flags;
  j["seeds"] = outcomes.size();
  j["succeeded"] = ok;
  j["success_rate"] = rate;
  j["criteria"] = {{"max_takeoff_overshoot_m", c.max_takeoff_overshoot_m},
                   {"max_downward_thrust_N", c.max_downward_thrust_N},
                   {"max_vectoring_step_rad", c.max_vectoring_step_rad}};
  j["failures"] = nlohmann::ordered_json::array();
  for (const auto& [k, seeds] : failures)
    j["failures"].push_back({{"reason", k}, {"example", example[k]}, {"seeds", seeds}});
  j["metrics"] = nlohmann::ordered_json::object();
  for (const auto& [k, v] : values) {
    j["metrics"][k] = {{"p50", Quantile(v, 0.5)},
                       {"p95", Quantile(v, 0.95)},
                       {"max", *std::max_element(v.begin(), v.end())},
                       {"n", v.size()}};
  }
  std::ofstream(opt.out + "/summary.json") << j.dump(2) << "\n";
  std::ofstream md(opt.out + "/summary.md");
  char b[256];
  std::snprintf(b, sizeof b, "# Campaign: %s over %zu seeds\n\nsucceeded %zu of %zu (%.1f %%)", opt.scenario.c_str(),
                outcomes.size(), ok, outcomes.size(), 100.0 * rate);
  md << b << "; flags:";
  for (const auto& f : opt.run_flags) md << " " << f;
  md << "\n\nA seed succeeds when the mission completed and stayed in the envelope (take-off overshoot <= "
     << c.max_takeoff_overshoot_m << " m, downward rotor thrust <= " << c.max_downward_thrust_N
     << " N, vectoring step <= " << c.max_vectoring_step_rad << " rad). Rerun one: `delta scenario run "
     << opt.scenario;
  for (const auto& f : opt.run_flags) md << " " << f;
  md << " --seed N`; its output is in seed-N/.\n\n";
  if (!failures.empty()) {
    md << "## Failures\n\n| reason | seeds | example |\n|---|---|---|\n";
    for (const auto& [k, seeds] : failures) md << "| " << k << " | " << Seeds(seeds) << " | " << example[k] << " |\n";
    md << "\n";
  }
  md << "## Metrics\n\n| metric | p50 | p95 | max | n |\n|---|---|---|---|---|\n";
  for (const auto& [k, v] : values) {
    std::snprintf(b, sizeof b, "| %s | %.4g | %.4g | %.4g | %zu |\n", k.c_str(), Quantile(v, 0.5), Quantile(v, 0.95),
                  *std::max_element(v.begin(), v.end()), v.size());
    md << b;
  }
}

}  // namespace

std::vector<unsigned> ParseSeedList(const std::string& text, const std::string& flag) {
  if (text.empty()) throw runtime::ConfigError(flag + " is empty: give a range A-B, a list A,B,C or one seed");
  std::vector<unsigned> seeds;
  if (const size_t dash = text.find('-'); dash != std::string::npos) {
    const unsigned a = ParseSeed(text.substr(0, dash), flag, text), b = ParseSeed(text.substr(dash + 1), flag, text);
    if (b < a)
      throw runtime::ConfigError(flag + " '" + text + "': the range is empty (" + std::to_string(b) + " < " +
                                 std::to_string(a) + ")");
    if (b - a >= 100000) throw runtime::ConfigError(flag + " '" + text + "': more than 100000 seeds");
    for (unsigned s = a; s <= b; ++s) seeds.push_back(s);
    return seeds;
  }
  std::set<unsigned> seen;
  size_t start = 0;
  for (;;) {
    const size_t comma = text.find(',', start);
    const unsigned s =
        ParseSeed(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start), flag, text);
    if (!seen.insert(s).second)
      throw runtime::ConfigError(flag + " '" + text + "': seed " + std::to_string(s) + " is listed twice");
    seeds.push_back(s);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return seeds;
}

int RunCampaign(const CampaignOptions& opt) {
  if (opt.jobs < 1 || opt.jobs > 16)
    throw runtime::ConfigError("--jobs must be within 1..16, got " + std::to_string(opt.jobs));
  std::filesystem::create_directories(opt.out);
  const auto desc = model::LoadRobotDescription(SourceDir() + "/config/robot_delta.yaml");
  EnvelopeCriteria criteria;
  criteria.max_vectoring_step_rad = desc.vectoring.rate_limit_radps * 0.010 + 1e-9;
  struct Running {
    unsigned seed;
    int slot;
    std::string dir;
  };
  std::map<pid_t, Running> running;
  std::vector<SeedOutcome> outcomes;
  std::vector<bool> slot_busy(static_cast<size_t>(opt.jobs), false);
  size_t next = 0;
  auto finish_one = [&] {
    int st = 0;
    const pid_t pid = waitpid(-1, &st, 0);
    const auto it = running.find(pid);
    if (it == running.end()) return;
    const int code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    SeedOutcome o = ReadOutcome(it->second.seed, code, it->second.dir, criteria);
    std::printf("seed %u: %s%s\n", o.seed, o.ok ? "ok" : "FAILED: ", o.reason.c_str());
    std::fflush(stdout);
    outcomes.push_back(std::move(o));
    slot_busy[static_cast<size_t>(it->second.slot)] = false;
    running.erase(it);
  };
  while (next < opt.seeds.size() || !running.empty()) {
    if (next < opt.seeds.size() && static_cast<int>(running.size()) < opt.jobs) {
      const unsigned seed = opt.seeds[next++];
      const int slot = static_cast<int>(std::find(slot_busy.begin(), slot_busy.end(), false) - slot_busy.begin());
      slot_busy[static_cast<size_t>(slot)] = true;
      const std::string dir = opt.out + "/seed-" + std::to_string(seed);
      std::filesystem::create_directories(dir);
      std::vector<std::string> argv = {
          BinDir() + "/delta",  "scenario", "run", opt.scenario, "--seed",
          std::to_string(seed), "--out",    dir,   "--domain",   std::to_string(opt.first_domain + slot)};
      if (!opt.partition.empty()) argv.insert(argv.end(), {"--partition", opt.partition});
      argv.insert(argv.end(), opt.run_flags.begin(), opt.run_flags.end());
      const int fd = open((dir + "/run.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (fd < 0) throw runtime::ConfigError("cannot write " + dir + "/run.log");
      const pid_t pid = SpawnProcess(argv, {}, fd);
      close(fd);
      running[pid] = {seed, slot, dir};
      continue;
    }
    finish_one();
  }
  std::sort(outcomes.begin(), outcomes.end(),
            [](const SeedOutcome& a, const SeedOutcome& b) { return a.seed < b.seed; });
  WriteSummary(opt, outcomes, criteria);
  return static_cast<int>(std::count_if(outcomes.begin(), outcomes.end(), [](const SeedOutcome& o) { return !o.ok; }));
}

}  // namespace delta::tools

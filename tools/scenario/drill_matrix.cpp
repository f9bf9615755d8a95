// delta scenario drills: the whole fault-drill matrix (drill_table.hpp), one `scenario run drill`
// per cell, one after the other (each is a real-time run that must have the machine to itself),
// cell k on seed first_seed + k. Writes DIR/summary.md, the README's table with the measured
// figures, and DIR/<cell>/ per run; exits 1 when any cell did not end as the table says.
#include "scenario/drill_matrix.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fcntl.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "child.hpp"
#include "scenario/drill_table.hpp"
#include "tool_paths.hpp"

namespace delta::tools {

namespace {

namespace fs = std::filesystem;

// The run's metrics; an empty object when the run left none (it failed before writing them).
nlohmann::json ReadMetrics(const std::string& path) {
  std::ifstream f(path);
  const auto j = nlohmann::json::parse(f, nullptr, /*allow_exceptions=*/false);
  return j.is_object() ? j : nlohmann::json::object();
}

std::string Field(const nlohmann::json& m, const std::string& key) {
  const auto it = m.find(key);
  if (it == m.end() || it->is_null()) return "";
  return it->is_string() ? it->get<std::string>() : it->dump();
}

std::string Seconds(const nlohmann::json& m, const std::string& key) {
  const auto it = m.find(key);
  if (it == m.end() || !it->is_number()) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", it->get<double>());
  return b;
}

}  // namespace

int RunDrillMatrix(const DrillMatrixOptions& o) {
  fs::create_directories(o.out);
  std::ostringstream md;
  md << "| process | fault | phase | expected | outcome | reaction s | board disarmed after s | thrust after touchdown "
        "s | restarts | agree | seed |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n";
  int failed = 0, k = 0;
  std::vector<std::string> failures;
  for (const DrillCell& cell : AllDrillCells()) {
    const unsigned seed = o.first_seed + static_cast<unsigned>(k++);
    std::string dir_name = DrillName(cell);
    std::replace(dir_name.begin(), dir_name.end(), ':', '_');
    const std::string dir = o.out + "/" + dir_name;
    fs::create_directories(dir);
    std::vector<std::string> argv = {BinDir() + "/delta",
                                     "scenario",
                                     "run",
                                     "drill",
                                     "--drill",
                                     DrillName(cell),
                                     "--seed",
                                     std::to_string(seed),
                                     "--out",
                                     dir,
                                     "--domain",
                                     std::to_string(o.domain)};
    if (!o.partition.empty()) argv.insert(argv.end(), {"--partition", o.partition});
    const int fd = open((dir + "/run.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error("scenario drills: cannot write " + dir + "/run.log");
    const pid_t pid = SpawnProcess(argv, {}, fd);
    close(fd);
    int st = 0;
    waitpid(pid, &st, 0);
    const bool ok = WIFEXITED(st) && WEXITSTATUS(st) == 0;
    const nlohmann::json json = ReadMetrics(dir + "/metrics.json");
    const auto expect = ExpectedOutcome(cell);
    md << "| " << DrillProcessName(cell.process) << " | " << DrillFaultName(cell.fault) << " | "
       << DrillPhaseName(cell.phase) << " | " << OutcomeName(expect.outcome) << " | " << (ok ? "" : "**FAILED** ")
       << Field(json, "outcome") << " | " << Seconds(json, "reaction_s") << " | "
       << Seconds(json, "board_disarmed_after_s") << " | " << Seconds(json, "thrust_above_idle_after_touchdown_s")
       << " | " << Field(json, "bridge_restarts") << " | "
       << (Field(json, "host_and_board_agree") == "true" ? "yes" : "no") << " | " << seed << " |\n";
    std::printf("%-28s %s (%s)\n", DrillName(cell).c_str(), ok ? "ok" : "FAILED", Field(json, "outcome").c_str());
    std::fflush(stdout);
    if (!ok) {
      ++failed;
      failures.push_back(DrillName(cell) + " (seed " + std::to_string(seed) + "): " + Field(json, "failure"));
    }
  }
  md << "\n" << (k - failed) << " of " << k << " cells as expected.\n";
  for (const auto& f : failures) md << "- " << f << "\n";
  std::ofstream(o.out + "/summary.md") << md.str();
  std::printf("%d of %d cells as expected; wrote %s/summary.md\n", k - failed, k, o.out.c_str());
  return failed;
}

}  // namespace delta::tools

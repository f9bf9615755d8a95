// delta bench fuzz: the libFuzzer target of the Spinal frame decoder and deserializers
// (tests/fuzz/spinal_fuzz.cpp, ASan + UBSan) over the checked-in corpus for --runs executions.
// --fast fuzzes with the target built without sanitizers (spinal_fuzz_fast: 8.4k executions/s
// here against 1.0k with ASan + UBSan on a grown corpus) and then replays every unit of the
// resulting corpus once through the sanitizer build, so that a memory error or UB on any input
// the fast run found is still reported. New coverage goes to results/fuzz/corpus (not the source
// tree); a crash, timeout or slow input goes to results/fuzz/ and is listed: add it to
// tests/data/spinal_corpus with the fix.
#include "bench_fuzz.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "child.hpp"
#include "commands.hpp"
#include "delta/runtime/error.hpp"

namespace delta::tools {

namespace fs = std::filesystem;

namespace {

// Runs one libFuzzer process with its output in `log`; returns its wait status and the log.
std::pair<int, std::string> RunFuzzer(const std::vector<std::string>& argv, const std::string& log) {
  const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("bench fuzz: cannot write " + log);
  const pid_t pid = SpawnProcess(argv, {}, fd);
  close(fd);
  int status = 0;
  waitpid(pid, &status, 0);
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  return {status, ss.str()};
}

}  // namespace

int BenchFuzz(const Args& a) {
  const double runs = a.GetDouble("--runs", 1'000'000);
  const double seed = a.GetDouble("--seed", 1);
  if (runs < 1 || runs != static_cast<long long>(runs))
    throw runtime::ConfigError("bench fuzz: --runs must be a positive integer");
  const std::string fuzzer = BinDir() + "/spinal_fuzz";
  if (!fs::exists(fuzzer))
    throw runtime::ConfigError("bench fuzz: " + fuzzer + " not built (it needs clang++; ./delta setup installs it)");
  const std::string corpus = a.Get("--corpus", SourceDir() + "/tests/data/spinal_corpus");
  if (!fs::is_directory(corpus)) throw runtime::ConfigError("bench fuzz: corpus '" + corpus + "' is not a directory");
  const fs::path out = a.Get("--out", "results/fuzz");
  fs::create_directories(out / "corpus");
  const std::string log = (out / "fuzz.log").string();
  const std::vector<std::string> argv = {fuzzer, "-runs=" + std::to_string(static_cast<long long>(runs)),
                                         "-seed=" + std::to_string(static_cast<long long>(seed)), "-max_len=2048",
                                         // Wall-clock limits: on a loaded machine (a build beside it) ASan's
                                         // quarantine alone stalled a 3 ms input for 11 s.
                                         "-timeout=60", "-report_slow_units=10", "-print_final_stats=1",
                                         "-artifact_prefix=" + (out / "").string(), (out / "corpus").string(), corpus};
  const bool fast = a.Has("--fast");
  const std::string fuzzer_run = fast ? BinDir() + "/spinal_fuzz_fast" : fuzzer;
  if (!fs::exists(fuzzer_run)) throw runtime::ConfigError("bench fuzz --fast: " + fuzzer_run + " not built");
  std::vector<std::string> argv_run = argv;
  argv_run[0] = fuzzer_run;
  std::printf("fuzzing %s: %.0f executions, seed %.0f, corpus %s (log %s)\n", fuzzer_run.c_str(), runs, seed,
              corpus.c_str(), log.c_str());
  std::fflush(stdout);
  const auto t0 = std::chrono::steady_clock::now();
  const auto [status, text] = RunFuzzer(argv_run, log);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  auto stat = [](const std::string& text, const std::string& key) {
    std::smatch m;
    return std::regex_search(text, m, std::regex("stat::" + key + ":\\s+([0-9]+)")) ? std::stod(m[1]) : -1.0;
  };
  bool replay_clean = true;
  if (fast) {
    // Every unit once (-runs=0 over the directories) through ASan + UBSan.
    const std::string replay_log = (out / "replay.log").string();
    const auto [rs, rtext] = RunFuzzer({fuzzer, "-runs=0", "-max_len=2048", "-timeout=60", "-print_final_stats=1",
                                        "-artifact_prefix=" + (out / "").string(), (out / "corpus").string(), corpus},
                                       replay_log);
    replay_clean = WIFEXITED(rs) && WEXITSTATUS(rs) == 0;
    std::printf("fuzz_replayed_units=%.0f\n", stat(rtext, "number_of_executed_units"));
    std::printf("fuzz_replay_sanitizers_clean=%d  (log %s)\n", replay_clean ? 1 : 0, replay_log.c_str());
  }
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(out)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("crash-", 0) == 0 || n.rfind("timeout-", 0) == 0 || n.rfind("slow-unit-", 0) == 0 ||
        n.rfind("oom-", 0) == 0)
      found.push_back(e.path().string());
  }
  const bool clean = WIFEXITED(status) && WEXITSTATUS(status) == 0 && found.empty() && replay_clean;
  std::printf("fuzz_executions=%.0f\n", stat(text, "number_of_executed_units"));
  std::printf("fuzz_exec_per_s=%.0f\n", stat(text, "average_exec_per_sec"));
  std::printf("fuzz_new_units=%.0f\n", stat(text, "new_units_added"));
  std::printf("fuzz_peak_rss_mb=%.0f\n", stat(text, "peak_rss_mb"));
  std::printf("fuzz_wall_s=%.1f\n", wall);
  std::printf("fuzz_findings=%zu\n", found.size());
  for (const auto& f : found) std::printf("  %s  (add it to tests/data/spinal_corpus with the fix)\n", f.c_str());
  if (!clean)
    std::printf("FAILED: the fuzzer %s; see %s\n",
                !found.empty()  ? "found inputs that crash, hang or are slow"
                : !replay_clean ? "replay through ASan + UBSan failed"
                                : "exited abnormally",
                log.c_str());
  return clean ? 0 : 1;
}

}  // namespace delta::tools

#include "launcher.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <map>
#include <memory>

#include <signal.h>
#include <time.h>

#include "child.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/liveness_monitor.hpp"
#include "delta/runtime/logging.hpp"
#include "safe_stop.hpp"

namespace delta::tools {

namespace {

using Clock = std::chrono::steady_clock;

struct Supervised {
  const runtime::ProcessConfig* cfg = nullptr;
  std::unique_ptr<Child> child;
  bool started_once = false;
  bool finished = false;  // ended and will not be restarted
  std::optional<Clock::time_point> restart_at;
  std::deque<Clock::time_point> restarts;  // within the policy window
  int restart_count = 0;                   // over the launch, told to the process (DELTA_RESTART_COUNT)
  std::optional<Clock::time_point> exited_at;
  int last_code = 0;
};

double Seconds(Clock::time_point t) { return std::chrono::duration<double>(t.time_since_epoch()).count(); }

std::vector<std::string> Argv(const runtime::Bringup& b, const runtime::ProcessConfig& p, const LaunchOptions& o) {
  std::vector<std::string> argv;
  if (!p.command.empty()) {
    for (const auto& a : p.command) argv.push_back(runtime::ExpandCommandArg(a, o.bin_dir, b.path, o.variables));
    return argv;
  }
  argv = {o.bin_dir + "/delta_host", "--bringup", b.path, "--process", p.name};
  argv.insert(argv.end(), o.pass_flags.begin(), o.pass_flags.end());
  return argv;
}

// Sleeps up to `ms` unless SIGINT/SIGTERM arrives; returns the signal or 0.
int WaitSignal(int ms) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  timespec ts{ms / 1000, (ms % 1000) * 1000000L};
  int sig = sigtimedwait(&set, nullptr, &ts);
  return sig > 0 ? sig : 0;
}

// One launch: the processes of this host, started in dependency order, supervised (restarts per
// policy), and stopped in reverse order after a safe stop through the supervisor.
class LaunchRun {
 public:
  LaunchRun(const runtime::Bringup& bringup, const LaunchOptions& o)
      : bringup_(bringup),
        o_(o),
        log_(runtime::MakeLogger("launch")),
        participant_(o.dds, {"delta-launch", ""}),
        monitor_(participant_) {
    for (const auto& p : bringup.processes) {
      // A hosted process runs inside its host's process.
      if ((o.all_local || p.host == o.host) && p.hosted_by.empty()) procs_.push_back(Supervised{&p});
    }
    if (procs_.empty()) {
      throw runtime::ConfigError(bringup.path + ": no process for host '" + o.host +
                                 "' (use --all-local to run every host here)");
    }
    env_ = {"DELTA_DOMAIN_ID=" + std::to_string(o.dds.domain_id)};
    if (!o.dds.partition.empty()) env_.push_back("DELTA_PARTITION=" + o.dds.partition);
    if (!o.dds_config_file.empty()) env_.push_back("DELTA_DDS_CONFIG=" + o.dds_config_file);
    // The supervisor among this host's processes (hosted ones included): the safe stop goes through it.
    for (const auto& p : bringup.processes) {
      if (!o.all_local && p.host != o.host) continue;
      for (const auto& c : p.components) {
        if (c.type == "mode_supervisor") supervisor_name_ = c.name;
      }
    }
    if (!supervisor_name_.empty()) safe_stop_ = std::make_unique<SafeStop>(participant_, SafeStopOptions{});
  }

  int Run() {
    Supervise();
    SafeStopBeforeStopping();
    StopAll();
    return exit_code_;
  }

 private:
  bool Ready(const runtime::ProcessConfig& p) const {
    if (!p.command.empty()) {
      for (const auto& s : procs_) {
        if (s.cfg == &p) return s.child != nullptr;
      }
      return true;  // on another host: its heartbeats are all we could see, it has none
    }
    return std::all_of(p.components.begin(), p.components.end(),
                       [&](const auto& c) { return monitor_.IsAlive(c.name); });
  }
  std::string NotReadyList(const runtime::ProcessConfig& p) const {
    std::string s;
    for (const auto& c : p.components) {
      if (!monitor_.IsAlive(c.name)) s += (s.empty() ? "" : ", ") + c.name;
    }
    return s;
  }

  void Start(Supervised& s) {
    std::vector<std::string> child_env = env_;
    if (s.started_once) {
      // A restarted process learns that it is one, and since when its predecessor is gone (the
      // bridge reports the board's time without commands; steady_clock is CLOCK_MONOTONIC).
      child_env.push_back("DELTA_RESTART_COUNT=" + std::to_string(++s.restart_count));
      if (s.exited_at) {
        child_env.push_back(
            "DELTA_PREVIOUS_EXIT_NS=" +
            std::to_string(
                std::chrono::duration_cast<std::chrono::nanoseconds>(s.exited_at->time_since_epoch()).count()));
      }
    }
    s.child = std::make_unique<Child>(s.cfg->name, Argv(bringup_, *s.cfg, o_), child_env);
    log_->info("started '{}' (pid {})", s.cfg->name, s.child->pid());
    if (!s.started_once) start_order_.push_back(&s);
    s.started_once = true;
    s.restart_at.reset();
  }

  // Reaps exited processes, restarts them per policy, gives up; a required process that failed
  // for good starts the shutdown (the safe stop keeps reaping and restarting meanwhile).
  void Reap(Clock::time_point now) {
    for (auto& s : procs_) {
      if (!s.child || s.finished) {
        if (s.restart_at && now >= *s.restart_at) Start(s);
        continue;
      }
      auto code = s.child->Poll();
      if (!code) continue;
      s.last_code = *code;
      s.exited_at = now;
      s.child.reset();
      OnExit(s, *code, now);
    }
  }

  void OnExit(Supervised& s, int code, Clock::time_point now) {
    const auto& r = s.cfg->restart;
    const bool failed = code != 0;
    const bool wants = r.policy == "always" || (r.policy == "on-failure" && failed);
    while (!s.restarts.empty() && std::chrono::duration<double>(now - s.restarts.front()).count() > r.window_s) {
      s.restarts.pop_front();
    }
    if (wants && static_cast<int>(s.restarts.size()) < r.max_restarts) {
      s.restarts.push_back(now);
      s.restart_at = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(r.delay_s));
      log_->warn("'{}' exited with code {}; restart {} of {} in {:.1f} s", s.cfg->name, code, s.restarts.size(),
                 r.max_restarts, r.delay_s);
      return;
    }
    s.finished = true;
    if (wants) {
      log_->error("'{}' exited with code {} and has used its {} restarts within {:.0f} s; giving up", s.cfg->name, code,
                  r.max_restarts, r.window_s);
    } else if (failed) {
      log_->error("'{}' exited with code {}", s.cfg->name, code);
    } else {
      log_->info("'{}' exited cleanly", s.cfg->name);
    }
    if (failed && s.cfg->required) {
      log_->error("required process '{}' failed; shutting down", s.cfg->name);
      exit_code_ = 1;
      stopping_ = true;
    }
  }

  // Starts the processes whose dependencies are ready; one that waited too long stops the launch.
  void StartReady(Clock::time_point now) {
    for (auto& s : procs_) {
      if (s.started_once) continue;
      bool deps_ready = true;
      std::string blocking;
      for (const auto& d : s.cfg->depends_on) {
        const auto& dep = bringup_.Process(d);
        if (!Ready(dep)) {
          deps_ready = false;
          blocking =
              d + " (" + (dep.command.empty() ? "not ready: " + NotReadyList(dep) : std::string("not started")) + ")";
        }
      }
      if (deps_ready) {
        Start(s);
        continue;
      }
      auto [it, fresh] = waiting_since_.emplace(&s, now);
      if (std::chrono::duration<double>(now - it->second).count() > s.cfg->ready_timeout_s) {
        log_->error("'{}' waited {:.1f} s for {}; stopping", s.cfg->name, s.cfg->ready_timeout_s, blocking);
        exit_code_ = 3;
        stopping_ = true;
      }
    }
  }

  void Supervise() {
    const auto t0 = Clock::now();
    while (!stopping_) {
      monitor_.Poll();
      if (safe_stop_) safe_stop_->Poll();
      const auto now = Clock::now();
      StartReady(now);
      Reap(now);
      if (std::all_of(procs_.begin(), procs_.end(), [](const Supervised& s) { return s.finished; })) {
        safe_stop_.reset();  // nothing left running to land with
        const bool any_failed =
            std::any_of(procs_.begin(), procs_.end(), [](const Supervised& s) { return s.last_code != 0; });
        if (any_failed && exit_code_ == 0) exit_code_ = 1;
        break;
      }
      if (o_.duration_s && std::chrono::duration<double>(now - t0).count() >= *o_.duration_s) {
        log_->info("duration of {:.1f} s reached; shutting down", *o_.duration_s);
        break;
      }
      if (int sig = WaitSignal(20)) {
        log_->info("received signal {}; shutting down", sig);
        break;
      }
    }
  }

  // Never stop the processes under an armed robot: land (or force-land) and disarm first,
  // through the supervisor and the bridge, within a bound; processes keep being restarted
  // meanwhile. A second SIGINT/SIGTERM stops at once.
  void SafeStopBeforeStopping() {
    if (!safe_stop_) return;
    safe_stop_->Poll();
    if (!safe_stop_->NeedsSafeStop()) return;
    // The landing needs the whole chain: a process that failed and used up its restarts (the
    // bridge, say) gets one more start for it; an abandoned armed board is worse than a broken
    // restart budget.
    for (auto& s : procs_) {
      if (s.finished && s.last_code != 0 && !s.child) {
        log_->warn("safe stop: starting '{}' once more (it failed with code {}) to land and disarm through it",
                   s.cfg->name, s.last_code);
        s.finished = false;
        Start(s);
      }
    }
    safe_stop_->Begin(Seconds(Clock::now()), monitor_.IsAlive(supervisor_name_), log_);
    while (true) {
      monitor_.Poll();
      Reap(Clock::now());
      if (safe_stop_->Step(Seconds(Clock::now()), monitor_.IsAlive(supervisor_name_))) break;
      if (int sig = WaitSignal(20)) {
        log_->error("received signal {} during the safe stop; stopping now, the board is not confirmed disarmed", sig);
        break;
      }
    }
    if (safe_stop_->safe())
      log_->info("safe stop: {}", safe_stop_->outcome());
    else if (!safe_stop_->outcome().empty())
      log_->error("safe stop: {}", safe_stop_->outcome());
  }

  // Reverse start order: SIGTERM, then SIGKILL after the process's timeout.
  void StopAll() {
    for (auto it = start_order_.rbegin(); it != start_order_.rend(); ++it) {
      Supervised& s = **it;
      if (!s.child) continue;
      s.child->Signal(SIGTERM);
      const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                               std::chrono::duration<double>(s.cfg->sigterm_timeout_s));
      while (!s.child->Poll() && Clock::now() < deadline) WaitSignal(10);
      if (!s.child->Poll()) {
        log_->warn("'{}' ignored SIGTERM for {:.1f} s; sending SIGKILL", s.cfg->name, s.cfg->sigterm_timeout_s);
        s.child->Signal(SIGKILL);
      }
      s.child.reset();
      log_->info("stopped '{}'", s.cfg->name);
    }
  }

  const runtime::Bringup& bringup_;
  const LaunchOptions& o_;
  std::shared_ptr<spdlog::logger> log_;
  runtime::Participant participant_;
  runtime::LivenessMonitor monitor_;
  std::vector<Supervised> procs_;
  std::vector<std::string> env_;
  std::string supervisor_name_;
  std::unique_ptr<SafeStop> safe_stop_;
  std::vector<Supervised*> start_order_;
  std::map<const Supervised*, Clock::time_point> waiting_since_;
  int exit_code_ = 0;
  bool stopping_ = false;
};

}  // namespace

int Launch(const runtime::Bringup& bringup, const LaunchOptions& o) { return LaunchRun(bringup, o).Run(); }

}  // namespace delta::tools

#include "scenario/scenario_session.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "child.hpp"
#include "delta/runtime/error.hpp"
#include "scenario/lockstep_backend.hpp"
#include "scenario/mode_request.hpp"
#include "scenario/realtime_backend.hpp"
#include "tool_paths.hpp"

namespace delta::tools {

namespace {

// Real time: sil_flight.yaml. Lockstep: sim.yaml (or its ground and container variants), whose
// simulator waits for ${lockstep_parties}: the stack's executors, and the scenario script
// (`delta launch --extra-lockstep-parties 1`).
std::unique_ptr<PrivateBringup> SessionBringup(bool lockstep, bool container, bool ground,
                                               const std::string& realtime_file, const std::string& lockstep_file,
                                               const std::vector<std::pair<std::string, std::string>>& extra) {
  const std::string tag = "scenario_" + std::to_string(getpid());
  const std::string link = "/tmp/delta_spinal_" + tag;
  if (lockstep) {
    const std::string file =
        !lockstep_file.empty()
            ? lockstep_file
            : SourceDir() + (ground ? (container ? "/bringup/sim_ground_container.yaml" : "/bringup/sim_ground.yaml")
                                    : (container ? "/bringup/sim_container.yaml" : "/bringup/sim.yaml"));
    std::vector<std::pair<std::string, std::string>> edits = {{"/tmp/delta_spinal_sim", link}};
    edits.insert(edits.end(), extra.begin(), extra.end());
    return std::make_unique<PrivateBringup>(file, edits, tag);
  }
  // A user's real-time bringup must use the twin link /tmp/delta_spinal_flight, as sil_flight.yaml does.
  std::vector<std::pair<std::string, std::string>> edits = {{"/tmp/delta_spinal_flight", link}};
  edits.insert(edits.end(), extra.begin(), extra.end());
  return std::make_unique<PrivateBringup>(
      realtime_file.empty() ? SourceDir() + "/bringup/sil_flight.yaml" : realtime_file, edits, tag);
}

std::vector<std::string> LaunchArgs(const std::string& bringup, double duration_s, bool lockstep,
                                    const runtime::DdsConfig& dds) {
  std::vector<std::string> a = {BinDir() + "/delta",
                                "launch",
                                bringup,
                                "--all-local",
                                "--duration",
                                std::to_string(duration_s),
                                "--domain",
                                std::to_string(dds.domain_id)};
  if (!dds.partition.empty()) a.insert(a.end(), {"--partition", dds.partition});
  if (lockstep) a.insert(a.end(), {"--extra-lockstep-parties", "1"});
  return a;
}

}  // namespace

ScenarioSession::ScenarioSession(const runtime::DdsConfig& dds, const SessionOptions& o) : seed_(o.seed) {
  // The lockstep party must exist before the simulator starts counting its executors.
  if (o.lockstep)
    backend_ = std::make_unique<LockstepBackend>(dds);
  else
    backend_ = std::make_unique<RealtimeBackend>(dds);
  // Before the stack starts: the recording has the latched states and the first samples.
  if (!o.record_file.empty()) recording_ = std::make_unique<SessionRecording>(dds, o.record_file);
  bringup_ = SessionBringup(o.lockstep, o.container, o.ground, o.bringup, o.lockstep_bringup, o.replacements);
  std::vector<std::string> env = {"DELTA_SIM_SEED=" + std::to_string(o.seed)};
  env.insert(env.end(), o.env.begin(), o.env.end());
  stack_ = SpawnProcess(LaunchArgs(bringup_->path(), o.duration_s, o.lockstep, dds), env, -1);
  wall0_ = std::chrono::steady_clock::now();
}

ScenarioSession::~ScenarioSession() {
  if (auto* l = dynamic_cast<LockstepBackend*>(backend_.get())) l->Release();
  if (stack_ > 0) {
    kill(stack_, SIGTERM);
    int st = 0;
    waitpid(stack_, &st, 0);
  }
  if (recording_) {
    try {
      recording_->Close();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "scenario: the recording could not be closed: %s\n", e.what());
    }
  }
}

void ScenarioSession::Poll() {
  backend_->Collect(inbox_);
  if (recording_) recording_->Poll(backend_->Now());
}

double ScenarioSession::Since() { return backend_->Now(); }

double ScenarioSession::wall_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
}

Inbox ScenarioSession::TakeStreams() {
  Poll();
  Inbox out;
  out.states.swap(inbox_.states);
  out.board.swap(inbox_.board);
  out.flight.swap(inbox_.flight);
  out.diagnostics.swap(inbox_.diagnostics);
  out.mocap_samples = inbox_.mocap_samples;
  inbox_.mocap_samples = 0;
  return out;
}

bool ScenarioSession::WaitReady(double timeout_s, double settle_s, std::string* why) {
  // Wall-clock bound: in lockstep, simulated time only starts once every party has joined.
  while (wall_seconds() < timeout_s) {
    Poll();
    // Ready includes the board confirmed disarmed: ARM is refused until then.
    if (inbox_.state.valid && inbox_.state.health == delta_msg_EST_OK && backend_->SupervisorMatched() &&
        inbox_.mode.board_arm == delta_msg_BOARD_DISARMED) {
      RunFor(settle_s, [](double) { return true; });
      return true;
    }
    backend_->Wait();
  }
  if (why) {
    *why = !backend_->SupervisorMatched() ? "no mode supervisor matched"
           : inbox_.state.health != delta_msg_EST_OK
               ? std::string("estimator not healthy: ") + inbox_.state.health_reason
               : "board not confirmed disarmed (" + std::string(msg::EnumName(inbox_.mode.board_arm)) + ")";
  }
  return false;
}

uint32_t ScenarioSession::SendRequest(delta_msg_ModeCommandKind k, const std::vector<double>& args,
                                      const std::string& source) {
  const msg::ModeCommand c = MakeModeCommand(k, args, source, ++request_id_);
  backend_->Send(c);
  return c.request_id;
}

bool ScenarioSession::Request(delta_msg_ModeCommandKind k, const std::vector<double>& args, std::string* error) {
  const uint32_t id = SendRequest(k, args);
  for (const double until = Since() + 3.0; Since() < until;) {
    backend_->Wait();
    Poll();
    if (inbox_.mode.last_request_id == id) {
      if (!inbox_.mode.last_request_accepted && error) *error = inbox_.mode.last_request_error;
      return inbox_.mode.last_request_accepted;
    }
  }
  if (error) *error = std::string(msg::EnumName(k)) + ": no answer from the supervisor within 3 s";
  return false;
}

bool ScenarioSession::WaitMode(delta_msg_FlightState want, double timeout_s, const std::function<void(double)>& each) {
  for (const double until = Since() + timeout_s; Since() < until;) {
    Poll();
    if (each) each(Since());
    if (inbox_.mode.flight_state == want) return true;
    backend_->Wait();
  }
  return false;
}

bool ScenarioSession::WaitBoardDisarmed(double timeout_s, std::string* why, const std::function<void(double)>& each) {
  for (const double until = Since() + timeout_s; Since() < until;) {
    Poll();
    if (each) each(Since());
    if (inbox_.status.arm_state_known && !inbox_.status.armed) return true;
    backend_->Wait();
  }
  if (why) {
    *why = std::string("board not confirmed disarmed ") + std::to_string(timeout_s).substr(0, 3) +
           " s after the supervisor's ARM_OFF (status: " +
           (inbox_.status.arm_state_known ? (inbox_.status.armed ? "armed" : "disarmed") : "arm state unknown") + ")";
  }
  return false;
}

void ScenarioSession::RunFor(double seconds, const std::function<bool(double)>& each) {
  for (const double until = Since() + seconds; Since() < until;) {
    Poll();
    if (!each(Since())) return;
    backend_->Wait();
  }
}

void ScenarioSession::SignalStack(int sig) const {
  if (stack_ > 0) kill(stack_, sig);
}

std::optional<int> ScenarioSession::StackExit() {
  if (stack_exit_) return stack_exit_;
  int st = 0;
  if (stack_ <= 0 || waitpid(stack_, &st, WNOHANG) != stack_) return std::nullopt;
  stack_exit_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  stack_ = -1;
  return stack_exit_;
}

pid_t ScenarioSession::StackProcess(const std::string& name) const {
  namespace fs = std::filesystem;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string pid = e.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    // pid (comm) state ppid ...: comm may hold spaces, so parse after its closing parenthesis.
    std::istringstream rest(line.substr(line.rfind(')') + 1));
    std::string state;
    pid_t ppid = -1;
    rest >> state >> ppid;
    if (ppid != stack_ || state == "Z") continue;
    std::ifstream cmd(e.path() / "cmdline");
    std::vector<std::string> argv;
    for (std::string a; std::getline(cmd, a, '\0');) argv.push_back(a);
    for (size_t i = 0; i + 1 < argv.size(); ++i) {
      if (argv[i] == "--process" && argv[i + 1] == name) return static_cast<pid_t>(std::stoi(pid));
    }
    if (name == "sim" && !argv.empty() && fs::path(argv[0]).filename() == "delta_sim")
      return static_cast<pid_t>(std::stoi(pid));
  }
  return -1;
}

std::vector<double> ScenarioSession::joints() {
  Poll();
  return std::vector<double>(inbox_.state.joint_angle_rad, inbox_.state.joint_angle_rad + inbox_.state.joint_count);
}

}  // namespace delta::tools

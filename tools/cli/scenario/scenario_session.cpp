#include "scenario/scenario_session.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <thread>

#include "child.hpp"
#include "commands.hpp"

namespace delta::tools {

namespace {

using namespace std::chrono_literals;

PrivateBringup SessionBringup() {
  const std::string tag = "scenario_" + std::to_string(getpid());
  return PrivateBringup(SourceDir() + "/bringup/sil_flight.yaml", "/tmp/delta_spinal_flight", "/tmp/delta_spinal_" + tag, tag);
}

std::vector<std::string> LaunchArgs(const std::string& bringup, double duration_s, const runtime::DdsConfig& dds) {
  std::vector<std::string> a = {BinDir() + "/delta", "launch", bringup, "--all-local", "--duration", std::to_string(duration_s),
                                "--domain", std::to_string(dds.domain_id)};
  if (!dds.partition.empty()) a.insert(a.end(), {"--partition", dds.partition});
  return a;
}

}  // namespace

ScenarioSession::ScenarioSession(const runtime::DdsConfig& dds, const SessionOptions& o)
    : seed_(o.seed),
      participant_(dds, {"delta-scenario", ""}),
      cmd_(participant_, msg::topic::kModeCommand, msg::QosClass::kRequest),
      trajectory_(participant_, msg::topic::kTrajectory, msg::QosClass::kStream),
      mode_(participant_, msg::topic::kModeState, msg::QosClass::kLatched),
      state_(participant_, msg::topic::kRobotState, msg::QosClass::kStream),
      status_(participant_, msg::topic::kBoardStatus, msg::QosClass::kLatched),
      bringup_(SessionBringup()) {
  std::vector<std::string> env = {"DELTA_SIM_SEED=" + std::to_string(o.seed)};
  env.insert(env.end(), o.env.begin(), o.env.end());
  stack_ = SpawnProcess(LaunchArgs(bringup_.path(), o.duration_s, dds), env, -1);
  t0_ = std::chrono::steady_clock::now();
}

ScenarioSession::~ScenarioSession() {
  if (stack_ > 0) {
    kill(stack_, SIGTERM);
    int st = 0;
    waitpid(stack_, &st, 0);
  }
}

double ScenarioSession::Since() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }

void ScenarioSession::Poll() {
  mode_.TakeLatest(mode_state_);
  state_.TakeLatest(robot_state_);
  status_.TakeLatest(board_status_);
}

bool ScenarioSession::WaitReady(double timeout_s, double settle_s, std::string* why) {
  const double until = Since() + timeout_s;
  while (Since() < until) {
    Poll();
    if (robot_state_.valid && robot_state_.health == delta_msg_EST_OK && cmd_.matched() > 0) {
      std::this_thread::sleep_for(std::chrono::duration<double>(settle_s));
      Poll();
      return true;
    }
    std::this_thread::sleep_for(20ms);
  }
  if (why) {
    *why = cmd_.matched() == 0 ? "no mode supervisor matched" : std::string("estimator not healthy: ") + robot_state_.health_reason;
  }
  return false;
}

bool ScenarioSession::Request(delta_msg_ModeCommandKind k, const std::vector<double>& args, std::string* error) {
  msg::ModeCommand c{};
  c.request_id = ++request_id_;
  c.kind = k;
  c.arg_count = static_cast<uint8_t>(std::min<size_t>(args.size(), 8));
  std::copy(args.begin(), args.begin() + c.arg_count, c.args);
  std::snprintf(c.source, sizeof c.source, "scenario");
  cmd_.Write(c);
  for (const double until = Since() + 3.0; Since() < until;) {
    Poll();
    if (mode_state_.last_request_id == c.request_id) {
      if (!mode_state_.last_request_accepted && error) *error = mode_state_.last_request_error;
      return mode_state_.last_request_accepted;
    }
    std::this_thread::sleep_for(5ms);
  }
  if (error) *error = std::string(msg::EnumName(k)) + ": no answer from the supervisor within 3 s";
  return false;
}

bool ScenarioSession::WaitMode(delta_msg_FlightState want, double timeout_s, const std::function<void(double)>& each) {
  for (const double until = Since() + timeout_s; Since() < until;) {
    Poll();
    if (each) each(Since());
    if (mode_state_.flight_state == want) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

void ScenarioSession::RunFor(double seconds, const std::function<bool(double)>& each) {
  for (const double until = Since() + seconds; Since() < until;) {
    Poll();
    if (!each(Since())) return;
    std::this_thread::sleep_for(10ms);
  }
}

Eigen::Vector3d ScenarioSession::position() {
  Poll();
  return {robot_state_.p_WC_m[0], robot_state_.p_WC_m[1], robot_state_.p_WC_m[2]};
}

std::vector<double> ScenarioSession::joints() {
  Poll();
  return std::vector<double>(robot_state_.joint_angle_rad, robot_state_.joint_angle_rad + robot_state_.joint_count);
}

msg::BoardStatus ScenarioSession::board_status() {
  Poll();
  return board_status_;
}

}  // namespace delta::tools

#include "scenario/realtime_backend.hpp"

#include <thread>

namespace delta::tools {

namespace {

template <class T>
void Drain(runtime::Reader<T>& r, std::vector<T>& out) {
  std::vector<runtime::Received<T>> got;
  r.Take(got, 256);
  for (auto& g : got) out.push_back(g.value);
}

}  // namespace

RealtimeBackend::RealtimeBackend(const runtime::DdsConfig& dds)
    : participant_(dds, {"delta-scenario", ""}),
      cmd_(participant_, msg::topic::kModeCommand, msg::QosClass::kRequest),
      trajectory_(participant_, msg::topic::kTrajectory, msg::QosClass::kStream),
      ee_(participant_, msg::topic::kEndEffectorTarget, msg::QosClass::kRequest),
      teleop_(participant_, msg::topic::kTeleop, msg::QosClass::kCommand),
      mode_(participant_, msg::topic::kModeState, msg::QosClass::kLatched),
      ik_(participant_, msg::topic::kIkStatus, msg::QosClass::kLatched),
      status_(participant_, msg::topic::kBoardStatus, msg::QosClass::kLatched),
      state_(participant_, msg::topic::kRobotState, msg::QosClass::kStream, {256}),
      board_(participant_, msg::topic::kBoardCommand, msg::QosClass::kStream, {256}),
      flight_(participant_, msg::topic::kFlightCommand, msg::QosClass::kStream, {256}),
      diag_(participant_, msg::topic::kFlightDiagnostics, msg::QosClass::kStream, {256}),
      ground_diag_(participant_, msg::topic::kGroundDiagnostics, msg::QosClass::kStream, {256}),
      mocap_(participant_, msg::topic::kMocapPose, msg::QosClass::kStream, {256}),
      props_(participant_, msg::topic::kSimProps, msg::QosClass::kStream, {256}) {}

void RealtimeBackend::Wait() { std::this_thread::sleep_for(std::chrono::milliseconds(10)); }

void RealtimeBackend::Collect(Inbox& in) {
  mode_.TakeLatest(in.mode);
  ik_.TakeLatest(in.ik);
  status_.TakeLatest(in.status);
  const size_t before = in.states.size();
  Drain(state_, in.states);
  if (in.states.size() > before) in.state = in.states.back();
  Drain(board_, in.board);
  Drain(flight_, in.flight);
  Drain(diag_, in.diagnostics);
  Drain(ground_diag_, in.diagnostics);
  Drain(props_, in.prop_samples);
  if (!in.prop_samples.empty()) in.props = in.prop_samples.back();
  std::vector<runtime::Received<msg::MocapPose>> poses;
  in.mocap_samples += mocap_.Take(poses, 256);
}

}  // namespace delta::tools

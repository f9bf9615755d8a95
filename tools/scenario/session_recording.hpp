#pragma once
// `delta scenario run NAME --record`: every registered topic of the run into an MCAP file, on a
// participant of its own in the scenario's domain and partition. The log time is the mission
// clock (simulated seconds in lockstep, as the scenario's CSV `t`), so that the two line up.
#include <memory>
#include <string>

#include "dds_recorder.hpp"
#include "delta/runtime/participant.hpp"
#include "mcap_writer.hpp"

namespace delta::tools {

class SessionRecording {
 public:
  SessionRecording(const runtime::DdsConfig& dds, const std::string& path);
  // Takes what arrived; a chunk goes to disk every mission second.
  void Poll(double mission_s);
  // Takes the rest and writes the summary.
  void Close();
  uint64_t message_count() const { return writer_.message_count(); }

 private:
  runtime::Participant participant_;
  recording::McapWriter writer_;
  recording::DdsRecorder recorder_;
  double last_flush_s_ = 0.0;
  double last_s_ = 0.0;
};

}  // namespace delta::tools

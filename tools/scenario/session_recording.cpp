#include "session_recording.hpp"

#include <algorithm>

namespace delta::tools {

SessionRecording::SessionRecording(const runtime::DdsConfig& dds, const std::string& path)
    : participant_(dds, {"scenario-recorder", ""}),
      writer_(path),
      recorder_(participant_, recording::RegisteredTopics(), writer_) {}

void SessionRecording::Poll(double mission_s) {
  last_s_ = std::max(last_s_, mission_s);  // the clock of a session never runs back
  recorder_.Poll(static_cast<uint64_t>(last_s_ * 1e9));
  if (last_s_ - last_flush_s_ >= 1.0) {
    writer_.FlushChunk();
    last_flush_s_ = last_s_;
  }
}

void SessionRecording::Close() {
  recorder_.Poll(static_cast<uint64_t>(last_s_ * 1e9));
  writer_.Close();
}

}  // namespace delta::tools

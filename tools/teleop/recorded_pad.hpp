#pragma once
// A recorded joystick stream (js_recording.hpp) played on the caller's clock as the teleop
// client plays a device: the bytes that have arrived by then decoded, applied to the pad, the
// layout chosen from the INIT burst's counts, and mapped to the frame the client would publish.
// The lockstep scenarios drive the stack with it in simulated time (same seed, same run); the
// client itself reads the same records from a FIFO in the tests.
#include <string>
#include <vector>

#include "js_recording.hpp"
#include "pad.hpp"
#include "teleop_mapper.hpp"

namespace delta::teleop {

class RecordedPad {
 public:
  // `layout`: a layout's name, or "auto" (by the stream's axis and button counts).
  RecordedPad(std::vector<JsRecord> records, std::vector<PadLayout> layouts, std::string layout = "auto");
  // Everything recorded up to `t_s` seconds after the start, and the frame of this moment.
  TeleopFrame Tick(double t_s);
  bool finished() const { return next_ == records_.size(); }
  double duration_s() const { return records_.empty() ? 0.0 : 1e-3 * records_.back().time_ms; }
  uint32_t buttons() const { return pad_.ButtonMask(); }
  const PadLayout* layout() const { return layout_; }
  uint64_t ignored() const { return pad_.ignored(); }

 private:
  std::vector<JsRecord> records_;
  std::vector<PadLayout> layouts_;
  std::string requested_;
  size_t next_ = 0;
  std::vector<uint8_t> bytes_;
  std::vector<js_event> events_;
  PadState pad_;
  TeleopMapper mapper_;
  const PadLayout* layout_ = nullptr;
};

}  // namespace delta::teleop

#pragma once
// Recorded joystick streams (tests/data/joystick/README.md): js_event records as text, one per
// line, `TIME_MS TYPE NUMBER VALUE` or `raw HEX...` for bytes that are no valid record, packed
// back into the bytes a joystick device delivers.
#include <cstdint>
#include <string>
#include <vector>

namespace delta::teleop {

// One line's bytes and the time they arrive (ms since the stream's start; a raw line arrives
// with the record before it).
struct JsRecord {
  uint32_t time_ms = 0;
  std::vector<uint8_t> bytes;
};

// The records of the file at `path`; runtime::ConfigError naming the file and line for a line
// that is neither a record nor raw bytes, and for times that go backwards.
std::vector<JsRecord> LoadJsRecording(const std::string& path);

}  // namespace delta::teleop

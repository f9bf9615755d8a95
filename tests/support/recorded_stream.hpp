#pragma once
// tests/data/joystick/*.txt: js_event records as text (README there), packed back into the
// bytes a joystick device delivers; and a FIFO that carries them like a device.
#include <cstdint>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fcntl.h>
#include <linux/joystick.h>
#include <sys/stat.h>
#include <unistd.h>

#include "test_domain.hpp"

namespace delta::teleop {

// The records of a stream with their times (ms), garbage as raw bytes at the previous time.
struct TimedBytes {
  uint32_t time_ms = 0;
  std::vector<uint8_t> bytes;
};

inline std::vector<TimedBytes> RecordedRecords(const std::string& name) {
  const std::string path = ::delta::testing::SourceDir() + "/tests/data/joystick/" + name;
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read " + path);
  std::vector<TimedBytes> out;
  std::string line;
  uint32_t last_ms = 0;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    std::string first, type;
    in >> first;
    TimedBytes r{last_ms, {}};
    if (first == "raw") {
      unsigned byte = 0;
      while (in >> std::hex >> byte) r.bytes.push_back(static_cast<uint8_t>(byte));
      out.push_back(r);
      continue;
    }
    int number = 0, value = 0;
    in >> type >> number >> value;
    js_event e{};
    e.time = last_ms = r.time_ms = static_cast<uint32_t>(std::stoul(first));
    e.value = static_cast<int16_t>(value);
    e.number = static_cast<uint8_t>(number);
    e.type = type == "axis"        ? JS_EVENT_AXIS
             : type == "button"    ? JS_EVENT_BUTTON
             : type == "init-axis" ? (JS_EVENT_AXIS | JS_EVENT_INIT)
                                   : (JS_EVENT_BUTTON | JS_EVENT_INIT);
    const auto* b = reinterpret_cast<const uint8_t*>(&e);
    r.bytes.assign(b, b + sizeof e);
    out.push_back(r);
  }
  return out;
}

// All of a stream's bytes at once.
inline std::vector<uint8_t> RecordedStream(const std::string& name) {
  std::vector<uint8_t> out;
  for (const auto& r : RecordedRecords(name)) out.insert(out.end(), r.bytes.begin(), r.bytes.end());
  return out;
}

// A FIFO at a temporary path; Writer() opens its writing end (after the reader opened).
class Fifo {
 public:
  explicit Fifo(const std::string& name) : path_("/tmp/delta_js_" + std::to_string(getpid()) + "_" + name) {
    unlink(path_.c_str());
    if (mkfifo(path_.c_str(), 0600) != 0) throw std::runtime_error("mkfifo " + path_);
  }
  ~Fifo() {
    CloseWriter();
    unlink(path_.c_str());
  }
  void OpenWriter() { fd_ = open(path_.c_str(), O_WRONLY | O_NONBLOCK); }
  // Both ends, so that the FIFO has a writer before any reader opened it (a client started later).
  void OpenReadWrite() { fd_ = open(path_.c_str(), O_RDWR | O_NONBLOCK); }
  void Write(const std::vector<uint8_t>& bytes) const {
    if (write(fd_, bytes.data(), bytes.size()) != static_cast<ssize_t>(bytes.size()))
      throw std::runtime_error("short write");
  }
  void CloseWriter() {
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace delta::teleop

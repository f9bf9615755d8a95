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

#include "js_recording.hpp"
#include "test_domain.hpp"

namespace delta::teleop {

// The records of tests/data/joystick/NAME, as the teleop library reads them.
using TimedBytes = JsRecord;
inline std::vector<TimedBytes> RecordedRecords(const std::string& name) {
  return LoadJsRecording(::delta::testing::SourceDir() + "/tests/data/joystick/" + name);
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

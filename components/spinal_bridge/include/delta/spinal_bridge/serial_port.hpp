#pragma once
// A serial device (termios raw, 8N1, no flow control) or a pty, opened non-blocking. The bridge
// reads it from its own thread; errors (device gone, EIO on a closed pty) are reported as a
// closed port so that the caller can reconnect.
#include <cstdint>
#include <span>
#include <string>

namespace delta::spinal_bridge {

class SerialPort {
 public:
  SerialPort() = default;
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  // Opens `path` at `baud` (921600 for Spinal; ignored by ptys). Returns false with `error` set.
  bool Open(const std::string& path, int baud, std::string* error);
  void Close();
  bool is_open() const { return fd_ >= 0; }
  // Waits up to `timeout_ms` for input; returns bytes read (0 on timeout), -1 when the device is
  // gone (the port is then closed).
  // `wake_fd` (an eventfd, optional): returns 0 early when it is signalled, and resets it.
  long Read(std::span<uint8_t> buf, int timeout_ms, int wake_fd = -1);
  // Writes everything or fails (returns false and closes the port when the device is gone).
  bool Write(std::span<const uint8_t> bytes);
  const std::string& path() const { return path_; }

 private:
  int fd_ = -1;
  std::string path_;
};

// A pseudo-terminal pair for the emulated board and for tests: the board writes to `master`,
// the bridge opens `slave_path` exactly as it opens /dev/ttyACM0.
struct PtyPair {
  int master = -1;
  std::string slave_path;
};
// Throws std::runtime_error with errno text.
PtyPair OpenPty();

}  // namespace delta::spinal_bridge

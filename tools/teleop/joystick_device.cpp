#include "joystick_device.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <sys/ioctl.h>
#include <unistd.h>

namespace delta::teleop {

JoystickDevice::~JoystickDevice() { Close(); }

std::string JoystickDevice::Open(const std::string& path) {
  Close();
  path_ = path;
  fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) return path + ": " + std::strerror(errno);
  char name[128] = {};
  uint8_t axes = 0, buttons = 0;
  // Not a joydev device (a FIFO in the tests): no name, counts from the INIT burst.
  name_ = ioctl(fd_, JSIOCGNAME(sizeof name), name) >= 0 ? name : "";
  axes_ = ioctl(fd_, JSIOCGAXES, &axes) >= 0 ? axes : -1;
  buttons_ = ioctl(fd_, JSIOCGBUTTONS, &buttons) >= 0 ? buttons : -1;
  partial_.clear();
  return "";
}

void JoystickDevice::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

JoystickDevice::ReadStatus JoystickDevice::Read(std::vector<js_event>& out) {
  if (fd_ < 0) return ReadStatus::kUnplugged;
  uint8_t buf[64 * sizeof(js_event)];
  for (;;) {
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return ReadStatus::kOk;
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {  // ENODEV when the pad is unplugged; 0 when a FIFO's writer has gone
      Close();
      return ReadStatus::kUnplugged;
    }
    partial_.insert(partial_.end(), buf, buf + n);
    TakeJsEvents(partial_, out);
  }
}

void TakeJsEvents(std::vector<uint8_t>& bytes, std::vector<js_event>& out) {
  size_t used = 0;
  for (; used + sizeof(js_event) <= bytes.size(); used += sizeof(js_event)) {
    js_event e;
    std::memcpy(&e, bytes.data() + used, sizeof e);
    out.push_back(e);
  }
  bytes.erase(bytes.begin(), bytes.begin() + static_cast<long>(used));
}

std::optional<std::string> JoystickDevice::FindByName(const std::string& name) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/dev/input", ec)) {
    const std::string p = entry.path().string();
    if (entry.path().filename().string().rfind("js", 0) != 0) continue;
    JoystickDevice d;
    if (d.Open(p).empty() && d.name().find(name) != std::string::npos) return p;
  }
  return std::nullopt;
}

}  // namespace delta::teleop

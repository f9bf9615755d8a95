#pragma once
// A Linux joystick device (/dev/input/jsN, the joydev API of <linux/joystick.h>), read without
// blocking. Also reads any other file that carries js_event records (a FIFO or pty in the tests);
// the axis/button counts then come from the INIT burst (the driver reports every control once
// on open, with JS_EVENT_INIT set).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <linux/joystick.h>

namespace delta::teleop {

// Moves every complete js_event at the front of `bytes` into `out`; a torn record stays.
void TakeJsEvents(std::vector<uint8_t>& bytes, std::vector<js_event>& out);

class JoystickDevice {
 public:
  enum class ReadStatus { kOk, kUnplugged };
  JoystickDevice() = default;
  JoystickDevice(const JoystickDevice&) = delete;
  JoystickDevice& operator=(const JoystickDevice&) = delete;
  ~JoystickDevice();

  // "" on success, otherwise what failed (path and errno text).
  std::string Open(const std::string& path);
  void Close();
  bool is_open() const { return fd_ >= 0; }
  // Appends every complete event available now. kUnplugged: the device is gone (ENODEV, EOF of
  // a FIFO's writer, any read error); the caller releases everything and reopens later.
  ReadStatus Read(std::vector<js_event>& out);

  const std::string& path() const { return path_; }
  const std::string& name() const { return name_; }  // JSIOCGNAME; "" when not a joystick
  int axes() const { return axes_; }                 // JSIOCGAXES; -1 when unknown
  int buttons() const { return buttons_; }

  // The /dev/input/js* whose name contains `name`, if any.
  static std::optional<std::string> FindByName(const std::string& name);

 private:
  int fd_ = -1;
  std::string path_, name_;
  int axes_ = -1, buttons_ = -1;
  std::vector<uint8_t> partial_;  // an incomplete event from the last read (a pty may split one)
};

}  // namespace delta::teleop

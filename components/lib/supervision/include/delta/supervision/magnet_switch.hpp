#pragma once
// The end effector's magnet as the supervisor commands it (CMD_MAGNET): on or off, since when and
// by which request, and whether the driver still has to be told (delta/magnet/command is written
// on every change and once at the start, so that a driver never guesses).
#include <cstdint>
#include <optional>
#include <string>

#include "delta/msg/messages.hpp"

namespace delta::supervision {

class MagnetSwitch {
 public:
  // Switches (or confirms) the magnet at `now_s` for request `request_id`, with the mass of the
  // tool it is to hold (0: not given; off: none); `why` goes into the status.
  void Set(bool on, double mass_kg, double now_s, uint32_t request_id, const std::string& why);
  // The command to write this tick: at the first call and after every Set that changed it.
  std::optional<msg::MagnetCommand> TakeCommand(int64_t now_ns);

  bool on() const { return on_; }
  double mass_kg() const { return mass_kg_; }
  const std::string& status() const { return status_; }

 private:
  bool on_ = false, pending_ = true;
  double mass_kg_ = 0.0;
  uint32_t request_id_ = 0;
  std::string status_ = "off";
};

}  // namespace delta::supervision

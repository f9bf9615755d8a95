#include "delta/supervision/magnet_switch.hpp"

#include <cstdio>

namespace delta::supervision {

void MagnetSwitch::Set(bool on, double mass_kg, double now_s, uint32_t request_id, const std::string& why) {
  pending_ = pending_ || on != on_;
  on_ = on;
  mass_kg_ = on ? mass_kg : 0.0;
  request_id_ = request_id;
  char b[96];
  std::snprintf(b, sizeof b, "%s since %.2f s (%s)", on ? "on" : "off", now_s, why.c_str());
  status_ = b;
}

std::optional<msg::MagnetCommand> MagnetSwitch::TakeCommand(int64_t now_ns) {
  if (!pending_) return std::nullopt;
  pending_ = false;
  msg::MagnetCommand c{};
  c.header.stamp_ns = c.header.sample_stamp_ns = now_ns;
  c.on = on_;
  c.request_id = request_id_;
  return c;
}

}  // namespace delta::supervision

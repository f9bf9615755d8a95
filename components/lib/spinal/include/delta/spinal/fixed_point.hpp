#pragma once
// The board's fixed-point encodings: gains and the torque-allocation-matrix inverse are sent as
// int16 x 1000. A value that does not fit is an error naming it, never a silent clamp.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

namespace delta::spinal {

// std::nullopt (and `error` set) when |value x 1000| exceeds int16.
inline std::optional<int16_t> ToMilli(double value, const std::string& what, std::string* error) {
  const double scaled = std::round(value * 1000.0);
  if (!std::isfinite(scaled) || scaled > 32767.0 || scaled < -32768.0) {
    if (error) *error = what + " = " + std::to_string(value) + " does not fit int16 x 1000 (limit +-32.767)";
    return std::nullopt;
  }
  return static_cast<int16_t>(scaled);
}

}  // namespace delta::spinal

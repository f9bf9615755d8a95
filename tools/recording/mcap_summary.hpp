#pragma once
// `delta record --info`: what a recording holds, per channel, as `ros2 bag info` shows a bag.
// Read in one pass over the mapped file: no message is kept.
#include <string>

#include "mcap_reader.hpp"

namespace delta::recording {

std::string DescribeMcap(const std::string& path);

}  // namespace delta::recording

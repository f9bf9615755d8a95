#pragma once
// `delta record --info`: what a recording holds, per channel, as `ros2 bag info` shows a bag.
#include <string>

#include "mcap_reader.hpp"

namespace delta::recording {

std::string DescribeMcap(const McapContents& c, const std::string& path);

}  // namespace delta::recording

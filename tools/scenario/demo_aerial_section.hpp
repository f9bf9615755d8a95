#pragma once
// The demo report's aerial-manipulation section: the grasping flight with the paper's box and the
// mass sweep beside the payload analysis.
#include <ostream>
#include <string>

#include "delta/runtime/dds_config.hpp"

namespace delta::tools {

// Runs grasp_flight and grasp_mass_sweep into OUT/<name>/ and appends the section; true when both
// passed.
bool WriteAerialSection(std::ostream& report, const runtime::DdsConfig& dds, const std::string& out, unsigned seed);

}  // namespace delta::tools

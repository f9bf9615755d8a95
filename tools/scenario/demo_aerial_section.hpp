#pragma once
// The demo report's aerial-manipulation section: the grasping flight with the paper's box, the
// mass sweep beside the payload analysis, and the integrated transport with the magnet.
#include <ostream>
#include <string>

#include "delta/runtime/dds_config.hpp"

namespace delta::tools {

// Runs grasp_flight, grasp_mass_sweep and transport into OUT/<name>/ and appends the section; true
// when all passed.
bool WriteAerialSection(std::ostream& report, const runtime::DdsConfig& dds, const std::string& out, unsigned seed);

}  // namespace delta::tools

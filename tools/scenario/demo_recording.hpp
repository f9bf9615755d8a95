#pragma once
// The demo report's line for a recorded run: a link to the MCAP file and what it holds.
#include <ostream>
#include <string>

#include "scenario/scenario_metrics.hpp"

namespace delta::tools::report {

// `dir` is the run's directory relative to the report; nothing is written for a run without a
// recording.
void RecordingLine(std::ostream& r, const Metrics& m, const std::string& dir);

}  // namespace delta::tools::report
